#include "libs/orchestration/ports.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace designate::orchestration {

absl::Status RangeSensorInfo::Validate() const {
  if (id.empty() || frame_id.empty() || mount_link.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("needs an id, a frame and a mount link, has '",
                                                   id, "', '", frame_id, "', '", mount_link, "'"));
  }
  const Eigen::Matrix3d R = X_LS.linear();
  if (!X_LS.matrix().allFinite() || !(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0) {
    return absl::InvalidArgumentError("its mount is not a finite rigid transform");
  }
  if (kind != geometry::SensorKind::kSwept2d && !view.Valid()) {
    return absl::InvalidArgumentError(
        absl::StrCat("its field of view is not valid: ", view.Describe()));
  }
  return absl::OkStatus();
}

absl::Status MobileBaseInfo::Validate() const {
  if (odom_frame.empty() || base_link.empty()) {
    return absl::InvalidArgumentError("needs its odometry frame and its base link");
  }
  if (joint_names.size() != 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("needs three joints (x, y, yaw), has ", joint_names.size()));
  }
  if (footprint.size() < 3 ||
      !std::all_of(footprint.begin(), footprint.end(),
                   [](const Eigen::Vector2d& c) { return c.allFinite(); })) {
    return absl::InvalidArgumentError(absl::StrCat(
        "needs a footprint of 3 or more finite corners, has ", footprint.size(), " corners"));
  }
  struct Limit {
    const char* name;
    double value;
  };
  for (const Limit& l : {Limit{"max_speed_mps", limits.max_speed_mps},
                         Limit{"max_yaw_rate_rps", limits.max_yaw_rate_rps},
                         Limit{"max_acceleration_mps2", limits.max_acceleration_mps2},
                         Limit{"max_yaw_acceleration_rps2", limits.max_yaw_acceleration_rps2},
                         Limit{"max_drive_m", max_drive_m}}) {
    if (!std::isfinite(l.value) || l.value <= 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(l.name, " must be positive and finite, got ", l.value));
    }
  }
  return absl::OkStatus();
}

}  // namespace designate::orchestration
