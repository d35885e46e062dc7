#include "libs/kinematics/goal_pose.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "libs/geometry/rigid_transform.h"

namespace designate::kinematics {
namespace {

const Eigen::Vector3d kZ_B = Eigen::Vector3d::UnitZ();

}  // namespace

absl::Status EndEffectorSpec::Validate() const {
  if (pitch_method != PitchMethod::kFixedPitch && pitch_method != PitchMethod::kAimingPoint) {
    return absl::InvalidArgumentError(
        absl::StrCat("pitch method must be 1 or 2, got ", static_cast<int>(pitch_method)));
  }
  if (!std::isfinite(pitch_value)) {
    return absl::InvalidArgumentError(absl::StrCat("pitch value is not finite: ", pitch_value));
  }
  if (!geometry::IsFinite(X_TipTool)) {
    return absl::InvalidArgumentError("tool offset X_TipTool is not finite");
  }
  return absl::OkStatus();
}

absl::Status GoalPoseOptions::Validate() const {
  if (!std::isfinite(standoff_m) || standoff_m < 0 || standoff_m > kMaxOffsetM) {
    return absl::InvalidArgumentError(
        absl::StrCat("standoff_m must be in [0, ", kMaxOffsetM, "] m, got ", standoff_m));
  }
  if (!std::isfinite(vertical_offset_m) || std::abs(vertical_offset_m) > kMaxOffsetM) {
    return absl::InvalidArgumentError(absl::StrCat("vertical_offset_m must be finite and within +-",
                                                   kMaxOffsetM, " m, got ", vertical_offset_m));
  }
  return absl::OkStatus();
}

absl::StatusOr<GoalPose> CalcGoalPose(const Eigen::Vector3d& p_BoPoi_B, const EndEffectorSpec& spec,
                                      const GoalPoseOptions& options) {
  if (absl::Status s = geometry::CheckFinite(p_BoPoi_B, "POI"); !s.ok()) return s;
  if (absl::Status s = spec.Validate(); !s.ok()) return s;
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  const Eigen::Vector3d x_axis = kZ_B.cross(p_BoPoi_B);
  if (x_axis.norm() < 1e-9) {
    return absl::InvalidArgumentError(
        absl::StrCat("POI (", p_BoPoi_B.x(), ", ", p_BoPoi_B.y(), ", ", p_BoPoi_B.z(),
                     ") lies on the base Z axis, where the goal's X axis (z_B x p) is undefined"));
  }
  const Eigen::Vector3d X_E = x_axis.normalized();
  Eigen::Vector3d Z_E;
  if (spec.pitch_method == EndEffectorSpec::PitchMethod::kFixedPitch) {
    const Eigen::Vector3d horizontal = (p_BoPoi_B - p_BoPoi_B.dot(kZ_B) * kZ_B).normalized();
    Z_E = Eigen::AngleAxisd(spec.pitch_value, X_E) * horizontal;
  } else {
    const Eigen::Vector3d aiming_point = spec.pitch_value * kZ_B;
    const Eigen::Vector3d approach = p_BoPoi_B - aiming_point;
    if (approach.norm() < 1e-9) {
      return absl::InvalidArgumentError("POI coincides with the aiming point");
    }
    Z_E = approach.normalized();
  }
  GoalPose goal;
  goal.X_BTool = Eigen::Isometry3d::Identity();
  goal.X_BTool.linear().col(0) = X_E;
  goal.X_BTool.linear().col(1) = Z_E.cross(X_E);
  goal.X_BTool.linear().col(2) = Z_E;
  goal.X_BTool.translation() =
      p_BoPoi_B + options.vertical_offset_m * kZ_B - options.standoff_m * Z_E;
  goal.X_BTip = goal.X_BTool * spec.X_TipTool.inverse();
  goal.pitch_rad = PitchOf(goal.X_BTool.linear());
  return goal;
}

double PitchOf(const Eigen::Matrix3d& R_BTool) {
  const Eigen::Vector3d z = R_BTool.col(2);
  return std::atan2(-z.dot(kZ_B), (z - z.dot(kZ_B) * kZ_B).norm());
}

}  // namespace designate::kinematics
