#include "services/chassis/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "grpc/health/v1/health.pb.h"
#include "services/chassis/unix_socket.h"

namespace designate::chassis {
namespace {

/// Splits "host:port" / "[v6]:port"; false when there is no numeric port.
bool SplitHostPort(const std::string& address, std::string* host, int* port) {
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  *host = address.substr(0, colon);
  return absl::SimpleAtoi(address.substr(colon + 1), port) && *port >= 0 && *port <= 65535;
}

bool IsLoopback(std::string host) {
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  return host == "localhost" || host == "::1" || absl::StartsWith(host, "127.");
}

}  // namespace

std::string RolesWarning(const ServerOptions& options,
                         const std::vector<std::string>& service_names) {
  std::string host;
  int port = 0;
  // A Unix socket is reached only through the file system, whose permissions guard it.
  if (options.listen_address.empty() || IsUnixAddress(options.listen_address) ||
      !SplitHostPort(options.listen_address, &host, &port) || IsLoopback(host)) {
    return "";
  }
  std::vector<std::string> internal;
  for (const std::string& name : service_names) {
    if (name != "designate.v1.Orchestrator") internal.push_back(name);
  }
  if (internal.empty()) return "";
  if (options.tls && !options.tls->allowed_clients.empty()) return "";
  return absl::StrCat(
      absl::StrJoin(internal, ", "), " on ", options.listen_address,
      options.tls ? " with TLS but no server.tls.allowed_clients: any certificate client_ca signed"
                  : " in plaintext: anyone who reaches this address",
      " may move the arm, replace its model or clear the map (docs/deploy.md \"Roles\")");
}

absl::Status ServerOptions::Validate() const {
  std::string host;
  int port = 0;
  if (IsUnixAddress(listen_address)) {
    if (absl::Status s = CheckUnixAddress(listen_address); !s.ok()) return s;
  } else if (!listen_address.empty() && !SplitHostPort(listen_address, &host, &port)) {
    return absl::InvalidArgumentError(
        absl::StrCat("listen address '", listen_address,
                     "' is not HOST:PORT (e.g. 127.0.0.1:50051) or unix:/PATH"));
  }
  if (max_message_mb < 1 || max_message_mb > 1024) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_message_mb must be 1..1024, got ", max_message_mb));
  }
  if (client_timeout_s != 0 && !(client_timeout_s >= 0.05 && client_timeout_s <= 600)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "client_timeout_s must be 0 (off) or within [0.05, 600] s, got ", client_timeout_s));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<RunningServer>> RunningServer::Start(
    const ServerOptions& options, std::vector<NamedService> services) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  // Reflection describes grpc.health.v1 from the descriptors compiled into our proto library;
  // naming one here keeps the linker from dropping them.
  (void)grpc::health::v1::HealthCheckRequest::descriptor();
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  std::unique_ptr<RunningServer> running(new RunningServer());
  running->services_ = std::move(services);
  grpc::ServerBuilder builder;
  const bool listens = !options.listen_address.empty();
  const bool unix_socket = IsUnixAddress(options.listen_address);
  if (unix_socket) {
    if (absl::Status s = ClaimUnixSocket(options.listen_address); !s.ok()) return s;
  }
  if (listens) {
    builder.AddListeningPort(options.listen_address,
                             wire::ServerCredentialsFor(options.tls ? &*options.tls : nullptr),
                             &running->port_);
  }
  // gRPC sets SO_REUSEPORT by default, which lets a second server bind a port already in use and
  // silently share its traffic; a designate server must own its port or fail to start.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  if (options.client_timeout_s > 0) {
    // A ping every quarter of the timeout, each given the other three quarters to be answered
    // (room for a loaded machine); pings go out during calls even when no data flows (a
    // designation waiting on the arm sends nothing).
    const int interval_ms = static_cast<int>(options.client_timeout_s * 250);
    const int answer_ms = static_cast<int>(options.client_timeout_s * 750);
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, interval_ms);
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, answer_ms);
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 0);
    builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
    builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_SENT_PING_INTERVAL_WITHOUT_DATA_MS, interval_ms);
  }
  const int max_bytes = options.max_message_mb * 1024 * 1024;
  builder.SetMaxReceiveMessageSize(max_bytes);
  builder.SetMaxSendMessageSize(max_bytes);
  for (NamedService& named : running->services_) builder.RegisterService(named.service.get());
  running->server_ = builder.BuildAndStart();
  if (!running->server_ || (listens && running->port_ == 0)) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", options.listen_address,
                     unix_socket ? " (its directory missing or not writable)"
                                 : " (port in use, or not an address of this host)"));
  }
  if (unix_socket) {
    running->unix_socket_ = true;
    running->address_ = options.listen_address;
    if (absl::Status s = RestrictUnixSocket(options.listen_address); !s.ok()) return s;
  } else if (listens) {
    std::string host;
    int requested_port = 0;
    SplitHostPort(options.listen_address, &host, &requested_port);
    running->address_ = absl::StrCat(host, ":", running->port_);
  }

  grpc::HealthCheckServiceInterface* health = running->server_->GetHealthCheckService();
  health->SetServingStatus(true);
  for (const NamedService& named : running->services_) {
    health->SetServingStatus(named.full_name, true);
  }
  return running;
}

RunningServer::~RunningServer() { Shutdown(); }

std::shared_ptr<grpc::Channel> RunningServer::InProcessChannel() {
  return server_->InProcessChannel(grpc::ChannelArguments());
}

void RunningServer::Shutdown(std::chrono::milliseconds grace) {
  if (shut_down_ || !server_) return;
  shut_down_ = true;
  server_->GetHealthCheckService()->SetServingStatus(false);
  for (NamedService& named : services_) {
    if (named.before_shutdown) named.before_shutdown();
  }
  server_->Shutdown(std::chrono::system_clock::now() + grace);
  server_->Wait();
  if (unix_socket_) RemoveUnixSocket(address_);
}

}  // namespace designate::chassis
