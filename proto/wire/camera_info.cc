#include "proto/wire/camera_info.h"

#include <algorithm>
#include <tuple>

#include "absl/strings/str_cat.h"

namespace designate::wire {

void ToProto(const camera::CameraCalibration& c, v1::CameraInfo* info) {
  info->set_width(c.width);
  info->set_height(c.height);
  info->set_distortion_model(c.distortion_model);
  info->clear_d();
  info->clear_k();
  info->clear_r();
  info->clear_p();
  for (double d : c.D) info->add_d(d);
  for (double k : c.K) info->add_k(k);
  for (double r : c.R) info->add_r(r);
  const bool p_unset = std::all_of(c.P.begin(), c.P.end(), [](double v) { return v == 0.0; });
  const std::array<double, 12> P =
      p_unset ? std::array<double, 12>{c.K[0], c.K[1], c.K[2], 0,      c.K[3], c.K[4],
                                       c.K[5], 0,      c.K[6], c.K[7], c.K[8], 0}
              : c.P;
  for (double p : P) info->add_p(p);
}

camera::CameraCalibration CalibrationFromProto(const v1::CameraInfo& info) {
  camera::CameraCalibration c;
  c.width = static_cast<int>(info.width());
  c.height = static_cast<int>(info.height());
  c.distortion_model = info.distortion_model().empty() ? "plumb_bob" : info.distortion_model();
  c.D.assign(info.d().begin(), info.d().end());
  if (info.k_size() == 9) std::copy(info.k().begin(), info.k().end(), c.K.begin());
  if (info.r_size() == 9) std::copy(info.r().begin(), info.r().end(), c.R.begin());
  if (info.p_size() == 12) std::copy(info.p().begin(), info.p().end(), c.P.begin());
  return c;
}

absl::StatusOr<camera::CameraModel> CameraModelFromProto(const v1::CameraInfo& info) {
  if (info.k_size() != 9) {
    return absl::InvalidArgumentError(
        absl::StrCat("camera_info.k needs 9 values, got ", info.k_size()));
  }
  for (const auto& [field, count, needed] :
       {std::tuple{"r", info.r_size(), 9}, std::tuple{"p", info.p_size(), 12}}) {
    if (count != 0 && count != needed) {
      return absl::InvalidArgumentError(
          absl::StrCat("camera_info.", field, " needs ", needed, " values (or none), got ", count));
    }
  }
  constexpr uint32_t kMaxSide = 1u << 16;
  if (info.width() == 0 || info.height() == 0 || info.width() > kMaxSide ||
      info.height() > kMaxSide) {
    return absl::InvalidArgumentError(absl::StrCat("camera_info size ", info.width(), "x",
                                                   info.height(), " is not within 1..", kMaxSide,
                                                   " pixels a side"));
  }
  return camera::CameraModel::Create(CalibrationFromProto(info));
}

}  // namespace designate::wire
