#pragma once

// Pan and tilt angles that point a frame's +x axis (a lidar's boresight, a camera link's view)
// through a point, for any pan-tilt geometry in a URDF: Newton's method on the point's azimuth
// and elevation seen from the aimed frame, with the Jacobian from forward kinematics, so mount
// offsets between the axes are honoured exactly.

#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "libs/robot_model/robot_model.h"

namespace designate::robot_model {

struct LookAtAngles {
  double pan = 0.0, tilt = 0.0;  // rad.
  double residual_rad = 0.0;     // angle between the boresight and the point after solving.
};

/// `q` holds every joint (the model's q order); pan_index and tilt_index are the PTU's entries
/// in it; the boresight is +x of the aimed frame A, fixed in aimed_link at X_LA (a camera's
/// optical +z: see BoresightFrame). INVALID_ARGUMENT when the point is not finite or
/// lies within 1 cm of the aimed frame's origin; FAILED_PRECONDITION when no angles reach it
/// (the residual stays above 1 mrad), naming the residual. Angles are not clamped to limits.
absl::StatusOr<LookAtAngles> SolveLookAt(
    const RobotModel& model, Eigen::VectorXd q, int pan_index, int tilt_index, int aimed_link,
    const Eigen::Vector3d& p_WTarget_W,
    const Eigen::Isometry3d& X_LA = Eigen::Isometry3d::Identity());

/// A frame at X_LS's origin whose +x is the unit direction b_S (given in S): the aimed frame of
/// SolveLookAt for a sensor S fixed in a link at X_LS whose boresight is b_S.
Eigen::Isometry3d BoresightFrame(const Eigen::Isometry3d& X_LS, const Eigen::Vector3d& b_S);

}  // namespace designate::robot_model
