#include "hardware_gateway/aiming.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "libs/common/check.h"

namespace designate::hardware {
namespace {

int AimedLink(const Rig& rig) {
  const robot_model::RobotModel& model = rig.model();
  const RangeSensor* sensor = rig.PointedSensor();
  if (sensor != nullptr && model.HasLink(sensor->mount_link())) {
    return *model.FindLink(sensor->mount_link());
  }
  return model.joint(*model.FindJoint(rig.pan_tilt()->tilt_joint())).child_link;
}

Eigen::Isometry3d AimedFrame(const Rig& rig) {
  const RangeSensor* sensor = rig.PointedSensor();
  if (sensor == nullptr || !rig.model().HasLink(sensor->mount_link()))
    return Eigen::Isometry3d::Identity();
  return robot_model::BoresightFrame(sensor->X_LS(), sensor->view().Boresight());
}

}  // namespace

absl::StatusOr<robot_model::LookAtAngles> LookAtPoint(const Rig& rig, const Eigen::Vector3d& p_W) {
  DESIGNATE_CHECK(rig.pan_tilt() != nullptr, "LookAtPoint needs a pan-tilt unit");
  const JointStateStore& joints = rig.joints();
  const int pan = *joints.Index(rig.pan_tilt()->pan_joint());
  const int tilt = *joints.Index(rig.pan_tilt()->tilt_joint());
  return robot_model::SolveLookAt(rig.model(), joints.Get().positions, pan, tilt, AimedLink(rig),
                                  p_W, AimedFrame(rig));
}

absl::StatusOr<SweepWindow> LookAtWindow(const Rig& rig, const Eigen::Vector3d& p_W,
                                         double extent_m) {
  if (!std::isfinite(extent_m) || extent_m < 0) {
    return absl::InvalidArgumentError(absl::StrCat("extent_m must be >= 0, got ", extent_m));
  }
  absl::StatusOr<robot_model::LookAtAngles> angles = LookAtPoint(rig, p_W);
  if (!angles.ok()) return angles.status();
  const Eigen::Vector3d p_WS =
      (rig.model().CalcLinkPose(AimedLink(rig), rig.joints().Get().positions) * AimedFrame(rig))
          .translation();
  const double half = std::atan2(extent_m / 2, (p_W - p_WS).norm());
  const robot_model::JointLimits limits = rig.pan_tilt()->tilt_limits();
  double low = angles->tilt - half, high = angles->tilt + half;
  if (high > limits.upper) {
    low -= high - limits.upper;
    high = limits.upper;
  }
  if (low < limits.lower) {
    high = std::min(limits.upper, high + limits.lower - low);
    low = limits.lower;
  }
  return SweepWindow{angles->pan, low, high};
}

absl::Status CheckTiltsUsed(const SweepWindow& window, geometry::SensorKind kind,
                            const PanTilt& ptu) {
  const robot_model::JointLimits limits = ptu.tilt_limits();
  const auto outside = [&](double tilt) {
    return tilt < limits.lower - 1e-9 || tilt > limits.upper + 1e-9;
  };
  const std::string joint = absl::StrCat("the tilt limits [", limits.lower, ", ", limits.upper,
                                         "] of joint '", ptu.tilt_joint(), "'");
  if (kind == geometry::SensorKind::kSwept2d &&
      (outside(window.tilt_min) || outside(window.tilt_max))) {
    return absl::InvalidArgumentError(absl::StrCat("the tilt window [", window.tilt_min, ", ",
                                                   window.tilt_max, "] rad leaves ", joint));
  }
  const double centre = 0.5 * (window.tilt_min + window.tilt_max);
  if (kind == geometry::SensorKind::kPointed3d && outside(centre)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "tilt_center ", centre, " rad (where the pointed sensor looks) leaves ", joint));
  }
  return absl::OkStatus();
}

}  // namespace designate::hardware
