// The orchestrator's session: starting one (the description, the arm loaded into kinematics, a
// joint history) and the hooks through which libs/orchestration/session_keeper.h decides when to
// keep it; the state follower that feeds its joint history.

#include <spdlog/spdlog.h>

#include "absl/strings/str_cat.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/pipeline.h"
#include "proto/wire/status.h"
#include "services/orchestrator/grpc_ports.h"
#include "services/orchestrator/orchestrator_service.h"

namespace designate::orchestrator_service {

absl::Status OrchestratorService::StartSession(Session* session) {
  auto gateway = Gateway();
  auto kinematics = Kinematics();
  if (!gateway.ok()) return gateway.status();
  if (!kinematics.ok()) return kinematics.status();
  {
    grpc::ClientContext context;
    SetDeadline(&context, settings_.call_timeout_s);
    if (grpc::Status s = (*gateway)->GetRobotDescription(&context, {}, &session->description);
        !s.ok()) {
      return wire::FromGrpcStatus(s, "gateway");
    }
  }
  for (const v1::DeviceInfo& device : session->description.devices()) {
    if (device.kind() != v1::DeviceInfo::RANGE_SENSOR || !device.has_range_sensor()) continue;
    absl::StatusOr<orchestration::RangeSensorInfo> sensor = wire::FromProto(device.range_sensor());
    if (!sensor.ok()) {
      return absl::FailedPreconditionError(
          absl::StrCat("gateway: the robot description: ", sensor.status().message()));
    }
    session->sensors.push_back(*std::move(sensor));
  }
  if (session->description.has_base()) {
    absl::StatusOr<orchestration::MobileBaseInfo> base =
        wire::FromProto(session->description.base());
    if (!base.ok()) {
      return absl::Status(base.status().code(), absl::StrCat("gateway: ", base.status().message()));
    }
    session->base = *std::move(base);
  }
  {
    grpc::ClientContext context;
    SetDeadline(&context, 60.0);  // finding always-colliding link pairs takes a while.
    v1::LoadRobotRequest load;
    load.set_urdf(session->description.urdf());
    load.set_base_link(session->description.arm_base_link());
    load.set_tip_link(session->description.arm_tip_link());
    *load.mutable_end_effector() = session->description.end_effector();
    v1::LoadRobotResponse loaded;
    if (grpc::Status s = (*kinematics)->LoadRobot(&context, load, &loaded); !s.ok()) {
      return wire::FromGrpcStatus(s, "kinematics");
    }
    *session->workspace.mutable_sphere() = loaded.workspace().sphere();
    session->workspace = loaded.workspace();
  }
  absl::StatusOr<robot_model::RobotModel> model =
      robot_model::ParseUrdf(session->description.urdf());
  if (!model.ok())
    return absl::Status(model.status().code(),
                        absl::StrCat("the gateway's URDF: ", model.status().message()));
  absl::StatusOr<std::unique_ptr<robot_model::TransformBuffer>> history =
      robot_model::TransformBuffer::Create(*std::move(model),
                                           {.history_s = 120.0, .hold_latest_s = 0.5});
  if (!history.ok()) return history.status();
  session->history = *std::move(history);
  return absl::OkStatus();
}

absl::StatusOr<std::string> OrchestratorService::GatewayDescriptionHash() const {
  auto gateway = Gateway();
  if (!gateway.ok()) return gateway.status();
  grpc::ClientContext context;
  SetDeadline(&context, settings_.call_timeout_s);
  v1::GetRobotDescriptionRequest request;
  request.set_hash_only(true);  // not the URDF and every device, once per designation.
  v1::RobotDescription description;
  if (grpc::Status s = (*gateway)->GetRobotDescription(&context, request, &description); !s.ok())
    return wire::FromGrpcStatus(s, "gateway");
  return description.content_hash();
}

absl::StatusOr<bool> OrchestratorService::KinematicsHoldsTheArm(const Session& session) const {
  auto kinematics = Kinematics();
  if (!kinematics.ok()) return kinematics.status();
  grpc::ClientContext context;
  SetDeadline(&context, settings_.call_timeout_s);
  v1::Workspace workspace;
  const grpc::Status s = (*kinematics)->GetWorkspace(&context, {}, &workspace);
  if (s.error_code() == grpc::StatusCode::FAILED_PRECONDITION) return false;  // no robot loaded.
  if (!s.ok()) return wire::FromGrpcStatus(s, "kinematics");
  return workspace.SerializeAsString() == session.workspace.SerializeAsString();
}

orchestration::SessionKeeper<Session>::Hooks OrchestratorService::SessionHooks() {
  return {
      .hash_of = [](const Session& session) { return session.description.content_hash(); },
      .description_hash = [this] { return GatewayDescriptionHash(); },
      .holds_arm = [this](const Session& session) -> absl::StatusOr<bool> {
        absl::StatusOr<bool> held = KinematicsHoldsTheArm(session);
        if (held.ok() && !*held) {
          spdlog::warn("kinematics lost the robot's arm (restarted?): loading it again");
        }
        return held;
      },
      .start = [this]() -> absl::StatusOr<std::shared_ptr<Session>> {
        auto session = std::make_shared<Session>();
        if (absl::Status s = StartSession(session.get()); !s.ok()) return s;
        return session;
      },
      .following = [this] { return following_.load(); },
      .follow =
          [this](std::shared_ptr<Session> session) { FollowInBackground(std::move(session)); },
  };
}

void OrchestratorService::FollowInBackground(std::shared_ptr<Session> session) {
  MutexLock follower(&follower_mutex_);
  if (shutting_down_) return;
  if (state_thread_.joinable()) {
    {
      MutexLock context_lock(&state_context_mutex_);
      if (state_context_ != nullptr) state_context_->TryCancel();
    }
    state_thread_.join();
  }
  following_ = true;
  state_thread_ = std::thread([this, session] {
    FollowRobotState(session);
    following_ = false;
  });
}

// Feeds the session's joint history from the gateway's state stream until shutdown, the session
// is replaced, or the stream breaks.
void OrchestratorService::FollowRobotState(std::shared_ptr<Session> session) {
  auto gateway = Gateway();
  if (!gateway.ok()) return;
  grpc::ClientContext context;
  {
    MutexLock lock(&state_context_mutex_);
    if (shutting_down_) return;
    state_context_ = &context;
  }
  v1::StreamRobotStateRequest request;
  request.set_rate_hz(50);
  auto reader = (*gateway)->StreamRobotState(&context, request);
  spdlog::info("following the gateway's robot state (joint history of the session)");
  v1::RobotState state;
  while (!shutting_down_ && reader->Read(&state)) {
    const auto& j = state.joints();
    if (absl::Status added = session->history->AddJointState(
            j.header().stamp_ns(), {j.name().begin(), j.name().end()},
            {j.position().begin(), j.position().end()});
        !added.ok()) {
      write_failures_.Record("joint_history_rejected", added, j.header().stamp_ns());
    }
    watchers_.SetMotion(state.stopped(), state.arm_moving(), state.ptu_moving(),
                        state.base_moving());
  }
  context.TryCancel();
  // Cancelled: this thread was replaced (a new session) or the server stops; no warning then.
  if (const grpc::Status s = reader->Finish();
      !shutting_down_ && !s.ok() && s.error_code() != grpc::StatusCode::CANCELLED) {
    spdlog::warn(
        "the gateway's robot-state stream ended ({}); followed again at the next "
        "designation",
        s.error_message());
  }
  MutexLock lock(&state_context_mutex_);
  state_context_ = nullptr;
}

}  // namespace designate::orchestrator_service
