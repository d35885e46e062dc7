#pragma once

// Configuration shared by every server executable: a YAML file (--config FILE) whose values the
// command-line flags override. The file's sections (docs/configuration.md):
//
//   server:                 # every server
//     listen: 127.0.0.1:50052
//     max_message_mb: 64
//     log_level: info       # trace, debug, info, warn, error
//     tls: {cert: server.pem, key: server.key, client_ca: ca.pem}   # mutual TLS (chassis/tls.h)
//     client_timeout_s: 0.5 # the dead-man
//     internal_listen: 127.0.0.1:50054   # designate-allinone: the internal services' port
//     internal_tls: {cert: ..., key: ..., client_ca: internal-ca.pem}
//   peers:                  # the orchestrator (and perception's gateway)
//     gateway: 127.0.0.1:50051
//     perception: 127.0.0.1:50052
//     kinematics: 127.0.0.1:50053
//     tls: {ca: ca.pem, cert: client.pem, key: client.key}          # TLS to the peers
//
// Relative TLS paths resolve beside the config file.
//
// A service may accept more sections of its own; an unknown section or key is an error, so a typo
// does not pass silently.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "services/chassis/server.h"

namespace designate::chassis {

struct PeerAddresses {
  std::string gateway = "127.0.0.1:50051";
  std::string perception = "127.0.0.1:50052";
  std::string kinematics = "127.0.0.1:50053";
  std::optional<wire::TlsPem> tls;  // mutual TLS to every peer when set.
};

struct ChassisConfig {
  ServerOptions server;
  // designate-allinone only: the internal services' listener (docs/deploy.md "Roles"). Empty:
  // none, they are reached in process only; with server.tls it needs its own internal_tls.
  std::string internal_listen;
  std::optional<wire::TlsPem> internal_tls;
  std::string log_level = "info";
  PeerAddresses peers;
  YAML::Node document;  // the whole file (null without one), for services' own sections.
  std::string
      source_path;  // the file's path; empty without one (relative paths resolve beside it).

  /// INVALID_ARGUMENT naming the value: bad server options, an unknown log level, an empty peer.
  absl::Status Validate() const;
};

/// Reads `path` into `config`. `allowed_sections` are the top-level sections the executable
/// accepts besides "server". A missing file: NOT_FOUND; YAML errors, unknown sections or keys,
/// wrong value types: INVALID_ARGUMENT. Messages start with the path.
absl::Status LoadConfigFile(const std::string& path,
                            const std::vector<std::string>& allowed_sections,
                            ChassisConfig* config);

}  // namespace designate::chassis
