#pragma once

// A fleet file: the robots one operator station can reach, each by its orchestrator's address and
// the TLS files for it. designate-cli (--fleet FILE --robot NAME, `robots`) reads it.
//
//   robots:
//     - name: alpha                  # unique; the name the robot's certificate must carry
//       orchestrator: 10.0.0.2:50050
//       ca: certs/ca.pem             # optional, all three or none; relative to this file
//       cert: certs/ocu.pem
//       key: certs/ocu.key
//       tls_name: alpha.robots.lan   # optional: the certificate's name, when not `name`
//
// Errors are INVALID_ARGUMENT naming the entry and the field (a robot named twice, a missing
// address, TLS files given in part), NOT_FOUND for a file that cannot be read.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/channel.h"

namespace designate::client {

struct FleetRobot {
  std::string name;
  ChannelOptions channel;  // server, TLS files, and the name its certificate must carry.
};

/// The robots of the fleet file's text; `base_dir` resolves relative TLS paths.
absl::StatusOr<std::vector<FleetRobot>> ParseFleet(const std::string& yaml_text,
                                                   const std::string& base_dir);
/// The fleet file at `path`.
absl::StatusOr<std::vector<FleetRobot>> LoadFleet(const std::string& path);
/// The robot called `name`; NOT_FOUND listing the names there are.
absl::StatusOr<FleetRobot> FindRobot(const std::vector<FleetRobot>& fleet, const std::string& name);

}  // namespace designate::client
