#include "services/orchestrator/grpc_ports.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "proto/wire/status.h"

namespace designate::orchestrator_service {
namespace {

using orchestration::CancelFn;

Eigen::Vector3d Vec(const v1::Point& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d Vec(const v1::Vector3& v) { return {v.x(), v.y(), v.z()}; }

// A peer's answer: the absl::Status of a failed call, naming the peer.
absl::Status Answer(const grpc::Status& status, const char* peer) {
  return wire::FromGrpcStatus(status, peer);
}

class GrpcMapWriter final : public orchestration::MapWriter {
 public:
  GrpcMapWriter(v1::Perception::Stub* perception, double timeout_s) {
    SetDeadline(&context_, timeout_s);
    writer_ = perception->InsertCloud(&context_, &response_);
  }
  bool Write(orchestration::ScanChunk chunk) override {
    const auto* cloud = std::any_cast<v1::PointCloudChunk>(&chunk);
    return cloud != nullptr && writer_->Write(*cloud);
  }
  absl::StatusOr<orchestration::InsertSummary> Finish() override {
    writer_->WritesDone();
    if (grpc::Status s = writer_->Finish(); !s.ok()) return Answer(s, "perception");
    return orchestration::InsertSummary{.points_received = response_.points_received(),
                                        .points_inserted = response_.points_inserted(),
                                        .points_self_filtered = response_.points_self_filtered()};
  }

 private:
  grpc::ClientContext context_;
  v1::InsertCloudResponse response_;
  std::unique_ptr<grpc::ClientWriter<v1::PointCloudChunk>> writer_;
};

class GrpcDevices final : public orchestration::Devices {
 public:
  GrpcDevices(v1::HardwareGateway::Stub* gateway, CallTimeouts timeouts)
      : gateway_(gateway), timeouts_(timeouts) {}

  absl::StatusOr<orchestration::CameraView> GetCamera(const std::string& camera_id) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::GetCameraInfoRequest request;
    request.set_camera_id(camera_id);
    v1::CameraInfo info;
    if (grpc::Status s = gateway_->GetCameraInfo(&c, request, &info); !s.ok())
      return Answer(s, "gateway");
    return orchestration::CameraView{.camera_id = camera_id,
                                     .frame_id = info.header().frame_id(),
                                     .calibration = wire::CalibrationFromProto(info)};
  }

  absl::StatusOr<orchestration::JointState> GetJointState(int64_t stamp_ns) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::GetRobotStateRequest request;
    request.set_stamp_ns(stamp_ns);
    v1::RobotState state;
    if (grpc::Status s = gateway_->GetRobotState(&c, request, &state); !s.ok())
      return Answer(s, "gateway");
    return FromProto(state.joints());
  }

  absl::StatusOr<int64_t> Aim(double pan, double tilt) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.scan_s);
    v1::AimRequest request;
    request.mutable_angles()->set_pan(pan);
    request.mutable_angles()->set_tilt(tilt);
    v1::AimResponse aimed;
    if (grpc::Status s = gateway_->Aim(&c, request, &aimed); !s.ok()) return Answer(s, "gateway");
    return aimed.device_time_ns();
  }

  absl::StatusOr<int64_t> Scan(const std::string& sensor_id,
                               const orchestration::ScanWindow& window,
                               orchestration::MapWriter& map, const CancelFn& cancelled) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.scan_s);
    v1::ScanRequest request;
    request.set_sensor_id(sensor_id);
    request.set_pan(window.pan);
    request.set_tilt_center(window.tilt_center);
    request.set_tilt_range(window.tilt_range);
    request.set_not_before_ns(window.not_before_ns);
    if (window.look_at_B) {
      request.set_use_look_at(true);
      wire::ToProto(*window.look_at_B, request.mutable_look_at()->mutable_point());
      request.set_extent_m(window.extent_m);
    }
    auto reader = gateway_->Scan(&c, request);
    v1::ScanChunk chunk;
    int64_t device_ns = 0;
    bool writing = true;
    while (reader->Read(&chunk)) {
      if (cancelled() || !writing) c.TryCancel();
      if (chunk.last()) {
        device_ns = chunk.device_time_ns();
      } else if (writing) {
        writing = map.Write(std::move(*chunk.mutable_cloud()));
      }
    }
    if (grpc::Status s = reader->Finish(); !s.ok() && writing) return Answer(s, "gateway");
    return device_ns;  // a broken insertion: MapWriter::Finish says why.
  }

  absl::StatusOr<bool> Execute(const orchestration::Trajectory& trajectory,
                               const std::function<void(double)>& progress,
                               const CancelFn& cancelled) override {
    grpc::ClientContext c;
    SetDeadline(&c, trajectory.duration_s() + timeouts_.call_s);
    v1::ExecuteTrajectoryRequest request;
    ToProto(trajectory, request.mutable_trajectory());
    auto reader = gateway_->ExecuteTrajectory(&c, request);
    v1::TrajectoryProgress update;
    bool done = false;
    while (reader->Read(&update)) {
      if (cancelled()) c.TryCancel();  // the OCU went away: the arm stops.
      done = update.done();
      progress(update.fraction());
    }
    if (grpc::Status s = reader->Finish(); !s.ok()) return Answer(s, "gateway");
    return done;
  }

  absl::StatusOr<int64_t> DriveBase(const geometry::Pose2d& goal,
                                    const std::function<bool(double)>& progress,
                                    const CancelFn& cancelled) override {
    grpc::ClientContext c;
    v1::DriveBaseRequest request;
    request.mutable_goal()->set_x(goal.x);
    request.mutable_goal()->set_y(goal.y);
    request.mutable_goal()->set_yaw(goal.yaw);
    SetDeadline(&c, timeouts_.scan_s);
    auto reader = gateway_->DriveBase(&c, request);
    v1::BaseProgress update;
    int64_t start_ns = 0, last_ns = 0;
    bool stopping = false;
    while (reader->Read(&update)) {
      if (start_ns == 0) start_ns = update.state().stamp_ns();
      last_ns = update.state().stamp_ns();
      // The OCU went away, or the map shows the way blocked: the base stops.
      if (!stopping && (cancelled() || !progress(update.fraction()))) {
        stopping = true;
        c.TryCancel();
      }
    }
    if (grpc::Status s = reader->Finish(); !s.ok()) return Answer(s, "gateway");
    return last_ns - start_ns;
  }

 private:
  v1::HardwareGateway::Stub* gateway_;
  CallTimeouts timeouts_;
};

orchestration::EstimateSource SourceOf(v1::EstimatePoiResponse::Source source) {
  switch (source) {
    case v1::EstimatePoiResponse::GROUND:
      return orchestration::EstimateSource::kGround;
    case v1::EstimatePoiResponse::REACH_FALLBACK:
      return orchestration::EstimateSource::kReachFallback;
    default:
      return orchestration::EstimateSource::kSphere;
  }
}

v1::EstimatePoiResponse::Source SourceToProto(orchestration::EstimateSource source) {
  switch (source) {
    case orchestration::EstimateSource::kGround:
      return v1::EstimatePoiResponse::GROUND;
    case orchestration::EstimateSource::kReachFallback:
      return v1::EstimatePoiResponse::REACH_FALLBACK;
    case orchestration::EstimateSource::kSphere:
      break;
  }
  return v1::EstimatePoiResponse::SPHERE;
}

class GrpcPerception final : public orchestration::Perception {
 public:
  GrpcPerception(v1::Perception::Stub* perception, CallTimeouts timeouts)
      : perception_(perception), timeouts_(timeouts) {}

  absl::StatusOr<orchestration::Ray> PixelToRay(const orchestration::CameraView& camera,
                                                const Eigen::Vector2d& pixel,
                                                const Eigen::Isometry3d& X_BC,
                                                const std::string& base_frame) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::PixelToRayRequest request;
    wire::ToProto(camera.calibration, request.mutable_camera_info());
    request.mutable_camera_info()->mutable_header()->set_frame_id(camera.frame_id);
    request.mutable_pixel()->set_u(pixel.x());
    request.mutable_pixel()->set_v(pixel.y());
    request.mutable_x_target_camera()->mutable_header()->set_frame_id(base_frame);
    wire::ToProto(X_BC, request.mutable_x_target_camera()->mutable_transform());
    v1::PixelToRayResponse response;
    if (grpc::Status s = perception_->PixelToRay(&c, request, &response); !s.ok())
      return Answer(s, "perception");
    return orchestration::Ray{.frame_id = base_frame,
                              .origin = Vec(response.ray().origin()),
                              .direction = Vec(response.ray().direction())};
  }

  absl::StatusOr<orchestration::PoiEstimate> EstimatePoi(
      const orchestration::Ray& ray, const orchestration::RobotBounds& bounds) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::EstimatePoiRequest request;
    ToProto(ray, request.mutable_ray());
    wire::ToProto(bounds.workspace_center_B, request.mutable_workspace()->mutable_center());
    request.mutable_workspace()->set_radius(bounds.workspace_radius_m);
    wire::ToProto(bounds.ground_point_B, request.mutable_ground_point());
    wire::ToProto(bounds.ground_normal_B, request.mutable_ground_normal());
    v1::EstimatePoiResponse r;
    if (grpc::Status s = perception_->EstimatePoi(&c, request, &r); !s.ok())
      return Answer(s, "perception");
    return orchestration::PoiEstimate{.p_BoPoi_B = Vec(r.poi()),
                                      .distance_m = r.distance_m(),
                                      .source = SourceOf(r.source()),
                                      .segment_valid = r.segment_valid(),
                                      .segment_near_m = r.segment_near_m(),
                                      .segment_far_m = r.segment_far_m()};
  }

  absl::StatusOr<orchestration::ScanWindow> PlanScan(
      const orchestration::Ray& ray, const orchestration::PoiEstimate& estimate,
      const orchestration::JointState& now, const orchestration::RangeSensorInfo& sensor,
      const std::vector<std::string>& ptu_joint_names) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::PlanScanRequest request;
    ToProto(ray, request.mutable_ray());
    v1::EstimatePoiResponse* e = request.mutable_estimate();
    wire::ToProto(estimate.p_BoPoi_B, e->mutable_poi());
    e->set_distance_m(estimate.distance_m);
    e->set_source(SourceToProto(estimate.source));
    e->set_segment_valid(estimate.segment_valid);
    e->set_segment_near_m(estimate.segment_near_m);
    e->set_segment_far_m(estimate.segment_far_m);
    ToProto(now, request.mutable_joint_state());
    if (!sensor.id.empty()) ToProto(sensor, request.mutable_sensor());
    for (const std::string& name : ptu_joint_names) request.add_ptu_joint_names(name);
    v1::PlanScanResponse window;
    if (grpc::Status s = perception_->PlanScan(&c, request, &window); !s.ok())
      return Answer(s, "perception");
    return orchestration::ScanWindow{.pan = window.pan(),
                                     .tilt_center = window.tilt_center(),
                                     .tilt_range = window.tilt_range(),
                                     .clamped = window.clamped(),
                                     .aim = window.aim(),
                                     .message = window.message()};
  }

  absl::StatusOr<orchestration::CastOutcome> CastRay(const orchestration::Ray& ray,
                                                     orchestration::CastMode mode) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::CastRayRequest request;
    ToProto(ray, request.mutable_ray());
    request.set_mode(mode == orchestration::CastMode::kPaper ? v1::CastRayRequest::PAPER
                                                             : v1::CastRayRequest::REFINED);
    v1::CastRayResponse hit;
    if (grpc::Status s = perception_->CastRay(&c, request, &hit); !s.ok()) {
      // An empty map (a perception restart, a ClearMap) holds nothing along any ray: a miss too.
      if (s.error_code() == grpc::StatusCode::FAILED_PRECONDITION) {
        return orchestration::CastOutcome{.miss_reason = s.error_message()};
      }
      return Answer(s, "perception");
    }
    if (!hit.found()) return orchestration::CastOutcome{.miss_reason = hit.message()};
    return orchestration::CastOutcome{
        .hit =
            orchestration::Hit{.frame_id = hit.frame_id(),
                               .p_BoPoi_B = Vec(hit.poi()),
                               .distance_m = hit.distance_m(),
                               .confidence = hit.confidence(),
                               .refined = hit.quality().refined(),
                               .fit_rms_m = hit.quality().fit_rms_m(),
                               .incidence_rad = hit.quality().incidence_rad(),
                               .points_fitted = static_cast<int>(hit.quality().points_fitted())}};
  }

  absl::StatusOr<std::unique_ptr<orchestration::MapWriter>> BeginInsert() override {
    return std::make_unique<GrpcMapWriter>(perception_, timeouts_.scan_s);
  }

  absl::StatusOr<orchestration::VoxelSet> GetOccupiedVoxels(
      const orchestration::MapRegion& within) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::GetOccupiedVoxelsRequest request;
    wire::ToProto(within.p_MoC_M, request.mutable_within()->mutable_center());
    request.mutable_within()->set_radius(within.radius_m);
    v1::VoxelSet voxels;
    if (grpc::Status s = perception_->GetOccupiedVoxels(&c, request, &voxels); !s.ok())
      return Answer(s, "perception");
    orchestration::VoxelSet out{.frame_id = voxels.frame_id(),
                                .resolution_m = voxels.resolution_m()};
    out.centers.reserve(voxels.centers_size());
    for (const v1::Point& p : voxels.centers()) out.centers.push_back(Vec(p));
    return out;
  }

  absl::StatusOr<int64_t> NewestScanStamp() override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::MapInfo info;
    if (grpc::Status s = perception_->GetMapInfo(&c, {}, &info); !s.ok())
      return Answer(s, "perception");
    return info.newest_scan_stamp_ns();
  }

 private:
  v1::Perception::Stub* perception_;
  CallTimeouts timeouts_;
};

orchestration::PlanOutcome OutcomeOf(v1::PlanPathResponse::Outcome outcome) {
  switch (outcome) {
    case v1::PlanPathResponse::EXACT:
      return orchestration::PlanOutcome::kExact;
    case v1::PlanPathResponse::APPROXIMATE:
      return orchestration::PlanOutcome::kApproximate;
    case v1::PlanPathResponse::INVALID_START:
      return orchestration::PlanOutcome::kInvalidStart;
    case v1::PlanPathResponse::INVALID_GOAL:
      return orchestration::PlanOutcome::kInvalidGoal;
    default:
      return orchestration::PlanOutcome::kTimeout;
  }
}

class GrpcKinematics final : public orchestration::Kinematics {
 public:
  GrpcKinematics(v1::Kinematics::Stub* kinematics, CallTimeouts timeouts)
      : kinematics_(kinematics), timeouts_(timeouts) {}

  absl::StatusOr<Eigen::Isometry3d> ComputeGoalPose(const Eigen::Vector3d& p_BoPoi_B,
                                                    double standoff_m) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::ComputeGoalPoseRequest request;
    wire::ToProto(p_BoPoi_B, request.mutable_poi());
    request.set_standoff_m(standoff_m);
    v1::ComputeGoalPoseResponse goal;
    if (grpc::Status s = kinematics_->ComputeGoalPose(&c, request, &goal); !s.ok())
      return Answer(s, "kinematics");
    absl::StatusOr<Eigen::Isometry3d> X_BG = wire::FromProto(goal.goal(), "goal");
    if (!X_BG.ok())
      return absl::InternalError(
          absl::StrCat("kinematics answered a bad goal: ", X_BG.status().message()));
    return X_BG;
  }

  absl::StatusOr<orchestration::IkSolutions> SolveIk(
      const Eigen::Isometry3d& X_BG, const orchestration::JointState& current) override {
    grpc::ClientContext c;
    SetDeadline(&c, timeouts_.call_s);
    v1::SolveIkRequest request;
    wire::ToProto(X_BG, request.mutable_pose());
    request.set_mode(v1::SolveIkRequest::AUTO);
    ToProto(current, request.mutable_current());
    v1::SolveIkResponse solved;
    if (grpc::Status s = kinematics_->SolveIk(&c, request, &solved); !s.ok())
      return Answer(s, "kinematics");
    orchestration::IkSolutions out{
        .distances = {solved.distances().begin(), solved.distances().end()},
        .mode = solved.mode_used()};
    for (const v1::JointState& q : solved.solutions()) out.solutions.push_back(FromProto(q));
    return out;
  }

  absl::StatusOr<orchestration::PathPlan> PlanPath(const orchestration::PathRequest& r) override {
    grpc::ClientContext c;
    SetDeadline(&c, r.max_planning_time_s + timeouts_.plan_slack_s);
    v1::PlanPathRequest request;
    ToProto(r.start, request.mutable_start());
    ToProto(r.goal, request.mutable_goal());
    v1::VoxelSet* voxels = request.mutable_voxels();
    if (r.voxels != nullptr) {
      voxels->set_frame_id(r.voxels->frame_id);
      voxels->set_resolution_m(r.voxels->resolution_m);
      for (const Eigen::Vector3d& p : r.voxels->centers) wire::ToProto(p, voxels->add_centers());
    }
    wire::ToProto(r.allowed_zone_center_B, request.mutable_allowed_zone_center());
    request.set_allowed_zone_radius_m(r.allowed_zone_radius_m);
    request.set_max_planning_time_s(r.max_planning_time_s);
    request.set_stop_at_corners(r.stop_at_corners);
    v1::PlanPathResponse planned;
    if (grpc::Status s = kinematics_->PlanPath(&c, request, &planned); !s.ok())
      return Answer(s, "kinematics");
    return orchestration::PathPlan{.outcome = OutcomeOf(planned.outcome()),
                                   .message = planned.message(),
                                   .trajectory = FromProto(planned.trajectory())};
  }

 private:
  v1::Kinematics::Stub* kinematics_;
  CallTimeouts timeouts_;
};

}  // namespace

void SetDeadline(grpc::ClientContext* context, double seconds) {
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(1000 * seconds)));
}

absl::StatusOr<orchestration::MobileBaseInfo> BaseFromProto(const v1::MobileBaseInfo& base) {
  orchestration::MobileBaseInfo out{
      .id = base.id(),
      .odom_frame = base.odom_frame(),
      .base_link = base.base_link(),
      .joint_names = {base.joint_names().begin(), base.joint_names().end()},
      .limits = {.max_speed_mps = base.max_speed_mps(),
                 .max_yaw_rate_rps = base.max_yaw_rate_rps(),
                 .max_acceleration_mps2 = base.max_acceleration_mps2(),
                 .max_yaw_acceleration_rps2 = base.max_yaw_acceleration_rps2()},
      .max_drive_m = base.max_drive_m()};
  for (const v1::Point2D& corner : base.footprint())
    out.footprint.emplace_back(corner.x(), corner.y());
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  const bool ok = !out.odom_frame.empty() && !out.base_link.empty() &&
                  out.joint_names.size() == 3 && out.footprint.size() >= 3 &&
                  std::all_of(out.footprint.begin(), out.footprint.end(),
                              [](const Eigen::Vector2d& c) { return c.allFinite(); }) &&
                  positive(out.limits.max_speed_mps) && positive(out.limits.max_yaw_rate_rps) &&
                  positive(out.limits.max_acceleration_mps2) &&
                  positive(out.limits.max_yaw_acceleration_rps2) && positive(out.max_drive_m);
  if (!ok) {
    return absl::FailedPreconditionError(absl::StrCat(
        "gateway: the robot description's base '", base.id(),
        "' needs its frames, three joints, a footprint of 3 or more finite corners and positive "
        "limits"));
  }
  return out;
}

absl::StatusOr<std::string> MapFrameOf(v1::Perception::Stub* perception, CallTimeouts timeouts) {
  grpc::ClientContext c;
  SetDeadline(&c, timeouts.call_s);
  v1::MapInfo info;
  if (grpc::Status s = perception->GetMapInfo(&c, {}, &info); !s.ok())
    return Answer(s, "perception");
  return info.frame_id();
}

std::unique_ptr<orchestration::Devices> MakeGrpcDevices(v1::HardwareGateway::Stub* gateway,
                                                        CallTimeouts timeouts) {
  return std::make_unique<GrpcDevices>(gateway, timeouts);
}
std::unique_ptr<orchestration::Perception> MakeGrpcPerception(v1::Perception::Stub* perception,
                                                              CallTimeouts timeouts) {
  return std::make_unique<GrpcPerception>(perception, timeouts);
}
std::unique_ptr<orchestration::Kinematics> MakeGrpcKinematics(v1::Kinematics::Stub* kinematics,
                                                              CallTimeouts timeouts) {
  return std::make_unique<GrpcKinematics>(kinematics, timeouts);
}

orchestration::JointState FromProto(const v1::JointState& joints) {
  return {.stamp_ns = joints.header().stamp_ns(),
          .names = {joints.name().begin(), joints.name().end()},
          .positions = {joints.position().begin(), joints.position().end()}};
}

void ToProto(const orchestration::JointState& joints, v1::JointState* out) {
  out->mutable_header()->set_stamp_ns(joints.stamp_ns);
  for (size_t i = 0; i < joints.names.size() && i < joints.positions.size(); ++i) {
    out->add_name(joints.names[i]);
    out->add_position(joints.positions[i]);
  }
}

orchestration::Trajectory FromProto(const v1::JointTrajectory& trajectory) {
  orchestration::Trajectory out{
      .joint_names = {trajectory.joint_names().begin(), trajectory.joint_names().end()}};
  for (const v1::JointTrajectoryPoint& p : trajectory.points()) {
    out.points.push_back({.positions = {p.positions().begin(), p.positions().end()},
                          .velocities = {p.velocities().begin(), p.velocities().end()},
                          .time_from_start_ns = p.time_from_start_ns()});
  }
  return out;
}

void ToProto(const orchestration::Trajectory& trajectory, v1::JointTrajectory* out) {
  for (const std::string& name : trajectory.joint_names) out->add_joint_names(name);
  for (const orchestration::TrajectoryPoint& p : trajectory.points) {
    v1::JointTrajectoryPoint* point = out->add_points();
    for (double q : p.positions) point->add_positions(q);
    for (double v : p.velocities) point->add_velocities(v);
    point->set_time_from_start_ns(p.time_from_start_ns);
  }
}

void ToProto(const orchestration::Ray& ray, v1::Ray* out) {
  out->mutable_header()->set_frame_id(ray.frame_id);
  wire::ToProto(ray.origin, out->mutable_origin());
  wire::ToProto(ray.direction, out->mutable_direction());
}

void ToProto(const orchestration::RangeSensorInfo& sensor, v1::RangeSensorInfo* out) {
  out->set_id(sensor.id);
  out->set_kind(wire::ToProto(sensor.kind));
  out->set_frame_id(sensor.frame_id);
  out->set_mount_link(sensor.mount_link);
  wire::ToProto(sensor.X_LS, out->mutable_mount());
  wire::ToProto(sensor.view, out->mutable_view());
}

absl::StatusOr<orchestration::RangeSensorInfo> FromProto(const v1::RangeSensorInfo& sensor) {
  const std::string field = absl::StrCat("range sensor '", sensor.id(), "'");
  absl::StatusOr<Eigen::Isometry3d> X_LS = wire::FromProto(sensor.mount(), field + " mount");
  if (!X_LS.ok()) return X_LS.status();
  orchestration::RangeSensorInfo out{.id = sensor.id(),
                                     .kind = wire::FromProto(sensor.kind()),
                                     .frame_id = sensor.frame_id(),
                                     .mount_link = sensor.mount_link(),
                                     .X_LS = *X_LS};
  if (out.kind == geometry::SensorKind::kSwept2d && !sensor.has_view()) return out;
  absl::StatusOr<geometry::FieldOfView> view = wire::FromProto(sensor.view(), field + " view");
  if (!view.ok()) return view.status();
  out.view = *view;
  return out;
}

}  // namespace designate::orchestrator_service
