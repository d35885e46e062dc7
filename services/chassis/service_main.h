#pragma once

// The shared main() of every server executable: flags (--listen, --config, --log-level,
// --max-message-mb, and --gateway/--perception/--kinematics where peers are taken), the YAML
// config they override, logging, the server, and a clean shutdown on SIGINT or SIGTERM.
// A bad flag or config, or a file it names that is missing or malformed (a URDF, a scene, a
// recording), ends the process with one line on stderr naming the problem (exit 2);
// a failure to start, such as a port in use, exits 1.

#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "services/chassis/config.h"
#include "services/chassis/server.h"

namespace designate::chassis {

struct ServiceBundle {
  std::vector<NamedService> services;  // on server.listen: what clients may call.
  /// Served apart, on server.internal_listen or in process only (the all-in-one's gateway,
  /// perception and kinematics); started first and stopped last.
  std::vector<NamedService> internal_services;
  /// Called once the internal server runs, or (without internal services) once the server
  /// listens: to point in-process peer channels at it.
  std::function<void(RunningServer&)> on_started;
};

struct ServiceMainSpec {
  std::string program;         // "designate-perception"
  std::string description;     // one line for --help.
  std::string default_listen;  // "127.0.0.1:50052"
  bool takes_peers = false;    // the orchestrator: --gateway, --perception, --kinematics.
  std::vector<std::string> config_sections;  // accepted besides "server" (and "peers").
  std::function<absl::StatusOr<ServiceBundle>(const ChassisConfig&)> build;
};

int RunServiceMain(int argc, char** argv, const ServiceMainSpec& spec);

}  // namespace designate::chassis
