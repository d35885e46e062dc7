#pragma once

// The end effector's goal pose for a point of interest (SPEC "Goal pose", paper Eq. 9 and
// Figures 6-8). Everything is in the arm base frame B; z_B is B's Z axis.
//
//   X_E = normalize(z_B x p)            fixes roll and yaw (p = p_BoPoi_B)
//   method 1 (fixed pitch): Z_E is horizontal, pointing from the base towards the POI, then
//            rotated about X_E by the published pitch (positive pitch tips Z_E downwards).
//   method 2 (aiming point): Z_E = normalize(p - a), a = h * z_B, h the published height.
//   Y_E = Z_E x X_E                     right-handed; Y_E tends upwards.
//
// The tool point goes to p + vertical_offset * z_B - standoff * Z_E: backed off along the approach
// axis so the fingertips stop short of the object, raised because targets usually sit on a
// surface.

#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "libs/geometry/spec_defaults.h"

namespace designate::kinematics {

/// What an end effector publishes on connection (paper: an integer method and a float).
struct EndEffectorSpec {
  enum class PitchMethod { kFixedPitch = 1, kAimingPoint = 2 };
  PitchMethod pitch_method = PitchMethod::kAimingPoint;
  double pitch_value = 0.0;  // method 1: pitch offset, rad; method 2: aiming height h, m.
  // The tool point's frame in the arm's tip link frame (Z along the approach axis).
  Eigen::Isometry3d X_TipTool = Eigen::Isometry3d::Identity();

  absl::Status Validate() const;
};

/// The largest standoff or vertical offset a goal may ask for, m: far beyond any arm's reach
/// (docs/limits.md), so that a goal 1e300 m away is refused rather than solved.
inline constexpr double kMaxOffsetM = 10.0;

struct GoalPoseOptions {
  double standoff_m = kDefaultStandoffM;  // 2 in, along -Z_E from the POI.
  double vertical_offset_m = 0.0;         // along +z_B.

  absl::Status Validate() const;
};

struct GoalPose {
  Eigen::Isometry3d X_BTool;  // where the tool point goes.
  Eigen::Isometry3d X_BTip;   // the tip link pose that puts it there.
  double pitch_rad = 0.0;     // the desired pitch (PitchOf(X_BTool)).
};

/// INVALID_ARGUMENT for a non-finite POI, or a POI on the base Z axis (where z_B x p vanishes
/// and the X axis rule is undefined), or invalid options.
absl::StatusOr<GoalPose> CalcGoalPose(const Eigen::Vector3d& p_BoPoi_B, const EndEffectorSpec& spec,
                                      const GoalPoseOptions& options = {});

/// Pitch of a tool frame: the angle of its Z axis below B's horizontal plane, rad in
/// [-pi/2, pi/2] (the sign of method 1's pitch offset).
double PitchOf(const Eigen::Matrix3d& R_BTool);

}  // namespace designate::kinematics
