#include "libs/orchestration/ports.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace designate::orchestration {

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
