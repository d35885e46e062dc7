#include "services/perception/cloud_decoder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "absl/strings/str_cat.h"

namespace designate::perception_service {
namespace {

uint32_t SizeOf(v1::PointField::DataType type) {
  switch (type) {
    case v1::PointField::INT8:
    case v1::PointField::UINT8:
      return 1;
    case v1::PointField::INT16:
    case v1::PointField::UINT16:
      return 2;
    case v1::PointField::INT32:
    case v1::PointField::UINT32:
    case v1::PointField::FLOAT32:
      return 4;
    case v1::PointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

template <typename T>
T Read(const char* p, bool swap) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

}  // namespace

absl::StatusOr<XyzDecoder> XyzDecoder::Create(const v1::PointCloud& layout) {
  XyzDecoder decoder;
  decoder.point_step_ = layout.point_step();
  decoder.big_endian_ = layout.is_bigendian();
  if (decoder.point_step_ == 0) return absl::InvalidArgumentError("cloud layout: point_step is 0");
  if (layout.width() > 0 && layout.row_step() > 0 &&
      static_cast<uint64_t>(layout.row_step()) <
          static_cast<uint64_t>(layout.width()) * layout.point_step()) {
    return absl::InvalidArgumentError(absl::StrCat("cloud layout: row_step ", layout.row_step(),
                                                   " is less than width ", layout.width(),
                                                   " x point_step ", layout.point_step()));
  }
  if (layout.width() > 0 && static_cast<uint64_t>(layout.row_step()) >
                                static_cast<uint64_t>(layout.width()) * layout.point_step()) {
    decoder.width_ = layout.width();
    decoder.padded_row_step_ = layout.row_step();
  }
  bool found[3] = {false, false, false};
  std::set<std::string> names;
  for (const v1::PointField& field : layout.fields()) {
    if (!names.insert(field.name()).second) {
      return absl::InvalidArgumentError(absl::StrCat("cloud layout: field '", field.name(),
                                                     "' is named twice (which one is meant?)"));
    }
    const uint32_t size = SizeOf(field.datatype());
    if (size == 0) {
      return absl::InvalidArgumentError(absl::StrCat("cloud layout: field '", field.name(),
                                                     "' has unknown datatype ",
                                                     static_cast<int>(field.datatype())));
    }
    const uint64_t end = static_cast<uint64_t>(field.offset()) +
                         static_cast<uint64_t>(size) * std::max(1u, field.count());
    if (end > decoder.point_step_) {
      return absl::InvalidArgumentError(
          absl::StrCat("cloud layout: field '", field.name(), "' at offset ", field.offset(),
                       " runs past point_step ", decoder.point_step_));
    }
    const int axis = field.name() == "x"   ? 0
                     : field.name() == "y" ? 1
                     : field.name() == "z" ? 2
                                           : -1;
    if (axis < 0) continue;
    if (field.datatype() != v1::PointField::FLOAT32 &&
        field.datatype() != v1::PointField::FLOAT64) {
      return absl::InvalidArgumentError(
          absl::StrCat("cloud layout: field '", field.name(), "' must be FLOAT32 or FLOAT64"));
    }
    if (field.count() > 1) {
      return absl::InvalidArgumentError(absl::StrCat("cloud layout: field '", field.name(),
                                                     "' must be one value (count 1), has count ",
                                                     field.count()));
    }
    decoder.xyz_[axis] = {field.offset(), field.datatype() == v1::PointField::FLOAT64};
    found[axis] = true;
  }
  if (!found[0] || !found[1] || !found[2])
    return absl::InvalidArgumentError("cloud layout: needs fields x, y and z");
  return decoder;
}

absl::Status XyzDecoder::Append(const std::string& data, std::vector<Eigen::Vector3f>* out,
                                uint64_t* invalid) const {
  const uint64_t unit = padded_row_step_ != 0 ? padded_row_step_ : point_step_;
  if (data.size() % unit != 0) {
    return absl::InvalidArgumentError(
        padded_row_step_ != 0
            ? absl::StrCat("cloud data of ", data.size(), " bytes is not whole rows of ", unit,
                           " bytes (row_step; each row holds width ", width_, " x point_step ",
                           point_step_, " bytes and padding)")
            : absl::StrCat("cloud data of ", data.size(), " bytes is not whole points of ", unit,
                           " bytes"));
  }
  const size_t units = data.size() / unit;
  const size_t per_unit = padded_row_step_ != 0 ? width_ : 1;
  out->reserve(out->size() + units * per_unit);
  for (size_t u = 0; u < units; ++u) {
    for (size_t i = 0; i < per_unit; ++i) {
      const char* point = data.data() + u * unit + i * point_step_;
      Eigen::Vector3f p;
      for (int a = 0; a < 3; ++a) {
        p[a] = xyz_[a].is_double
                   ? static_cast<float>(Read<double>(point + xyz_[a].offset, big_endian_))
                   : Read<float>(point + xyz_[a].offset, big_endian_);
      }
      if (p.allFinite()) {
        out->push_back(p);
      } else {
        ++*invalid;
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace designate::perception_service
