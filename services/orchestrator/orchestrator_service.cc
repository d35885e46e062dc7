#include "services/orchestrator/orchestrator_service.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "libs/config/config_node.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/limits.h"
#include "proto/wire/pipeline.h"
#include "proto/wire/status.h"
#include "proto/wire/tls.h"
#include "services/chassis/relay_cancel.h"
#include "services/orchestrator/grpc_ports.h"

namespace designate::orchestrator_service {
namespace {

template <typename Service>
absl::StatusOr<std::unique_ptr<typename Service::Stub>> StubFor(const chassis::PeerChannels* peers,
                                                                chassis::Peer peer) {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = peers->Get(peer);
  if (!channel.ok()) return channel.status();
  return Service::NewStub(*channel);
}

}  // namespace

OrchestratorService::OrchestratorService(const chassis::PeerChannels* peers,
                                         OrchestratorSettings settings,
                                         std::unique_ptr<AuditLog> audit)
    : peers_(peers), settings_(std::move(settings)), audit_(std::move(audit)) {}

OrchestratorService::~OrchestratorService() { StopBackgroundWork(); }

void OrchestratorService::StopBackgroundWork() {
  sessions_.Shutdown();  // no new session (and state thread) from here on.
  MutexLock follower(&follower_mutex_);
  shutting_down_ = true;
  {
    MutexLock lock(&state_context_mutex_);
    if (state_context_ != nullptr) state_context_->TryCancel();
  }
  if (state_thread_.joinable()) state_thread_.join();
}

absl::StatusOr<std::unique_ptr<v1::HardwareGateway::Stub>> OrchestratorService::Gateway() const {
  return StubFor<v1::HardwareGateway>(peers_, chassis::Peer::kGateway);
}
absl::StatusOr<std::unique_ptr<v1::Perception::Stub>> OrchestratorService::Perception() const {
  return StubFor<v1::Perception>(peers_, chassis::Peer::kPerception);
}
absl::StatusOr<std::unique_ptr<v1::Kinematics::Stub>> OrchestratorService::Kinematics() const {
  return StubFor<v1::Kinematics>(peers_, chassis::Peer::kKinematics);
}

void OrchestratorService::WaitForPeers(std::chrono::milliseconds patience) const {
  const auto deadline = std::chrono::system_clock::now() + patience;
  for (const chassis::Peer peer :
       {chassis::Peer::kGateway, chassis::Peer::kPerception, chassis::Peer::kKinematics}) {
    peers_->WaitForConnected(peer, deadline);
  }
}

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

grpc::Status OrchestratorService::ListCameras(grpc::ServerContext*,
                                              const v1::ListCamerasRequest* request,
                                              v1::ListCamerasResponse* response) {
  auto gateway = Gateway();
  if (!gateway.ok()) return wire::ToGrpcStatus(gateway.status());
  grpc::ClientContext context;
  SetDeadline(&context, settings_.call_timeout_s);
  grpc::Status s = (*gateway)->ListCameras(&context, *request, response);
  return s.ok() ? s : wire::ToGrpcStatus(wire::FromGrpcStatus(s, "gateway"));
}

grpc::Status OrchestratorService::GetDiagnostics(grpc::ServerContext*,
                                                 const v1::GetDiagnosticsRequest* request,
                                                 v1::GetDiagnosticsResponse* response) {
  auto gateway = Gateway();
  if (!gateway.ok()) return wire::ToGrpcStatus(gateway.status());
  grpc::ClientContext context;
  SetDeadline(&context, settings_.call_timeout_s);
  grpc::Status s = (*gateway)->GetDiagnostics(&context, *request, response);
  if (!s.ok()) return wire::ToGrpcStatus(wire::FromGrpcStatus(s, "gateway"));
  AddOwnDiagnostics(response);
  return grpc::Status::OK;
}

// The orchestrator as a device of its own: what it could not write (docs/orchestrator.md
// "Diagnostics").
void OrchestratorService::AddOwnDiagnostics(v1::GetDiagnosticsResponse* response) const {
  const orchestration::WriteFailures::Snapshot failures = write_failures_.Get();
  v1::DeviceDiagnostics* own = response->add_devices();
  own->set_id("orchestrator");
  own->set_kind("service");
  own->set_driver("orchestrator");
  own->set_state(failures.counts.empty() ? v1::DeviceDiagnostics::OK
                                         : v1::DeviceDiagnostics::DEGRADED);
  own->set_detail(failures.counts.empty() ? "every audit row and joint state written"
                                          : "some writes failed: see counters and last_error");
  for (const char* kind : {"audit_write_failures", "joint_history_rejected"}) {
    const auto it = failures.counts.find(kind);
    (*own->mutable_counters())[kind] = it == failures.counts.end() ? 0 : it->second;
  }
  own->set_last_error(failures.last_error);
  own->set_last_error_stamp_ns(failures.last_error_stamp_ns);
}

grpc::Status OrchestratorService::GetFrame(grpc::ServerContext*, const v1::GetFrameRequest* request,
                                           v1::Frame* frame) {
  auto gateway = Gateway();
  if (!gateway.ok()) return wire::ToGrpcStatus(gateway.status());
  grpc::ClientContext context;
  SetDeadline(&context, settings_.call_timeout_s);
  grpc::Status s = (*gateway)->GetFrame(&context, *request, frame);
  return s.ok() ? s : wire::ToGrpcStatus(wire::FromGrpcStatus(s, "gateway"));
}

grpc::Status OrchestratorService::StreamFrames(grpc::ServerContext* server_context,
                                               const v1::StreamFramesRequest* request,
                                               grpc::ServerWriter<v1::Frame>* writer) {
  auto slot = streams_.Acquire(*server_context, "StreamFrames");
  if (!slot.ok()) return wire::ToGrpcStatus(slot.status());
  auto gateway = Gateway();
  if (!gateway.ok()) return wire::ToGrpcStatus(gateway.status());
  grpc::ClientContext context;
  auto reader = (*gateway)->StreamFrames(&context, *request);
  bool client_gone = false;
  {
    // The gateway's stream is cancelled as soon as the client goes, not at its next frame.
    chassis::RelayCancel relay(server_context, &context);
    v1::Frame frame;
    while (reader->Read(&frame)) {
      if (server_context->IsCancelled() || !writer->Write(frame)) {
        client_gone = true;
        break;
      }
    }
    client_gone = client_gone || relay.client_gone();
  }
  // Cancelled only when the client went away: the gateway's own error (an unknown camera, a bad
  // rate) ends its stream by itself and reaches the client as it is.
  if (client_gone) context.TryCancel();
  grpc::Status s = reader->Finish();
  if (client_gone) return grpc::Status::OK;
  return s.ok() ? s : wire::ToGrpcStatus(wire::FromGrpcStatus(s, "gateway"));
}

absl::Status CheckRequestText(const v1::DesignateRequest& request) {
  if (absl::Status s = wire::CheckText(request.client_id(), "client_id", wire::kMaxIdBytes);
      !s.ok()) {
    return s;
  }
  return wire::CheckText(request.camera_id(), "camera_id", wire::kMaxIdBytes);
}

std::string ClientOf(const grpc::ServerContext& context, const std::string& claimed) {
  if (std::string subject = wire::PeerCertificateSubject(context); !subject.empty()) return subject;
  return claimed.empty() ? context.peer() : claimed;
}

grpc::Status OrchestratorService::Stop(grpc::ServerContext* server_context,
                                       const v1::StopRequest* request, v1::StopResponse*) {
  // Stop is never refused for its text: a client that sends a bad reason still stops the arm,
  // and the text is cut and cleaned before it reaches the log. Every running designation is
  // cancelled first (its calls to the peers are cancelled within kCancelPoll), whether or
  // not the gateway can be reached.
  stops_.fetch_add(1);
  auto gateway = Gateway();
  if (!gateway.ok()) return wire::ToGrpcStatus(gateway.status());
  grpc::ClientContext context;
  SetDeadline(&context, settings_.call_timeout_s);
  v1::GatewayStopRequest stop;
  stop.set_reason(absl::StrCat(
      "Stop from client '",
      wire::Printable(ClientOf(*server_context, request->client_id()), wire::kMaxIdBytes), "'",
      request->reason().empty() ? "" : ": ",
      wire::Printable(request->reason(), wire::kMaxReasonBytes)));
  v1::GatewayStopResponse stopped;
  grpc::Status s = (*gateway)->Stop(&context, stop, &stopped);
  return s.ok() ? s : wire::ToGrpcStatus(wire::FromGrpcStatus(s, "gateway"));
}

grpc::Status OrchestratorService::Resume(grpc::ServerContext*, const v1::OrchestratorResumeRequest*,
                                         v1::OrchestratorResumeResponse*) {
  auto gateway = Gateway();
  if (!gateway.ok()) return wire::ToGrpcStatus(gateway.status());
  grpc::ClientContext context;
  SetDeadline(&context, settings_.call_timeout_s);
  v1::ResumeResponse resumed;
  grpc::Status s = (*gateway)->Resume(&context, {}, &resumed);
  return s.ok() ? s : wire::ToGrpcStatus(wire::FromGrpcStatus(s, "gateway"));
}

grpc::Status OrchestratorService::ListDesignations(grpc::ServerContext*,
                                                   const v1::ListDesignationsRequest* request,
                                                   v1::ListDesignationsResponse* response) {
  if (absl::Status s = wire::CheckText(request->client_id(), "client_id", wire::kMaxIdBytes);
      !s.ok()) {
    return wire::ToGrpcStatus(s);
  }
  if (absl::Status s = wire::CheckAtMost(request->limit(), "limit", kMaxListedDesignations);
      !s.ok()) {
    return wire::ToGrpcStatus(s);
  }
  absl::StatusOr<std::vector<AuditRecord>> records = audit_->List(
      request->limit() == 0 ? 50 : static_cast<int>(request->limit()), request->client_id());
  if (!records.ok()) return wire::ToGrpcStatus(records.status());
  for (const AuditRecord& r : *records) {
    v1::DesignationRecord* out = response->add_designations();
    out->set_designation_id(r.designation_id);
    out->set_client_id(r.client_id);
    out->set_started_ns(r.started_ns);
    out->set_finished_ns(r.finished_ns);
    out->mutable_request()->ParseFromString(r.request);
    out->set_outcome(r.outcome);
    out->set_message(r.message);
    out->mutable_result()->ParseFromString(r.result);
  }
  return grpc::Status::OK;
}

std::string DefaultStateDir() {
  const auto env = [](const char* name) -> std::string {
    const char* value = std::getenv(name);
    return value != nullptr ? value : "";
  };
  if (std::string dir = env("DESIGNATE_STATE_DIR"); !dir.empty()) return dir;
  if (std::string xdg = env("XDG_STATE_HOME"); !xdg.empty()) return xdg + "/designate";
  if (std::string home = env("HOME"); !home.empty()) return home + "/.local/state/designate";
  return "/var/lib/designate";
}

namespace {

// orchestrator.approach: where a mobile base may stand (libs/orchestration/approach.h).
absl::Status ReadApproach(const config::ConfigNode& node, orchestration::ApproachOptions* options) {
  if (!node.node() || node.node().IsNull()) return absl::OkStatus();
  if (absl::Status s = node.CheckKeys({"ground_clearance_m", "robot_height_m", "margin_m",
                                       "near_field_m", "blind_zone_m", "cell_m", "max_bearing_rad",
                                       "max_ik_checks", "max_looks"});
      !s.ok()) {
    return s;
  }
  double checks = options->max_ik_checks, looks = options->max_looks;
  if (absl::Status s = node.ReadInRange({
          {"ground_clearance_m", &options->ground_clearance_m, 0, 1},
          {"robot_height_m", &options->robot_height_m, 0.01, 20},
          {"margin_m", &options->margin_m, 0, 2},
          {"near_field_m", &options->near_field_m, 0, 5},
          {"blind_zone_m", &options->blind_zone_m, 0, 5},
          {"cell_m", &options->cell_m, 0.01, 1},
          {"max_bearing_rad", &options->max_bearing_rad, 0, M_PI},
          {"max_ik_checks", &checks, 1, 10000},
          {"max_looks", &looks, 0, 10},
      });
      !s.ok()) {
    return s;
  }
  options->max_ik_checks = static_cast<int>(checks);
  options->max_looks = static_cast<int>(looks);
  return absl::OkStatus();
}

absl::Status ReadSettings(const config::ConfigNode& node, OrchestratorSettings* settings) {
  orchestration::DesignationOptions& pipeline = settings->pipeline;
  if (absl::Status s = node.CheckKeys(
          {"audit_db", "reuse_age_s", "standoff_m", "call_timeout_s", "scan_timeout_s",
           "plan_time_s", "allowed_zone_extra_m", "max_solutions_tried", "min_confidence",
           "max_incidence_deg", "max_passed_m", "stream_wait_s", "stop_at_corners", "approach"});
      !s.ok()) {
    return s;
  }
  if (absl::Status s = ReadApproach(node.Child("approach"), &pipeline.approach); !s.ok()) return s;
  absl::StatusOr<std::string> db = node.String("audit_db", settings->audit_db);
  if (!db.ok()) return db.status();
  settings->audit_db = *db;
  struct Number {
    const char* key;
    double* value;
    bool allow_zero;
  };
  for (const Number& n : {Number{"reuse_age_s", &pipeline.reuse_age_s, true},
                          Number{"standoff_m", &pipeline.standoff_m, true},
                          Number{"call_timeout_s", &settings->call_timeout_s, false},
                          Number{"scan_timeout_s", &settings->scan_timeout_s, false},
                          Number{"plan_time_s", &pipeline.plan_time_s, false},
                          Number{"allowed_zone_extra_m", &pipeline.allowed_zone_extra_m, true},
                          Number{"max_passed_m", &pipeline.max_passed_m, true},
                          Number{"stream_wait_s", &pipeline.stream_wait_s, false}}) {
    absl::StatusOr<double> v = node.Positive(n.key, *n.value, n.allow_zero);
    if (!v.ok()) return v.status();
    *n.value = *v;
  }
  absl::StatusOr<bool> stop = node.Bool("stop_at_corners", pipeline.stop_at_corners);
  if (!stop.ok()) return stop.status();
  pipeline.stop_at_corners = *stop;
  absl::StatusOr<double> tries =
      node.Positive("max_solutions_tried", pipeline.max_solutions_tried, false);
  if (!tries.ok()) return tries.status();
  pipeline.max_solutions_tried = static_cast<int>(*tries);
  absl::StatusOr<double> confidence = node.InRange("min_confidence", pipeline.min_confidence, 0, 1);
  if (!confidence.ok()) return confidence.status();
  pipeline.min_confidence = *confidence;
  absl::StatusOr<double> incidence =
      node.InRange("max_incidence_deg", pipeline.max_incidence_deg, 0, 90);
  if (!incidence.ok()) return incidence.status();
  pipeline.max_incidence_deg = *incidence;
  return pipeline.Validate();
}

// The audit database's path: the config's (relative to the config file), else the state
// directory's.
absl::StatusOr<std::string> AuditPath(const std::string& configured, const std::string& base_dir) {
  if (configured == ":memory:") return configured;
  if (configured.empty()) {
    const std::filesystem::path dir = DefaultStateDir();
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) {
      return absl::UnavailableError(
          absl::StrCat("the state directory '", dir.string(), "' cannot be made: ", error.message(),
                       " (set DESIGNATE_STATE_DIR or orchestrator.audit_db)"));
    }
    return (dir / "designations.db").string();
  }
  if (!base_dir.empty() && !std::filesystem::path(configured).is_absolute()) {
    return (std::filesystem::path(base_dir) / configured).string();
  }
  return configured;
}

}  // namespace

absl::StatusOr<chassis::NamedService> BuildOrchestratorService(const YAML::Node& document,
                                                               const std::string& base_dir,
                                                               const chassis::PeerChannels* peers) {
  OrchestratorSettings settings;
  try {
    const config::ConfigNode node(
        document.IsMap() && document["orchestrator"] ? document["orchestrator"] : YAML::Node(),
        "orchestrator");
    if (node.node() && !node.node().IsNull()) {
      if (absl::Status s = ReadSettings(node, &settings); !s.ok()) return s;
    }
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("section 'orchestrator': ", e.what()));
  }
  absl::StatusOr<std::string> path = AuditPath(settings.audit_db, base_dir);
  if (!path.ok()) return path.status();
  absl::StatusOr<std::unique_ptr<AuditLog>> audit = AuditLog::Open(*path);
  if (!audit.ok()) return audit.status();
  spdlog::info("orchestrator: audit log at {}", *path);
  auto service = std::make_unique<OrchestratorService>(peers, settings, *std::move(audit));
  OrchestratorService* raw = service.get();
  return chassis::NamedService{v1::Orchestrator::service_full_name(), std::move(service),
                               [raw] { raw->StopBackgroundWork(); }};
}

}  // namespace designate::orchestrator_service
