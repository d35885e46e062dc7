// The Designate pipeline: SPEC steps 1-10 over the gateway, perception and kinematics.
#include <chrono>

#include "absl/strings/str_cat.h"
#include "services/chassis/convert.h"
#include "services/chassis/status.h"
#include "services/orchestrator/orchestrator_service.h"

namespace designate::orchestrator_service {
namespace {

using Clock = std::chrono::steady_clock;

int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string StageName(v1::Stage stage) { return v1::Stage_Name(stage); }

absl::Status AtStage(v1::Stage stage, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat(StageName(stage), ": ", status.message()));
}

absl::Status Peer(v1::Stage stage, const grpc::Status& status, const char* peer) {
  return AtStage(stage, chassis::FromGrpcStatus(status, peer));
}

// Times one stage: wall time, of which device_ns were spent waiting on devices.
class StageTimer {
 public:
  StageTimer(v1::Stage stage, v1::DesignateResult* result) : stage_(stage), result_(result), start_(Clock::now()) {}
  ~StageTimer() {
    const int64_t wall = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start_).count();
    v1::StageTime* t = result_->add_stage_times();
    t->set_stage(stage_);
    t->set_device_time_ns(device_ns_);
    t->set_compute_time_ns(std::max<int64_t>(0, wall - std::min(wall, device_wall_ns_)));
  }
  // Device time reported by the device, and the wall time the call took (at time_scale 1 both
  // are the same; at 0 the call returns at once).
  void AddDevice(int64_t device_ns, int64_t wall_ns) {
    device_ns_ += device_ns;
    device_wall_ns_ += std::min(device_ns, wall_ns);
  }

 private:
  v1::Stage stage_;
  v1::DesignateResult* result_;
  Clock::time_point start_;
  int64_t device_ns_ = 0, device_wall_ns_ = 0;
};

int64_t Since(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t).count();
}

v1::JointState ArmJoints(const v1::JointState& all, const v1::RobotDescription& description) {
  v1::JointState arm;
  arm.mutable_header()->set_stamp_ns(all.header().stamp_ns());
  for (const std::string& name : description.arm_joint_names()) {
    for (int i = 0; i < all.name_size(); ++i) {
      if (all.name(i) == name) {
        arm.add_name(name);
        arm.add_position(all.position(i));
      }
    }
  }
  return arm;
}

}  // namespace

// One designation; fills `result` as far as it gets.
class DesignationRun {
 public:
  DesignationRun(OrchestratorService* service, grpc::ServerContext* context, const v1::DesignateRequest& request,
                 grpc::ServerWriter<v1::DesignateEvent>* writer, v1::DesignateResult* result)
      : service_(service), context_(context), request_(request), writer_(writer), result_(result) {}

  absl::Status Run() {
    const double standoff = request_.standoff_m() == 0 ? service_->settings().standoff_m : request_.standoff_m();
    if (!std::isfinite(standoff) || standoff < 0) {
      return absl::InvalidArgumentError(absl::StrCat("standoff_m must be >= 0, got ", request_.standoff_m()));
    }
    service_->WaitForPeers(std::chrono::milliseconds(2000));
    absl::StatusOr<std::shared_ptr<Session>> session = service_->GetSession();
    if (!session.ok()) return AtStage(v1::RAY, session.status());
    session_ = *session;
    auto gateway = service_->Gateway();
    auto perception = service_->Perception();
    auto kinematics = service_->Kinematics();
    for (const absl::Status& s : {gateway.status(), perception.status(), kinematics.status()}) {
      if (!s.ok()) return s;
    }
    gateway_ = gateway->get();
    perception_ = perception->get();
    kinematics_ = kinematics->get();
    if (absl::Status s = Ray(); !s.ok()) return s;
    if (absl::Status s = Estimate(); !s.ok()) return s;
    {
      // One sweep at a time: a designation waits for another's sweep, then may reuse it.
      std::unique_lock sensor = service_->LockSensor();
      v1::PlanScanResponse window;
      bool reuse = false;
      {
        StageTimer timer(v1::AIM, result_);
        if (absl::Status s = PlanWindow(&window); !s.ok()) return s;
        if (absl::Status s = CheckReuse(window, &reuse); !s.ok()) return s;
        if (!reuse) {
          if (absl::Status s = Aim(window, &timer); !s.ok()) return s;
        }
      }
      if (!reuse) {
        if (absl::Status s = Scan(window); !s.ok()) return s;
      }
    }
    if (absl::Status s = Refine(); !s.ok()) return s;
    if (absl::Status s = Goal(standoff); !s.ok()) return s;
    if (absl::Status s = Ik(); !s.ok()) return s;
    if (absl::Status s = Plan(standoff); !s.ok()) return s;
    if (request_.execute()) {
      if (absl::Status s = Move(); !s.ok()) return s;
    }
    v1::DesignateEvent done;
    done.set_stage(v1::DONE);
    done.set_message(request_.execute() ? "done: the arm is at the goal" : "done: planned, nothing moved");
    *done.mutable_result() = *result_;
    Emit(done);
    return absl::OkStatus();
  }

 private:
  void Emit(const v1::DesignateEvent& event) { writer_->Write(event); }
  void Emit(v1::Stage stage, const std::string& message) {
    v1::DesignateEvent event;
    event.set_stage(stage);
    event.set_message(message);
    Emit(event);
  }
  void Deadline(grpc::ClientContext* c, double s = 0) const {
    service_->SetDeadline(c, s > 0 ? s : service_->settings().call_timeout_s);
  }
  absl::Status Cancelled(v1::Stage stage) const {
    if (!context_->IsCancelled()) return absl::OkStatus();
    return AtStage(stage, absl::CancelledError("the designation was cancelled"));
  }

  // The robot now: every joint, into the session's history too.
  absl::StatusOr<v1::RobotState> RobotNow(v1::Stage stage) {
    grpc::ClientContext c;
    Deadline(&c);
    v1::RobotState state;
    if (grpc::Status s = gateway_->GetRobotState(&c, {}, &state); !s.ok()) return Peer(stage, s, "gateway");
    const auto& j = state.joints();
    (void)session_->history->AddJointState(j.header().stamp_ns(), {j.name().begin(), j.name().end()},
                                           {j.position().begin(), j.position().end()});
    return state;
  }

  absl::Status Ray() {
    StageTimer timer(v1::RAY, result_);
    v1::CameraInfo info;
    {
      grpc::ClientContext c;
      Deadline(&c);
      v1::GetCameraInfoRequest r;
      r.set_camera_id(request_.camera_id());
      if (grpc::Status s = gateway_->GetCameraInfo(&c, r, &info); !s.ok()) return Peer(v1::RAY, s, "gateway");
    }
    absl::StatusOr<v1::RobotState> now = RobotNow(v1::RAY);
    if (!now.ok()) return now.status();
    now_ = *now;
    const int64_t stamp = request_.frame_stamp_ns() == 0 ? now_.joints().header().stamp_ns() : request_.frame_stamp_ns();
    absl::StatusOr<Eigen::Isometry3d> X_BC =
        session_->history->LookupTransform(session_->description.arm_base_link(), info.header().frame_id(), stamp);
    if (!X_BC.ok()) {
      return AtStage(v1::RAY, absl::Status(X_BC.status().code(),
                                           absl::StrCat("camera pose at the frame's capture time ", stamp, ": ",
                                                        X_BC.status().message())));
    }
    grpc::ClientContext c;
    Deadline(&c);
    v1::PixelToRayRequest r;
    *r.mutable_camera_info() = info;
    *r.mutable_pixel() = request_.pixel();
    r.mutable_x_target_camera()->mutable_header()->set_frame_id(session_->description.arm_base_link());
    chassis::ToProto(*X_BC, r.mutable_x_target_camera()->mutable_transform());
    v1::PixelToRayResponse response;
    if (grpc::Status s = perception_->PixelToRay(&c, r, &response); !s.ok()) return Peer(v1::RAY, s, "perception");
    ray_ = response.ray();
    *result_->mutable_camera_info() = info;
    result_->mutable_camera_pose()->mutable_header()->set_frame_id(session_->description.arm_base_link());
    result_->mutable_camera_pose()->mutable_header()->set_stamp_ns(stamp);
    result_->mutable_camera_pose()->set_child_frame_id(info.header().frame_id());
    chassis::ToProto(*X_BC, result_->mutable_camera_pose()->mutable_transform());
    v1::DesignateEvent event;
    event.set_stage(v1::RAY);
    event.set_message(absl::StrCat("ray from camera ", request_.camera_id().empty() ? "(first)" : request_.camera_id(),
                                   " at pixel (", request_.pixel().u(), ", ", request_.pixel().v(), ")"));
    *event.mutable_ray() = ray_;
    Emit(event);
    return Cancelled(v1::RAY);
  }

  absl::Status Estimate() {
    StageTimer timer(v1::ESTIMATE, result_);
    grpc::ClientContext c;
    Deadline(&c);
    v1::EstimatePoiRequest r;
    *r.mutable_ray() = ray_;
    *r.mutable_workspace() = session_->workspace.sphere();
    *r.mutable_ground_point() = session_->description.ground_point();
    *r.mutable_ground_normal() = session_->description.ground_normal();
    if (grpc::Status s = perception_->EstimatePoi(&c, r, &estimate_); !s.ok()) return Peer(v1::ESTIMATE, s, "perception");
    result_->mutable_estimated_poi()->mutable_header()->set_frame_id(session_->description.arm_base_link());
    *result_->mutable_estimated_poi()->mutable_point() = estimate_.poi();
    v1::DesignateEvent event;
    event.set_stage(v1::ESTIMATE);
    event.set_message(absl::StrCat("estimate ", estimate_.distance_m(), " m along the ray (",
                                   v1::EstimatePoiResponse::Source_Name(estimate_.source()), ")"));
    *event.mutable_point() = result_->estimated_poi();
    Emit(event);
    return Cancelled(v1::ESTIMATE);
  }

  // The tilt range actually swept: the window's, but at least 0.02 rad, so that a window of
  // nearly one line still sweeps several.
  static double SweptRange(const v1::PlanScanResponse& window) { return std::max(window.tilt_range(), 0.02); }

  // The sensor window that covers the ray's reachable segment.
  absl::Status PlanWindow(v1::PlanScanResponse* window) {
    grpc::ClientContext c;
    Deadline(&c);
    v1::PlanScanRequest r;
    *r.mutable_ray() = ray_;
    *r.mutable_estimate() = estimate_;
    *r.mutable_joint_state() = now_.joints();
    if (grpc::Status s = perception_->PlanScan(&c, r, window); !s.ok()) return Peer(v1::AIM, s, "perception");
    return absl::OkStatus();
  }

  // The sweep is unnecessary when the last one covered this ray's window, is fresh, and the map
  // (which a restart or ClearMap may have emptied since) has a hit along the ray. A hit from a
  // sweep aimed elsewhere is not enough: it may be a grazed edge in front of the object.
  absl::Status CheckReuse(const v1::PlanScanResponse& window, bool* reuse) {
    *reuse = false;
    const double max_age_s = service_->settings().reuse_age_s;
    const OrchestratorService::SweepRecord& last = service_->last_sweep();
    if (max_age_s <= 0 || !last.valid) return absl::OkStatus();
    const double age_s = (now_.joints().header().stamp_ns() - last.stamp_ns) * 1e-9;
    constexpr double kAngleTolerance = 1e-3;  // radians.
    const double half = window.tilt_range() / 2;
    const bool covered = std::abs(window.pan() - last.pan) <= kAngleTolerance &&
                         window.tilt_center() - half >= last.tilt_min - kAngleTolerance &&
                         window.tilt_center() + half <= last.tilt_max + kAngleTolerance;
    if (age_s > max_age_s || !covered) return absl::OkStatus();
    grpc::ClientContext c;
    Deadline(&c);
    v1::CastRayRequest cast;
    *cast.mutable_ray() = ray_;
    v1::CastRayResponse hit;
    if (grpc::Status s = perception_->CastRay(&c, cast, &hit); !s.ok()) {
      // Nothing along the ray, or an empty map (perception restarted): sweep.
      if (s.error_code() == grpc::StatusCode::NOT_FOUND || s.error_code() == grpc::StatusCode::FAILED_PRECONDITION) {
        return absl::OkStatus();
      }
      return Peer(v1::SCAN, s, "perception");
    }
    *reuse = true;
    Emit(v1::SCAN, absl::StrCat("skipped the sweep: the last one, ", age_s, " s ago, covered this ray's window"));
    return absl::OkStatus();
  }

  absl::Status Aim(const v1::PlanScanResponse& window, StageTimer* timer) {
    grpc::ClientContext c;
    Deadline(&c, service_->settings().scan_timeout_s);
    v1::AimRequest aim;
    aim.mutable_angles()->set_pan(window.pan());
    aim.mutable_angles()->set_tilt(window.tilt_center());
    v1::AimResponse aimed;
    const auto t0 = Clock::now();
    if (grpc::Status s = gateway_->Aim(&c, aim, &aimed); !s.ok()) return Peer(v1::AIM, s, "gateway");
    timer->AddDevice(aimed.device_time_ns(), Since(t0));
    Emit(v1::AIM, absl::StrCat("aimed the sensor: pan ", window.pan(), " rad, tilt ", window.tilt_center(),
                               " rad; sweeping ", window.tilt_range(), " rad"));
    return Cancelled(v1::AIM);
  }

  absl::Status Scan(const v1::PlanScanResponse& window) {
    StageTimer timer(v1::SCAN, result_);
    grpc::ClientContext scan_context, insert_context;
    Deadline(&scan_context, service_->settings().scan_timeout_s);
    Deadline(&insert_context, service_->settings().scan_timeout_s);
    v1::ScanRequest scan;
    scan.set_pan(window.pan());
    scan.set_tilt_center(window.tilt_center());
    scan.set_tilt_range(SweptRange(window));
    const auto t0 = Clock::now();
    auto reader = gateway_->Scan(&scan_context, scan);
    v1::InsertCloudResponse inserted;
    auto writer = perception_->InsertCloud(&insert_context, &inserted);
    v1::ScanChunk chunk;
    int64_t device_ns = 0;
    while (reader->Read(&chunk)) {
      if (context_->IsCancelled()) scan_context.TryCancel();
      if (chunk.last()) {
        device_ns = chunk.device_time_ns();
        continue;
      }
      writer->Write(chunk.cloud());
    }
    const grpc::Status scanned = reader->Finish();
    writer->WritesDone();
    const grpc::Status insert_status = writer->Finish();
    timer.AddDevice(device_ns, Since(t0));
    if (!scanned.ok()) return Peer(v1::SCAN, scanned, "gateway");
    if (!insert_status.ok()) return Peer(v1::SCAN, insert_status, "perception");
    const double swept = SweptRange(window);
    service_->last_sweep() = {.valid = true,
                              .pan = window.pan(),
                              .tilt_min = window.tilt_center() - swept / 2,
                              .tilt_max = window.tilt_center() + swept / 2,
                              .stamp_ns = now_.joints().header().stamp_ns()};
    Emit(v1::SCAN, absl::StrCat("swept ", inserted.points_received(), " points: ", inserted.points_inserted(),
                                " into the map, ", inserted.points_self_filtered(), " on the robot itself"));
    return Cancelled(v1::SCAN);
  }

  absl::Status Refine() {
    StageTimer timer(v1::REFINE, result_);
    grpc::ClientContext c;
    Deadline(&c);
    v1::CastRayRequest cast;
    *cast.mutable_ray() = ray_;
    cast.set_mode(v1::CastRayRequest::REFINED);
    v1::CastRayResponse hit;
    if (grpc::Status s = perception_->CastRay(&c, cast, &hit); !s.ok()) {
      // The sweep covered the ray inside the arm's reach only; when the ray leaves that reach
      // before it meets the ground, finding nothing means the object is beyond reach.
      if (s.error_code() == grpc::StatusCode::NOT_FOUND && estimate_.source() == v1::EstimatePoiResponse::SPHERE) {
        return AtStage(v1::REFINE, absl::OutOfRangeError(absl::StrCat(
                                       "nothing along the ray within the arm's reach (it leaves the workspace sphere "
                                       "of radius ", session_->workspace.sphere().radius(), " m at ",
                                       estimate_.segment_far_m(), " m): the object is out of reach (perception: ",
                                       s.error_message(), ")")));
      }
      return Peer(v1::REFINE, s, "perception");
    }
    refined_ = hit;
    result_->mutable_refined_poi()->mutable_header()->set_frame_id(hit.frame_id());
    *result_->mutable_refined_poi()->mutable_point() = hit.poi();
    v1::DesignateEvent event;
    event.set_stage(v1::REFINE);
    event.set_message(absl::StrCat("refined POI ", hit.distance_m(), " m along the ray, confidence ", hit.confidence()));
    *event.mutable_point() = result_->refined_poi();
    Emit(event);
    return Cancelled(v1::REFINE);
  }

  absl::Status Goal(double standoff) {
    StageTimer timer(v1::GOAL, result_);
    grpc::ClientContext c;
    Deadline(&c);
    v1::ComputeGoalPoseRequest r;
    *r.mutable_poi() = refined_.poi();
    r.set_standoff_m(standoff);
    v1::ComputeGoalPoseResponse goal;
    if (grpc::Status s = kinematics_->ComputeGoalPose(&c, r, &goal); !s.ok()) return Peer(v1::GOAL, s, "kinematics");
    *result_->mutable_goal_pose() = goal.goal();
    v1::DesignateEvent event;
    event.set_stage(v1::GOAL);
    event.set_message(absl::StrCat("goal pose ", standoff, " m off the POI"));
    *event.mutable_pose() = goal.goal();
    Emit(event);
    return Cancelled(v1::GOAL);
  }

  absl::Status Ik() {
    StageTimer timer(v1::IK, result_);
    absl::StatusOr<v1::RobotState> now = RobotNow(v1::IK);
    if (!now.ok()) return now.status();
    current_ = ArmJoints(now->joints(), session_->description);
    grpc::ClientContext c;
    Deadline(&c);
    v1::SolveIkRequest r;
    *r.mutable_pose() = result_->goal_pose();
    r.set_mode(v1::SolveIkRequest::AUTO);
    *r.mutable_current() = current_;
    v1::SolveIkResponse solved;
    if (grpc::Status s = kinematics_->SolveIk(&c, r, &solved); !s.ok()) return Peer(v1::IK, s, "kinematics");
    if (solved.solutions_size() == 0) return AtStage(v1::IK, absl::OutOfRangeError("kinematics: no solution"));
    solutions_.assign(solved.solutions().begin(), solved.solutions().end());
    *result_->mutable_joint_solution() = solved.solutions(0);
    result_->set_ik_mode(solved.mode_used());
    Emit(v1::IK, absl::StrCat(solved.solutions_size(), " solutions (", solved.mode_used(), "), the nearest ",
                              solved.distances(0), " from the current joints"));
    return Cancelled(v1::IK);
  }

  absl::Status Plan(double standoff) {
    StageTimer timer(v1::PLAN, result_);
    v1::VoxelSet voxels;
    {
      grpc::ClientContext c;
      Deadline(&c);
      if (grpc::Status s = perception_->GetOccupiedVoxels(&c, {}, &voxels); !s.ok()) return Peer(v1::PLAN, s, "perception");
    }
    // The nearest solution first; when its goal is in collision, or no path to it is found in
    // time, the next ones (a different elbow or wrist may be free), up to kMaxSolutionsTried.
    constexpr size_t kMaxSolutionsTried = 3;
    std::string failures;
    for (size_t k = 0; k < solutions_.size() && k < kMaxSolutionsTried; ++k) {
      grpc::ClientContext c;
      Deadline(&c, service_->settings().plan_time_s + service_->settings().call_timeout_s);
      v1::PlanPathRequest r;
      *r.mutable_start() = current_;
      *r.mutable_goal() = solutions_[k];
      *r.mutable_voxels() = voxels;
      *r.mutable_allowed_zone_center() = refined_.poi();
      r.set_allowed_zone_radius_m(standoff + service_->settings().allowed_zone_extra_m);
      r.set_max_planning_time_s(service_->settings().plan_time_s);
      v1::PlanPathResponse planned;
      if (grpc::Status s = kinematics_->PlanPath(&c, r, &planned); !s.ok()) return Peer(v1::PLAN, s, "kinematics");
      if (planned.outcome() == v1::PlanPathResponse::EXACT) {
        *result_->mutable_joint_solution() = solutions_[k];
        *result_->mutable_path() = planned.trajectory();
        Emit(v1::PLAN, absl::StrCat("collision-checked path of ", planned.trajectory().points_size(),
                                    " points to IK solution ", k + 1, " of ", solutions_.size(), ", against ",
                                    voxels.centers_size(), " map voxels"));
        return Cancelled(v1::PLAN);
      }
      absl::StrAppend(&failures, failures.empty() ? "" : "; ", "solution ", k + 1, ": ",
                      v1::PlanPathResponse::Outcome_Name(planned.outcome()), " ", planned.message());
      if (planned.outcome() == v1::PlanPathResponse::INVALID_START) break;  // no goal helps then.
      if (absl::Status s = Cancelled(v1::PLAN); !s.ok()) return s;
      Emit(v1::PLAN, absl::StrCat("no path to IK solution ", k + 1, " (",
                                  v1::PlanPathResponse::Outcome_Name(planned.outcome()), ")"));
    }
    return AtStage(v1::PLAN, absl::AbortedError(absl::StrCat("kinematics: no collision-free path (", failures, ")")));
  }

  absl::Status Move() {
    StageTimer timer(v1::MOVE, result_);
    grpc::ClientContext c;
    const auto& points = result_->path().points();
    const double duration = points.empty() ? 0.0 : points.rbegin()->time_from_start_ns() * 1e-9;
    if (points.size() <= 1) {  // the planner found the arm at the goal already.
      Emit(v1::MOVE, "the arm is already at the goal: nothing to move");
      result_->set_executed(true);
      return absl::OkStatus();
    }
    Deadline(&c, duration + service_->settings().call_timeout_s);
    v1::ExecuteTrajectoryRequest r;
    *r.mutable_trajectory() = result_->path();
    const auto t0 = Clock::now();
    auto reader = gateway_->ExecuteTrajectory(&c, r);
    v1::TrajectoryProgress progress;
    int reported = -1;
    bool done = false;
    while (reader->Read(&progress)) {
      if (context_->IsCancelled()) c.TryCancel();  // the OCU went away: the arm stops.
      done = progress.done();
      const int tenth = static_cast<int>(10 * progress.fraction());
      if (tenth > reported) {
        reported = tenth;
        Emit(v1::MOVE, absl::StrCat("moving: ", 10 * tenth, "%"));
      }
    }
    const grpc::Status status = reader->Finish();
    timer.AddDevice(static_cast<int64_t>(duration * 1e9), Since(t0));
    if (context_->IsCancelled()) return AtStage(v1::MOVE, absl::CancelledError("the designation was cancelled; the arm stopped"));
    if (!status.ok()) return Peer(v1::MOVE, status, "gateway");
    result_->set_executed(done);
    return absl::OkStatus();
  }

  OrchestratorService* service_;
  grpc::ServerContext* context_;
  const v1::DesignateRequest& request_;
  grpc::ServerWriter<v1::DesignateEvent>* writer_;
  v1::DesignateResult* result_;
  std::shared_ptr<Session> session_;
  v1::HardwareGateway::Stub* gateway_ = nullptr;
  v1::Perception::Stub* perception_ = nullptr;
  v1::Kinematics::Stub* kinematics_ = nullptr;
  v1::RobotState now_;
  v1::Ray ray_;
  v1::EstimatePoiResponse estimate_;
  v1::CastRayResponse refined_;
  v1::JointState current_;
  std::vector<v1::JointState> solutions_;  // IK's, nearest first.
};

grpc::Status OrchestratorService::Designate(grpc::ServerContext* context, const v1::DesignateRequest* request,
                                            grpc::ServerWriter<v1::DesignateEvent>* writer) {
  const std::string client = ClientOf(*context, request->client_id());
  v1::DesignateResult result;
  result.set_designation_id(absl::StrCat("d", WallNowNs(), "-", counter_++));
  AuditRecord record{.designation_id = result.designation_id(), .client_id = client, .started_ns = WallNowNs(),
                     .request = request->SerializeAsString(), .outcome = "RUNNING"};
  v1::DesignateRequest logged = *request;
  logged.set_client_id(client);
  record.request = logged.SerializeAsString();
  (void)audit_->Start(record);
  absl::Status status = absl::OkStatus();
  if (request->execute()) status = TakeArm(client);
  if (status.ok()) {
    status = DesignationRun(this, context, *request, writer, &result).Run();
    if (request->execute()) ReleaseArm(client);
    if (status.code() == absl::StatusCode::kUnavailable) DropSession();  // set up again once the peer is back.
  }
  record.finished_ns = WallNowNs();
  record.outcome = status.ok() ? "OK" : absl::StatusCodeToString(status.code());
  record.message = std::string(status.message());
  record.result = result.SerializeAsString();
  (void)audit_->Finish(record);
  return chassis::ToGrpcStatus(status);
}

}  // namespace designate::orchestrator_service
