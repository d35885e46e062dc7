#include "libs/perception/scan_window.h"

#include <algorithm>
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
  // Each end into the limits: a window wholly beyond one shrinks to that limit (the PTU is aimed
  // at its centre, which must be reachable too).
  for (double* end : {&window.tilt_min, &window.tilt_max}) {
    const double clamped = std::clamp(*end, limits.lower, limits.upper);
    window.clamped |= clamped != *end;
    *end = clamped;
  }
  // At least min_range_rad wide, grown inside the limits (a window of one line sweeps several).
  const double missing = r.min_range_rad - (window.tilt_max - window.tilt_min);
  if (missing > 0) {
    window.tilt_min = std::max(limits.lower, window.tilt_min - missing / 2);
    window.tilt_max = std::min(limits.upper, window.tilt_min + r.min_range_rad);
    window.tilt_min = std::max(limits.lower, window.tilt_max - r.min_range_rad);
  }
  return window;
}

namespace {

constexpr int kViewSamples = 64;

// What the sensor sees at q of the segment a..b (in W), sampled: the fraction from which on every
// sample to the far end is in view (2 when the far end is not), and the fraction of samples seen.
struct Seen {
  double from = 2;
  double share = 0;
};

Seen SeenPart(const robot_model::RobotModel& model, const FrameSensorRequest& r,
              const Eigen::VectorXd& q, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) {
  const Eigen::Isometry3d X_SW = (model.CalcLinkPose(r.mount_link, q) * r.X_LS).inverse();
  Seen seen;
  bool run = true;  // every sample from here to the far end is seen.
  int count = 0;
  for (int i = kViewSamples - 1; i >= 0; --i) {
    const double s = static_cast<double>(i) / (kViewSamples - 1);
    const bool in_view = r.view.Contains(X_SW * (a_W + s * (b_W - a_W)));
    count += in_view;
    run = run && in_view;
    if (run) seen.from = s;
  }
  seen.share = static_cast<double>(count) / kViewSamples;
  return seen;
}

std::string DescribeSeen(const Seen& seen, double length_m) {
  if (seen.share == 0) return "none of it is in view";
  if (seen.from > 1) return "its far end is not in view";
  return absl::StrCat("only the part from ", seen.from * length_m, " m to its far end at ",
                      length_m, " m is in view");
}

absl::Status CheckFrameRequest(const robot_model::RobotModel& model, const FrameSensorRequest& r) {
  const int n = model.num_positions();
  const int links = static_cast<int>(model.links().size());
  const bool pointed = r.kind == geometry::SensorKind::kPointed3d;
  if (r.q.size() != n || r.mount_link < 0 || r.mount_link >= links || r.map_link < 0 ||
      r.map_link >= links ||
      (pointed && (r.pan_index < 0 || r.pan_index >= n || r.tilt_index < 0 || r.tilt_index >= n))) {
    return absl::InvalidArgumentError(
        "the frame sensor plan needs the robot's joint state, the sensor's link and, for a "
        "pointed sensor, the PTU joints");
  }
  if (r.kind == geometry::SensorKind::kSwept2d) {
    return absl::InvalidArgumentError("a swept_2d sensor is planned with PlanScanWindow");
  }
  if (!r.view.Valid()) {
    return absl::InvalidArgumentError(
        absl::StrCat("sensor '", r.sensor_id, "' has an invalid view: ", r.view.Describe()));
  }
  if (!r.p_MEstimate_M.allFinite() || !r.p_MNear_M.allFinite() || !r.p_MFar_M.allFinite() ||
      !r.q.allFinite()) {
    return absl::InvalidArgumentError("the estimate, the segment and the joints must be finite");
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<FramePlan> PlanFrameSensor(const robot_model::RobotModel& model,
                                          const FrameSensorRequest& r) {
  if (absl::Status s = CheckFrameRequest(model, r); !s.ok()) return s;
  const Eigen::Isometry3d X_WM = model.CalcLinkPose(r.map_link, r.q);
  const Eigen::Vector3d a_W = X_WM * r.p_MNear_M, b_W = X_WM * r.p_MFar_M;
  const Eigen::Vector3d o_W = X_WM * r.p_MOrigin_M;
  const double length_m = (b_W - a_W).norm();
  // Seen enough: from the far end back to within max_unseen_near_m of the camera.
  const auto enough = [&](const Seen& seen, double* unseen_near_m) {
    if (seen.from > 1) return false;
    *unseen_near_m = seen.from == 0 ? 0.0 : (a_W + seen.from * (b_W - a_W) - o_W).norm();
    return seen.from == 0 || *unseen_near_m <= r.max_unseen_near_m;
  };
  const bool pointed = r.kind == geometry::SensorKind::kPointed3d;
  FramePlan plan;
  if (pointed) {
    plan.pan = r.q[r.pan_index];
    plan.tilt = r.q[r.tilt_index];
  }
  const Seen now = SeenPart(model, r, r.q, a_W, b_W);
  if (enough(now, &plan.unseen_near_m)) {
    plan.message = absl::StrCat(r.sensor_id, " already sees the segment");
    if (plan.unseen_near_m > 0)
      absl::StrAppend(&plan.message, " beyond ", plan.unseen_near_m, " m from the camera");
    return plan;
  }
  const std::string view = absl::StrCat(" (", r.sensor_id, " sees ", r.view.Describe(), ")");
  if (!pointed) {
    return absl::FailedPreconditionError(
        absl::StrCat("the object is outside ", r.sensor_id, "'s view: of the ray's ", length_m,
                     " m in-reach segment, ", DescribeSeen(now, length_m), view));
  }
  absl::StatusOr<robot_model::LookAtAngles> aim = robot_model::SolveLookAt(
      model, r.q, r.pan_index, r.tilt_index, r.mount_link, X_WM * r.p_MEstimate_M,
      robot_model::BoresightFrame(r.X_LS, r.view.Boresight()));
  if (!aim.ok()) return aim.status();
  // Beyond a limit, the sensor points as near the estimate as the limit allows: its field of
  // view may still hold the segment (an object just below the lowest tilt).
  std::string beyond;
  for (auto& [index, angle] :
       {std::pair{r.pan_index, &aim->pan}, std::pair{r.tilt_index, &aim->tilt}}) {
    const robot_model::Joint& joint = model.joint(model.position_joint_indices()[index]);
    if (*angle >= joint.limits.lower && *angle <= joint.limits.upper) continue;
    absl::StrAppend(&beyond, beyond.empty() ? "" : " and ", joint.name, " at ", *angle,
                    " rad, beyond its limits [", joint.limits.lower, ", ", joint.limits.upper, "]");
    *angle = std::clamp(*angle, joint.limits.lower, joint.limits.upper);
  }
  Eigen::VectorXd q = r.q;
  q[r.pan_index] = aim->pan;
  q[r.tilt_index] = aim->tilt;
  const Seen aimed = SeenPart(model, r, q, a_W, b_W);
  if (!enough(aimed, &plan.unseen_near_m)) {
    if (!beyond.empty()) {
      return absl::FailedPreconditionError(absl::StrCat(
          "the object is outside ", r.sensor_id, "'s reach: pointing at the estimate needs ",
          beyond, ", and pointed at the limit, of the ray's ", length_m, " m in-reach segment, ",
          DescribeSeen(aimed, length_m), view));
    }
    return absl::FailedPreconditionError(
        absl::StrCat("the object is outside ", r.sensor_id,
                     "'s view even when pointed at the estimate: of "
                     "the ray's ",
                     length_m, " m in-reach segment, ", DescribeSeen(aimed, length_m), view));
  }
  plan.aim = true;
  plan.pan = aim->pan;
  plan.tilt = aim->tilt;
  plan.message = beyond.empty() ? absl::StrCat("pointing ", r.sensor_id, " at the estimate")
                                : absl::StrCat("pointing ", r.sensor_id,
                                               " as near the estimate as its limits allow (it "
                                               "needs ",
                                               beyond, "); the segment is in view");
  return plan;
}

}  // namespace designate::perception
