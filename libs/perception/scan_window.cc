#include "libs/perception/scan_window.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "libs/robot_model/look_at.h"

namespace designate::perception {
namespace {

// Height of p above the sensor's scan plane (its z in the sensor frame) at tilt t.
double PlaneOffset(const robot_model::RobotModel& model, Eigen::VectorXd q, int tilt_index,
                   double t, int sensor_link, const Eigen::Vector3d& p_W) {
  q[tilt_index] = t;
  return (model.CalcLinkPose(sensor_link, q).inverse() * p_W).z();
}

// The tilt nearest `start` that puts p_W in the scan plane (secant steps; the offset is smooth).
double TiltThrough(const robot_model::RobotModel& model, const Eigen::VectorXd& q, int tilt_index,
                   double start, int sensor_link, const Eigen::Vector3d& p_W) {
  double t0 = start, t1 = start + 0.01;
  double f0 = PlaneOffset(model, q, tilt_index, t0, sensor_link, p_W);
  for (int i = 0; i < 40 && std::abs(f0) > 1e-7; ++i) {
    const double f1 = PlaneOffset(model, q, tilt_index, t1, sensor_link, p_W);
    if (std::abs(f1 - f0) < 1e-15) break;
    const double t2 = t1 - f1 * (t1 - t0) / (f1 - f0);
    t0 = t1;
    f0 = f1;
    t1 = std::clamp(t2, start - M_PI / 2, start + M_PI / 2);
  }
  return t0;
}

}  // namespace

absl::StatusOr<ScanWindow> PlanScanWindow(const robot_model::RobotModel& model,
                                          const ScanWindowRequest& r) {
  const int n = model.num_positions();
  if (r.q.size() != n || r.pan_index < 0 || r.pan_index >= n || r.tilt_index < 0 ||
      r.tilt_index >= n || r.sensor_link < 0 ||
      r.sensor_link >= static_cast<int>(model.links().size()) || r.map_link < 0 ||
      r.map_link >= static_cast<int>(model.links().size())) {
    return absl::InvalidArgumentError(
        "the scan window needs the robot's joint state, PTU joints and sensor link");
  }
  if (!r.p_MEstimate_M.allFinite() || !r.p_MNear_M.allFinite() || !r.p_MFar_M.allFinite() ||
      !std::isfinite(r.margin_m) || r.margin_m < 0) {
    return absl::InvalidArgumentError(
        "the estimate, the segment and the margin must be finite (margin >= 0)");
  }
  const Eigen::Isometry3d X_WM = model.CalcLinkPose(r.map_link, r.q);
  absl::StatusOr<robot_model::LookAtAngles> aim = robot_model::SolveLookAt(
      model, r.q, r.pan_index, r.tilt_index, r.sensor_link, X_WM * r.p_MEstimate_M);
  if (!aim.ok()) return aim.status();
  Eigen::VectorXd q = r.q;
  q[r.pan_index] = aim->pan;
  // The segment's ends, pushed out by the margin along the segment (or along the ray when the
  // segment is a single point).
  Eigen::Vector3d along = r.p_MFar_M - r.p_MNear_M;
  if (along.norm() < 1e-9)
    along = r.p_MEstimate_M - X_WM.inverse() * model.CalcLinkPose(r.sensor_link, q).translation();
  along.normalize();
  ScanWindow window{aim->pan, aim->tilt, aim->tilt, false};
  for (const Eigen::Vector3d& p_M : {Eigen::Vector3d(r.p_MNear_M - r.margin_m * along),
                                     Eigen::Vector3d(r.p_MFar_M + r.margin_m * along)}) {
    const double t = TiltThrough(model, q, r.tilt_index, aim->tilt, r.sensor_link, X_WM * p_M);
    window.tilt_min = std::min(window.tilt_min, t);
    window.tilt_max = std::max(window.tilt_max, t);
  }
  const robot_model::JointLimits& limits =
      model.joint(model.position_joint_indices()[r.tilt_index]).limits;
  if (window.tilt_min < limits.lower) {
    window.tilt_min = limits.lower;
    window.clamped = true;
  }
  if (window.tilt_max > limits.upper) {
    window.tilt_max = limits.upper;
    window.clamped = true;
  }
  return window;
}

}  // namespace designate::perception
