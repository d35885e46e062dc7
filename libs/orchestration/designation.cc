// RunDesignation and the order of its stages (Go), RAY and ESTIMATE, and the frames every stage
// shares: the joint history, B in the map frame. The other stages are in the files
// designation_run.h names.

#include "libs/orchestration/designation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "absl/strings/str_cat.h"
#include "libs/orchestration/designation_run.h"
#include "libs/robot_model/self_ray.h"

namespace designate::orchestration {
namespace internal {
namespace {

// A clicked frame may be stamped this far after the robot's clock (two machines' clocks, a
// stamp rounded up) before it is refused as a frame that cannot exist.
constexpr int64_t kFutureStampSlackNs = 1'000'000'000;

}  // namespace

absl::Status AtStage(Stage stage, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(StageName(stage), ": ", status.message()));
}

absl::Status DesignationRun::Go(double standoff_m) {
  using Step = absl::Status (DesignationRun::*)();
  for (Step stage : {&DesignationRun::Ray, &DesignationRun::Estimate, &DesignationRun::Acquire,
                     &DesignationRun::Refine}) {
    if (absl::Status s = (this->*stage)(); !s.ok()) return s;
  }
  if (absl::Status s = Goal(standoff_m); !s.ok()) return s;
  if (absl::Status reach = Reach(standoff_m); !reach.ok()) {
    if (!robot_.base || !NeedsApproach(reach)) return reach;
    if (absl::Status s = Approach(standoff_m, reach); !s.ok()) return s;
    if (absl::Status s = AgainFromHere(standoff_m); !s.ok()) return s;
  }
  if (request_.execute) {
    if (absl::Status s = Move(); !s.ok()) return s;
  }
  Event done{
      .stage = Stage::kDone,
      .message = request_.execute ? "done: the arm is at the goal" : "done: planned, nothing moved",
      .result = result_};
  emit_(done);
  return absl::OkStatus();
}

absl::Status DesignationRun::Cancelled(Stage stage) const {
  if (!cancelled_()) return absl::OkStatus();
  return AtStage(stage, absl::CancelledError("the designation was cancelled"));
}

absl::StatusOr<JointState> DesignationRun::JointsNow(Stage stage) {
  absl::StatusOr<JointState> now = ports_.devices->GetJointState(0);
  if (!now.ok()) return AtStage(stage, now.status());
  if (absl::Status added = robot_.history->AddJointState(now->stamp_ns, now->names, now->positions);
      !added.ok() && robot_.write_failures != nullptr) {
    robot_.write_failures->Record("joint_history_rejected", added, now->stamp_ns);
  }
  return now;
}

// The robot's joints at `stamp_ns` from the joint history. A frame captured before the history
// begins (the first click after the orchestrator starts) takes its joints at its stamp from the
// device layer's own history, which goes into ours. The same rule for every camera, whether or
// not a joint moves it: a stamp neither history covers is refused, since where the robot (its
// base above all) stood then is not known.
absl::StatusOr<Eigen::VectorXd> DesignationRun::PositionsAt(int64_t stamp_ns) {
  absl::StatusOr<Eigen::VectorXd> q = robot_.history->PositionsAt(stamp_ns);
  if (q.ok() || !absl::IsOutOfRange(q.status())) return q;
  const std::optional<std::pair<int64_t, int64_t>> range = robot_.history->HistoryRange();
  if (!range || stamp_ns > range->second || !robot_.history->WouldKeep(stamp_ns)) {
    return q;  // after the newest state, or older than the history could keep.
  }
  absl::StatusOr<JointState> then = ports_.devices->GetJointState(stamp_ns);
  if (!then.ok()) {
    return absl::Status(
        q.status().code(),
        absl::StrCat(q.status().message(), "; the devices' history: ", then.status().message()));
  }
  if (absl::Status s = robot_.history->AddJointState(then->stamp_ns, then->names, then->positions);
      !s.ok()) {
    return q.status();
  }
  return robot_.history->PositionsAt(stamp_ns);
}

// RAY: the pixel's ray as the camera saw it at the frame's stamp, re-expressed in B as it stands
// now (with a base, B may have driven since: X_BnowBthen = X_MBnow^-1 X_MBthen), after a check
// that it does not first meet the robot itself as it stood then.
absl::Status DesignationRun::Ray() {
  StageTimer timer(Stage::kRay, result_);
  absl::StatusOr<CameraView> camera = ports_.devices->GetCamera(request_.camera_id);
  if (!camera.ok()) return AtStage(Stage::kRay, camera.status());
  absl::StatusOr<JointState> now = JointsNow(Stage::kRay);
  if (!now.ok()) return now.status();
  now_ = *std::move(now);
  if (request_.frame_stamp_ns > now_.stamp_ns + kFutureStampSlackNs) {
    return AtStage(Stage::kRay,
                   absl::OutOfRangeError(absl::StrCat(
                       "frame_stamp_ns ", request_.frame_stamp_ns, " is after the robot's clock (",
                       now_.stamp_ns, "): no frame was captured then")));
  }
  if (absl::Status s = UpdateMapPose(Stage::kRay); !s.ok()) return s;
  const int64_t stamp = ClickStamp();
  absl::StatusOr<Eigen::VectorXd> q_then = PositionsAt(stamp);
  if (!q_then.ok()) {
    return AtStage(Stage::kRay,
                   absl::Status(q_then.status().code(),
                                absl::StrCat("the robot's state at the frame's capture time ",
                                             stamp, " is not known (click on a newer frame): ",
                                             q_then.status().message())));
  }
  absl::StatusOr<Eigen::Isometry3d> X_BC =
      Lookup(Stage::kRay, robot_.base_frame, camera->frame_id, stamp);  // B then.
  if (!X_BC.ok()) return X_BC.status();
  absl::StatusOr<orchestration::Ray> ray_Bthen =
      ports_.perception->PixelToRay(*camera, request_.pixel, *X_BC, robot_.base_frame);
  if (!ray_Bthen.ok()) return AtStage(Stage::kRay, ray_Bthen.status());
  if (absl::Status s = RefuseSelfClick(*ray_Bthen, *q_then, stamp); !s.ok()) return s;
  absl::StatusOr<Eigen::Isometry3d> X_BnowBthen = BaseNowFromBaseAt(stamp);
  if (!X_BnowBthen.ok()) return X_BnowBthen.status();
  ray_B_ = {.frame_id = robot_.base_frame,
            .origin = *X_BnowBthen * ray_Bthen->origin,
            .direction = X_BnowBthen->linear() * ray_Bthen->direction};
  result_->camera = *camera;
  result_->X_BC = *X_BnowBthen * *X_BC;
  result_->camera_stamp_ns = stamp;
  emit_(Event{.stage = Stage::kRay,
              .message = absl::StrCat(
                  "ray from camera ", request_.camera_id.empty() ? "(first)" : request_.camera_id,
                  " at pixel (", request_.pixel.x(), ", ", request_.pixel.y(), ")"),
              .ray = ray_B_});
  return Cancelled(Stage::kRay);
}

// FAILED_PRECONDITION naming the link when the ray meets the robot's own body (as it stood at
// the frame's stamp) before anything else could be: the pixel shows the robot, and what lies
// hidden behind it must not be designated instead.
absl::Status DesignationRun::RefuseSelfClick(const orchestration::Ray& ray_B,
                                             const Eigen::VectorXd& q, int64_t stamp_ns) {
  const robot_model::RobotModel& model = robot_.history->model();
  absl::StatusOr<Eigen::Isometry3d> X_RB =
      Lookup(Stage::kRay, model.link(model.root_link()).name, robot_.base_frame, stamp_ns);
  if (!X_RB.ok()) return X_RB.status();
  const std::optional<robot_model::SelfRayHit> hit = robot_model::FirstSelfHit(
      model, q, *X_RB * ray_B.origin, X_RB->linear() * ray_B.direction.normalized(),
      {.padding_m = options_.self_click_padding_m});
  if (!hit) return absl::OkStatus();
  return AtStage(Stage::kRay, absl::FailedPreconditionError(absl::StrCat(
                                  "the pixel (", request_.pixel.x(), ", ", request_.pixel.y(),
                                  ") shows the robot's own ", hit->link_name, ", ",
                                  std::round(hit->distance_m * 100) / 100,
                                  " m from the camera: click on the object, not the robot")));
}

// X_BnowBthen: B at `stamp_ns` in B now. Identity without a base (B never moves).
absl::StatusOr<Eigen::Isometry3d> DesignationRun::BaseNowFromBaseAt(int64_t stamp_ns) const {
  if (MapFrame() == robot_.base_frame) return Eigen::Isometry3d::Identity();
  absl::StatusOr<Eigen::Isometry3d> X_MBthen =
      Lookup(Stage::kRay, MapFrame(), robot_.base_frame, stamp_ns);
  if (!X_MBthen.ok()) return X_MBthen.status();
  return X_MB_.inverse() * *X_MBthen;
}

absl::Status DesignationRun::Estimate() {
  StageTimer timer(Stage::kEstimate, result_);
  absl::StatusOr<PoiEstimate> estimate = ports_.perception->EstimatePoi(ray_B_, robot_.bounds);
  if (!estimate.ok()) return AtStage(Stage::kEstimate, estimate.status());
  estimate_B_ = *estimate;
  sphere_exit_m_ = estimate_B_.segment_far_m;
  result_->p_BoEstimate_B = estimate_B_.p_FoPoi_F;
  const bool extended = robot_.base && ExtendToTheGround();
  emit_(Event{.stage = Stage::kEstimate,
              .message = absl::StrCat("estimate ", estimate_B_.distance_m, " m along the ray (",
                                      EstimateSourceName(estimate_B_.source), ")",
                                      extended ? absl::StrCat("; the base may drive, so the "
                                                              "sensor covers the ray to ",
                                                              estimate_B_.segment_far_m, " m")
                                               : ""),
              .point = estimate_B_.p_FoPoi_F});
  return Cancelled(Stage::kEstimate);
}

// With a base, an object beyond the arm's reach is worth finding: the part of the ray the sensor
// covers runs on past the workspace sphere to where the ray meets the ground, as far as one
// drive could bring it into reach. True when it was extended.
bool DesignationRun::ExtendToTheGround() {
  const Eigen::Vector3d& n = robot_.bounds.ground_normal_B;
  const double down = n.dot(ray_B_.direction);
  if (!estimate_B_.segment_valid || down >= -1e-6) return false;
  const double t_ground = n.dot(robot_.bounds.ground_point_B - ray_B_.origin) / down;
  const double farthest = estimate_B_.segment_far_m + robot_.base->max_drive_m;
  const double far = std::min(t_ground + options_.approach.margin_m, farthest);
  if (far <= estimate_B_.segment_far_m) return false;
  estimate_B_.segment_far_m = far;
  return true;
}

absl::StatusOr<Eigen::Isometry3d> DesignationRun::Lookup(Stage stage, const std::string& to,
                                                         const std::string& from,
                                                         int64_t stamp_ns) const {
  absl::StatusOr<Eigen::Isometry3d> X = LookupPose(robot_, to, from, stamp_ns);
  if (!X.ok()) return AtStage(stage, X.status());
  return X;
}

absl::Status DesignationRun::UpdateMapPose(Stage stage) {
  if (MapFrame() == robot_.base_frame) return absl::OkStatus();
  absl::StatusOr<Eigen::Isometry3d> X_MB =
      Lookup(stage, MapFrame(), robot_.base_frame, now_.stamp_ns);
  if (!X_MB.ok()) return X_MB.status();
  X_MB_ = *X_MB;
  return absl::OkStatus();
}

orchestration::Ray DesignationRun::InMap(const orchestration::Ray& ray_B) const {
  if (MapFrame() == robot_.base_frame) return ray_B;
  return {.frame_id = MapFrame(),
          .origin = X_MB_ * ray_B.origin,
          .direction = X_MB_.linear() * ray_B.direction};
}

PoiEstimate DesignationRun::InMap(const PoiEstimate& estimate_B) const {
  if (MapFrame() == robot_.base_frame) return estimate_B;
  PoiEstimate estimate_M = estimate_B;
  estimate_M.frame_id = MapFrame();
  estimate_M.p_FoPoi_F = X_MB_ * estimate_B.p_FoPoi_F;
  return estimate_M;
}

absl::StatusOr<Hit> DesignationRun::InBase(const Hit& hit_M) const {
  if (hit_M.frame_id != MapFrame()) {
    return absl::InternalError(absl::StrCat("perception answered a hit in '", hit_M.frame_id,
                                            "', not in its map frame '", MapFrame(), "'"));
  }
  Hit hit_B = hit_M;
  hit_B.p_FoPoi_F = X_MB_.inverse() * hit_M.p_FoPoi_F;
  hit_B.frame_id = robot_.base_frame;
  return hit_B;
}

}  // namespace internal

JointState ArmJoints(const JointState& all, const std::vector<std::string>& arm_joint_names) {
  JointState arm{.stamp_ns = all.stamp_ns};
  for (const std::string& name : arm_joint_names) {
    const auto it = std::find(all.names.begin(), all.names.end(), name);
    const size_t index = it - all.names.begin();
    if (it == all.names.end() || index >= all.positions.size()) continue;  // kinematics names it.
    arm.names.push_back(name);
    arm.positions.push_back(all.positions[index]);
  }
  return arm;
}

absl::StatusOr<bool> HasIkSolution(Kinematics& kinematics, const Eigen::Vector3d& p_BoPoi_B,
                                   double standoff_m, const JointState& current) {
  absl::StatusOr<Eigen::Isometry3d> X_BG = kinematics.ComputeGoalPose(p_BoPoi_B, standoff_m);
  if (!X_BG.ok()) {
    if (X_BG.status().code() == absl::StatusCode::kInvalidArgument) return false;
    return X_BG.status();
  }
  absl::StatusOr<IkSolutions> solved = kinematics.SolveIk(*X_BG, current);
  if (!solved.ok()) {
    if (solved.status().code() == absl::StatusCode::kOutOfRange) return false;
    return solved.status();
  }
  return !solved->solutions.empty();
}

absl::StatusOr<Eigen::Isometry3d> LookupPose(const RobotContext& robot, const std::string& to,
                                             const std::string& from, int64_t stamp_ns) {
  absl::StatusOr<Eigen::Isometry3d> X = robot.history->LookupTransform(to, from, stamp_ns);
  if (!X.ok()) {
    return absl::Status(X.status().code(), absl::StrCat("pose of '", from, "' in '", to, "' at ",
                                                        stamp_ns, ": ", X.status().message()));
  }
  return X;
}

const char* StageName(Stage stage) {
  switch (stage) {
    case Stage::kRay:
      return "RAY";
    case Stage::kEstimate:
      return "ESTIMATE";
    case Stage::kAim:
      return "AIM";
    case Stage::kScan:
      return "SCAN";
    case Stage::kRefine:
      return "REFINE";
    case Stage::kGoal:
      return "GOAL";
    case Stage::kIk:
      return "IK";
    case Stage::kPlan:
      return "PLAN";
    case Stage::kMove:
      return "MOVE";
    case Stage::kDone:
      return "DONE";
    case Stage::kApproach:
      return "APPROACH";
  }
  return "STAGE_UNSPECIFIED";
}

const char* EstimateSourceName(EstimateSource source) {
  switch (source) {
    case EstimateSource::kSphere:
      return "SPHERE";
    case EstimateSource::kGround:
      return "GROUND";
    case EstimateSource::kReachFallback:
      return "REACH_FALLBACK";
  }
  return "SOURCE_UNSPECIFIED";
}

absl::Status RunDesignation(const DesignationRequest& request, const RobotContext& robot,
                            const DesignationOptions& options, const DesignationPorts& ports,
                            SweepMemory* sweeps, const std::function<void(const Event&)>& emit,
                            const CancelFn& cancelled, DesignationResult* result) {
  if (absl::Status s = ValidateRequest(request, options); !s.ok()) return s;
  if (ports.devices == nullptr || ports.perception == nullptr || ports.kinematics == nullptr ||
      robot.history == nullptr || sweeps == nullptr) {
    return absl::InternalError(
        "RunDesignation: a port, the joint history or the sweep memory is missing");
  }
  const double standoff_m = request.standoff_m == 0 ? options.standoff_m : request.standoff_m;
  return internal::DesignationRun(request, robot, options, ports, sweeps, emit, cancelled, result)
      .Go(standoff_m);
}

}  // namespace designate::orchestration
