#pragma once

// A running gRPC server with what every designate server has: server reflection, the standard
// health service (SERVING for "" and each service once started), message size limits sized for
// point clouds, and a bounded, clean shutdown.
//
// Thread safety: Start, Shutdown and the destructor from one owning thread; the accessors from any.

#include <grpcpp/channel.h>
#include <grpcpp/impl/codegen/service_type.h>
#include <grpcpp/server.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "proto/wire/tls.h"

namespace designate::chassis {

struct ServerOptions {
  // HOST:PORT; port 0 picks a free port. Or unix:/PATH, a Unix socket made 0660 once bound (a
  // stale socket left by a killed server is replaced; a live one is UNAVAILABLE). Empty: no port
  // at all, the in-process channel only.
  std::string listen_address = "127.0.0.1:0";
  int max_message_mb = 64;          // receive and send limit per message, MiB.
  std::optional<wire::TlsPem> tls;  // mutual TLS when set (chassis/tls.h); plaintext otherwise.
  // The dead-man (docs/deploy.md): while a client has calls in flight, the server pings it every
  // quarter of this; a client that has not answered a ping within the rest (a frozen process, a cut
  // cable) is dropped and its calls cancelled, which stops the motion they drive. 0: off.
  double client_timeout_s = 0.5;

  /// INVALID_ARGUMENT naming the option: an address without a port, a size outside 1..1024 MiB,
  /// a client timeout outside [0.05, 600] s (or 0).
  absl::Status Validate() const;
};

/// Why these options leave the robot's internal services (the gateway, perception, kinematics)
/// open to whoever reaches the port, or "" when they do not: a listener on an address other than
/// a loopback one, in plaintext or with TLS that names no allowed_clients (docs/deploy.md "Roles").
/// `service_names` are the full proto names served there.
std::string RolesWarning(const ServerOptions& options,
                         const std::vector<std::string>& service_names);

/// A service to register with its full proto name ("designate.v1.Perception"), used for health.
struct NamedService {
  std::string full_name;
  std::unique_ptr<grpc::Service> service;
  /// Run by Shutdown before the server stops: a service with threads of its own that call other
  /// servers (possibly this one, in process) ends them here, while channels still work.
  std::function<void()> before_shutdown;
};

class RunningServer {
 public:
  /// Starts serving `services` (which the server then owns). UNAVAILABLE when the address cannot
  /// be bound (in use, or not an address of this machine); INVALID_ARGUMENT for bad options.
  static absl::StatusOr<std::unique_ptr<RunningServer>> Start(const ServerOptions& options,
                                                              std::vector<NamedService> services);
  ~RunningServer();
  RunningServer(const RunningServer&) = delete;
  RunningServer& operator=(const RunningServer&) = delete;

  int port() const { return port_; }
  /// host:port actually bound (the port filled in when the options asked for port 0), or the
  /// unix: address; empty for a server without a port.
  const std::string& address() const { return address_; }
  /// A channel to this server that does not touch the network.
  std::shared_ptr<grpc::Channel> InProcessChannel();

  /// Marks every service NOT_SERVING, runs their before_shutdown, then stops; calls still running
  /// after `grace` are cancelled. Idempotent.
  void Shutdown(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));

 private:
  RunningServer() = default;

  std::vector<NamedService> services_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::string address_;
  bool unix_socket_ = false;
  bool shut_down_ = false;
};

}  // namespace designate::chassis
