#include "libs/robot_model/look_at.h"

#include <Eigen/LU>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "libs/geometry/angles.h"

namespace designate::robot_model {
namespace {

// Azimuth and elevation of the target seen from the aimed frame A (zero when on +x_A).
Eigen::Vector2d Bearing(const RobotModel& model, const Eigen::VectorXd& q, int link,
                        const Eigen::Isometry3d& X_LA, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_A = (model.CalcLinkPose(link, q) * X_LA).inverse() * p_W;
  return {std::atan2(p_A.y(), p_A.x()), std::atan2(p_A.z(), std::hypot(p_A.x(), p_A.y()))};
}

}  // namespace

absl::StatusOr<LookAtAngles> SolveLookAt(const RobotModel& model, Eigen::VectorXd q, int pan_index,
                                         int tilt_index, int aimed_link,
                                         const Eigen::Vector3d& p_WTarget_W,
                                         const Eigen::Isometry3d& X_LA) {
  if (!p_WTarget_W.allFinite())
    return absl::InvalidArgumentError("the look-at point is not finite");
  if (((model.CalcLinkPose(aimed_link, q) * X_LA).translation() - p_WTarget_W).norm() < 0.01) {
    return absl::InvalidArgumentError("the look-at point is within 1 cm of the aimed sensor");
  }
  constexpr double kStep = 1e-6;
  Eigen::Vector2d bearing = Bearing(model, q, aimed_link, X_LA, p_WTarget_W);
  for (int iteration = 0; iteration < 30 && bearing.norm() > 1e-9; ++iteration) {
    Eigen::Matrix2d J;
    for (int k = 0; k < 2; ++k) {
      Eigen::VectorXd qk = q;
      qk[k == 0 ? pan_index : tilt_index] += kStep;
      J.col(k) = (Bearing(model, qk, aimed_link, X_LA, p_WTarget_W) - bearing) / kStep;
    }
    if (std::abs(J.determinant()) < 1e-12) break;
    Eigen::Vector2d delta = -J.inverse() * bearing;
    if (delta.norm() > 0.5) delta *= 0.5 / delta.norm();  // stay in Newton's basin.
    q[pan_index] += delta[0];
    q[tilt_index] += delta[1];
    bearing = Bearing(model, q, aimed_link, X_LA, p_WTarget_W);
  }
  const Eigen::Vector3d p_A = (model.CalcLinkPose(aimed_link, q) * X_LA).inverse() * p_WTarget_W;
  const double residual = std::acos(std::clamp(p_A.normalized().x(), -1.0, 1.0));
  if (residual > 1e-3) {
    return absl::FailedPreconditionError(
        absl::StrCat("the pan-tilt unit cannot point at the look-at point (", residual,
                     " rad off after solving)"));
  }
  return LookAtAngles{geometry::WrapToPi(q[pan_index]), geometry::WrapToPi(q[tilt_index]),
                      residual};
}

Eigen::Isometry3d BoresightFrame(const Eigen::Isometry3d& X_LS, const Eigen::Vector3d& b_S) {
  Eigen::Isometry3d X_SA = Eigen::Isometry3d::Identity();
  X_SA.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), b_S.normalized())
                      .toRotationMatrix();
  return X_LS * X_SA;
}

}  // namespace designate::robot_model
