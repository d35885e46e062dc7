#pragma once

// One cloud on its way into the map (an InsertCloud stream): lines of points in their sensor
// frame S, each with the sensor pose X_MS and the robot's joints q at that line's time, are moved
// into the map frame M and rid of the robot's own points (self_filter.h) as they arrive; nothing
// touches the map until Commit, so a stream that breaks halfway changes nothing.
//
// Units: metres; stamps in nanoseconds. Thread safety: none; one batch per stream. Lifetimes: the
// self-filter (optional) is borrowed and must outlive the batch.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/perception/self_filter.h"
#include "libs/perception/voxel_map.h"

namespace designate::perception {

struct CloudBatchOptions {
  uint64_t max_points = 5'000'000;  // received points beyond this are RESOURCE_EXHAUSTED.
};

/// What a committed batch added up to.
struct CloudBatchSummary {
  uint64_t received = 0;       // points the lines held, invalid ones included.
  uint64_t invalid = 0;        // NaN or infinite, dropped by the decoder.
  uint64_t self_filtered = 0;  // on the robot's own links.
  uint64_t inserted = 0;       // into the map (inside its bounds).
  uint64_t outside = 0;        // beyond the map's bounds (VoxelMapOptions), dropped.
};

class CloudBatch {
 public:
  CloudBatch(CloudBatchOptions options, const SelfFilter* self_filter)
      : options_(options), self_filter_(self_filter) {}

  /// Adds one line: `p_S` (finite points) seen from X_MS at joints q; `received` counts every
  /// point the line held and `invalid` those the decoder dropped. RESOURCE_EXHAUSTED once the
  /// batch passes max_points; the batch is unusable after an error.
  absl::Status AddLine(const Eigen::Isometry3d& X_MS, const Eigen::VectorXd& q,
                       std::vector<Eigen::Vector3f> p_S, uint64_t received, uint64_t invalid);

  /// Inserts every kept point into `map` at stamp_ns.
  absl::StatusOr<CloudBatchSummary> Commit(VoxelMap& map, int64_t stamp_ns);

  uint64_t received() const { return summary_.received; }

 private:
  CloudBatchOptions options_;
  const SelfFilter* self_filter_;
  std::vector<Eigen::Vector3f> p_M_;
  CloudBatchSummary summary_;
};

}  // namespace designate::perception
