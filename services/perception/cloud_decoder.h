#pragma once

// Reads x, y, z out of PointCloud2-layout bytes (designate.v1.PointCloud), checking the layout
// first so a malformed cloud is an INVALID_ARGUMENT naming the problem, never a crash: x, y and
// z must be FLOAT32 or FLOAT64 scalars inside point_step; no field may be named twice (which one
// would be meant?). Rows padded past width x point_step (row_step larger, as drivers write them)
// are read row by row: then data holds whole rows, else whole points.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "designate/v1/common.pb.h"

namespace designate::perception_service {

class XyzDecoder {
 public:
  static absl::StatusOr<XyzDecoder> Create(const v1::PointCloud& layout);

  /// Appends the finite points of `data` to `out`, counting the others in `invalid`.
  /// INVALID_ARGUMENT when data is not whole points (whole rows, when they are padded).
  absl::Status Append(const std::string& data, std::vector<Eigen::Vector3f>* out,
                      uint64_t* invalid) const;

  uint32_t point_step() const { return point_step_; }
  /// The points `bytes` of data hold (whole rows of width points when rows are padded).
  uint64_t PointsIn(size_t bytes) const {
    return padded_row_step_ != 0 ? bytes / padded_row_step_ * width_ : bytes / point_step_;
  }

 private:
  struct Field {
    uint32_t offset = 0;
    bool is_double = false;
  };
  uint32_t point_step_ = 0;
  uint32_t width_ = 0;
  uint32_t padded_row_step_ = 0;  // 0: rows are not padded (points follow each other).
  bool big_endian_ = false;
  Field xyz_[3];
};

}  // namespace designate::perception_service
