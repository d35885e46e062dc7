// The Designate RPC: the lease, the audit log and the session around the orchestration library's
// pipeline (libs/orchestration/designation.h), whose ports are the peers' gRPC stubs.
#include <chrono>

#include "absl/strings/str_cat.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "proto/wire/status.h"
#include "services/orchestrator/grpc_ports.h"
#include "services/orchestrator/orchestrator_service.h"

namespace designate::orchestrator_service {
namespace {

// The ports' conversions (grpc_ports.h) and this file's, as one overload set.
using orchestrator_service::ToProto;

int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

v1::Stage ToProto(orchestration::Stage stage) {
  v1::Stage out = v1::STAGE_UNSPECIFIED;
  (void)v1::Stage_Parse(orchestration::StageName(stage), &out);
  return out;
}

void ToProto(const Eigen::Vector3d& p_BoP_B, const std::string& frame, v1::PointStamped* out) {
  out->mutable_header()->set_frame_id(frame);
  wire::ToProto(p_BoP_B, out->mutable_point());
}

void ToProto(const orchestration::ApproachPlan& plan, v1::Approach* out) {
  out->set_forward_m(plan.displacement.x());
  out->set_left_m(plan.displacement.y());
  out->set_heading_rad(plan.displacement.z());
  out->set_distance_m(plan.distance_m);
  out->set_drive_time_s(plan.drive_time_s);
  out->mutable_goal()->set_x(plan.goal.x);
  out->mutable_goal()->set_y(plan.goal.y);
  out->mutable_goal()->set_yaw(plan.goal.yaw);
  out->set_driven(plan.driven);
  for (const geometry::Pose2d& via : plan.via) {
    v1::Pose2D* pose = out->add_via();
    pose->set_x(via.x);
    pose->set_y(via.y);
    pose->set_yaw(via.yaw);
  }
  for (const Eigen::Vector3d& p_B : plan.outline_B) wire::ToProto(p_B, out->add_outline());
  for (const Eigen::Vector3d& p_B : plan.route_B) wire::ToProto(p_B, out->add_route());
}

void ToProto(const orchestration::DesignationResult& r, const std::string& base_frame,
             v1::DesignateResult* out) {
  // Filled afresh each time (at DONE and at the end): repeated fields must not accumulate.
  const std::string designation_id = out->designation_id();
  out->Clear();
  out->set_designation_id(designation_id);
  if (r.camera) {
    wire::ToProto(r.camera->calibration, out->mutable_camera_info());
    out->mutable_camera_info()->mutable_header()->set_frame_id(r.camera->frame_id);
    v1::TransformStamped* pose = out->mutable_camera_pose();
    pose->mutable_header()->set_frame_id(base_frame);
    pose->mutable_header()->set_stamp_ns(r.camera_stamp_ns);
    pose->set_child_frame_id(r.camera->frame_id);
    wire::ToProto(r.X_BC, pose->mutable_transform());
  }
  if (r.p_BoEstimate_B) ToProto(*r.p_BoEstimate_B, base_frame, out->mutable_estimated_poi());
  if (r.refined) {
    ToProto(r.refined->p_BoPoi_B, r.refined->frame_id, out->mutable_refined_poi());
    v1::PoiQuality* quality = out->mutable_poi_quality();
    quality->set_refined(r.refined->refined);
    quality->set_fit_rms_m(r.refined->fit_rms_m);
    quality->set_incidence_rad(r.refined->incidence_rad);
    quality->set_points_fitted(r.refined->points_fitted);
    quality->set_confidence(r.refined->confidence);
    quality->set_passed_m(r.refined->passed_m);
  }
  if (r.X_BG) wire::ToProto(*r.X_BG, out->mutable_goal_pose());
  if (r.joint_solution) ToProto(*r.joint_solution, out->mutable_joint_solution());
  out->set_ik_mode(r.ik_mode);
  if (!r.path.points.empty()) ToProto(r.path, out->mutable_path());
  out->set_executed(r.executed);
  out->set_swept(r.swept);
  if (r.approach) ToProto(*r.approach, out->mutable_approach());
  if (r.sensor) {
    out->set_sensor_id(r.sensor->id);
    out->set_sensor_kind(wire::ToProto(r.sensor->kind));
  }
  for (const orchestration::StageTime& t : r.stage_times) {
    v1::StageTime* time = out->add_stage_times();
    time->set_stage(ToProto(t.stage));
    time->set_device_time_ns(t.device_ns);
    time->set_compute_time_ns(t.compute_ns);
  }
}

v1::DesignateEvent ToProto(const orchestration::Event& e, const std::string& base_frame,
                           v1::DesignateResult* result) {
  v1::DesignateEvent event;
  event.set_stage(ToProto(e.stage));
  event.set_message(e.message);
  if (e.ray) ToProto(*e.ray, event.mutable_ray());
  if (e.point) ToProto(*e.point, base_frame, event.mutable_point());
  if (e.pose) wire::ToProto(*e.pose, event.mutable_pose());
  if (e.approach) ToProto(*e.approach, event.mutable_approach());
  if (e.result != nullptr) {
    ToProto(*e.result, base_frame, result);
    *event.mutable_result() = *result;
  }
  return event;
}

orchestration::RobotContext RobotOf(const Session& session) {
  const v1::RobotDescription& d = session.description;
  const v1::Sphere& sphere = session.workspace.sphere();
  return {.base_frame = d.arm_base_link(),
          .arm_joint_names = {d.arm_joint_names().begin(), d.arm_joint_names().end()},
          .ptu_joint_names = {d.ptu_joint_names().begin(), d.ptu_joint_names().end()},
          .sensors = session.sensors,
          .bounds = {.workspace_center_B = {sphere.center().x(), sphere.center().y(),
                                            sphere.center().z()},
                     .workspace_radius_m = sphere.radius(),
                     .collision_radius_m = session.workspace.collision_radius_m(),
                     .ground_point_B = {d.ground_point().x(), d.ground_point().y(),
                                        d.ground_point().z()},
                     .ground_normal_B = {d.ground_normal().x(), d.ground_normal().y(),
                                         d.ground_normal().z()}},
          .history = session.history.get(),
          .base = session.base};
}

orchestration::DesignationRequest RequestOf(const v1::DesignateRequest& r) {
  return {.camera_id = r.camera_id(),
          .pixel = {r.pixel().u(), r.pixel().v()},
          .frame_stamp_ns = r.frame_stamp_ns(),
          .standoff_m = r.standoff_m(),
          .execute = r.execute(),
          .allow_base_motion = r.allow_base_motion()};
}

}  // namespace

absl::StatusOr<OrchestratorService::Connection> OrchestratorService::Connect(
    const std::string& prefix) {
  WaitForPeers(std::chrono::milliseconds(2000));
  Connection c;
  absl::StatusOr<std::shared_ptr<Session>> session = GetSession();
  if (!session.ok())
    return absl::Status(session.status().code(), absl::StrCat(prefix, session.status().message()));
  c.session = *std::move(session);
  auto gateway = Gateway();
  auto perception = Perception();
  auto kinematics = Kinematics();
  for (const absl::Status& s : {gateway.status(), perception.status(), kinematics.status()}) {
    if (!s.ok()) return s;
  }
  c.gateway = *std::move(gateway);
  c.perception = *std::move(perception);
  c.kinematics = *std::move(kinematics);
  const CallTimeouts timeouts{.call_s = settings_.call_timeout_s,
                              .scan_s = settings_.scan_timeout_s,
                              .plan_slack_s = settings_.call_timeout_s};
  c.devices = MakeGrpcDevices(c.gateway.get(), timeouts);
  c.perceiver = MakeGrpcPerception(c.perception.get(), timeouts);
  c.solver = MakeGrpcKinematics(c.kinematics.get(), timeouts);
  c.robot = RobotOf(*c.session);
  absl::StatusOr<std::string> map_frame = MapFrameOf(c.perception.get(), timeouts);
  if (!map_frame.ok())
    return absl::Status(map_frame.status().code(),
                        absl::StrCat(prefix, map_frame.status().message()));
  c.robot.map_frame = *map_frame;
  return c;
}

absl::Status OrchestratorService::RunPipeline(grpc::ServerContext* context,
                                              const v1::DesignateRequest& request,
                                              grpc::ServerWriter<v1::DesignateEvent>* writer,
                                              v1::DesignateResult* result) {
  const orchestration::DesignationRequest pipeline_request = RequestOf(request);
  // Bad input fails at once, before waiting on peers or setting up a session.
  if (absl::Status s = orchestration::ValidateRequest(pipeline_request, settings_.pipeline);
      !s.ok()) {
    return s;
  }
  absl::StatusOr<Connection> peers = Connect("RAY: ");
  if (!peers.ok()) return peers.status();
  const orchestration::RobotContext& robot = peers->robot;
  orchestration::DesignationResult found;
  const absl::Status status = orchestration::RunDesignation(
      pipeline_request, robot, settings_.pipeline, peers->ports(), &sweeps_,
      [&](const orchestration::Event& e) {
        const v1::DesignateEvent event = ToProto(e, robot.base_frame, result);
        watchers_.Publish(result->designation_id(), event);
        writer->Write(event);
      },
      [context] { return context->IsCancelled(); }, &found);
  ToProto(found, robot.base_frame, result);
  return status;
}

grpc::Status OrchestratorService::Designate(grpc::ServerContext* context,
                                            const v1::DesignateRequest* request,
                                            grpc::ServerWriter<v1::DesignateEvent>* writer) {
  if (absl::Status s = CheckRequestText(*request); !s.ok()) return wire::ToGrpcStatus(s);
  auto slot = streams_.Acquire(*context, "Designate");
  if (!slot.ok()) return wire::ToGrpcStatus(slot.status());
  const std::string client = ClientOf(*context, request->client_id());
  v1::DesignateResult result;
  result.set_designation_id(absl::StrCat("d", WallNowNs(), "-", counter_++));
  v1::DesignateRequest logged = *request;
  logged.set_client_id(client);
  AuditRecord record{.designation_id = result.designation_id(),
                     .client_id = client,
                     .started_ns = WallNowNs(),
                     .request = logged.SerializeAsString(),
                     .outcome = "RUNNING"};
  (void)audit_->Start(record);
  watchers_.Begin(record.designation_id, client, logged, record.started_ns);
  absl::Status status = absl::OkStatus();
  if (request->execute()) status = TakeArm(client);
  if (status.ok()) {
    status = RunPipeline(context, *request, writer, &result);
    if (request->execute()) ReleaseArm(client);
    if (status.code() == absl::StatusCode::kUnavailable)
      DropSession();  // set up again once the peer is back.
  }
  record.finished_ns = WallNowNs();
  record.outcome = status.ok() ? "OK" : absl::StatusCodeToString(status.code());
  record.message = std::string(status.message());
  record.result = result.SerializeAsString();
  (void)audit_->Finish(record);
  watchers_.End(record.designation_id, status);
  return wire::ToGrpcStatus(status);
}

}  // namespace designate::orchestrator_service
