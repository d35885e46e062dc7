// The Designate RPC: the lease, the audit log and the session around the orchestration library's
// pipeline (libs/orchestration/designation.h), whose ports are the peers' gRPC stubs.
#include <chrono>

#include "absl/strings/str_cat.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "proto/wire/enums.h"
#include "proto/wire/pipeline.h"
#include "proto/wire/status.h"
#include "services/orchestrator/grpc_ports.h"
#include "services/orchestrator/orchestrator_service.h"

namespace designate::orchestrator_service {
namespace {

using wire::ToProto;

int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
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

orchestration::RobotContext RobotOf(const Session& session,
                                    orchestration::WriteFailures* write_failures) {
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
          .write_failures = write_failures,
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
  c.robot = RobotOf(*c.session, &write_failures_);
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
  // A Stop after this point cancels it, as does the client going away.
  const uint64_t stops_before = stops_.load();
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
  const orchestration::CancelFn cancelled = [this, context, stops_before] {
    return context->IsCancelled() || stops_.load() != stops_before;
  };
  const absl::Status status = orchestration::RunDesignation(
      pipeline_request, robot, settings_.pipeline, peers->ports(), &sweeps_,
      [&](const orchestration::Event& e) {
        const v1::DesignateEvent event = ToProto(e, robot.base_frame, result);
        watchers_.Publish(result->designation_id(), event);
        writer->Write(event);
      },
      cancelled, &found);
  ToProto(found, robot.base_frame, result);
  if (status.code() == absl::StatusCode::kCancelled && stops_.load() != stops_before) {
    return absl::CancelledError(absl::StrCat(status.message(), " (by a Stop)"));
  }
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
  write_failures_.Record("audit_write_failures", audit_->Start(record), record.started_ns);
  watchers_.Begin(record.designation_id, client, logged, record.started_ns);
  absl::Status status = absl::OkStatus();
  {
    // An executing designation holds the arm until it ends, however it ends.
    std::optional<orchestration::ArmLeases::Lease> lease;
    if (request->execute()) {
      absl::StatusOr<orchestration::ArmLeases::Lease> taken = arm_leases_.Take(client);
      if (taken.ok()) {
        lease.emplace(*std::move(taken));
      } else {
        status = taken.status();
      }
    }
    if (status.ok()) status = RunPipeline(context, *request, writer, &result);
  }
  if (status.code() == absl::StatusCode::kUnavailable) {
    DropSession();  // set up again once the peer is back.
  }
  record.finished_ns = WallNowNs();
  record.outcome = status.ok() ? "OK" : absl::StatusCodeToString(status.code());
  record.message = std::string(status.message());
  record.result = result.SerializeAsString();
  write_failures_.Record("audit_write_failures", audit_->Finish(record), record.finished_ns);
  watchers_.End(record.designation_id, status);
  return wire::ToGrpcStatus(status);
}

}  // namespace designate::orchestrator_service
