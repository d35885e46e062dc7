#include "services/orchestrator/orchestrator_service.h"

#include <spdlog/spdlog.h>

#include "absl/strings/str_cat.h"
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

}  // namespace designate::orchestrator_service
