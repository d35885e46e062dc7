#pragma once

// What every designate-cli subcommand shares: the server address, the call deadline, and how a
// failure is reported (one line on stderr, exit code 1).

#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "client/channel.h"
#include "client/fleet.h"

namespace designate::cli {

struct Common {
  std::string server = "127.0.0.1:50050";
  double timeout_s = 10.0;
  std::string ca, cert, key;  // mutual TLS (client/channel.h); all empty: plaintext.
  std::string fleet, robot;   // --fleet FILE --robot NAME: that robot's address and TLS files.

  /// Where to connect: the fleet's robot when --robot is given, else --server and the TLS flags.
  /// A fleet file that is bad, or a robot it lacks, ends the program (exit 2).
  client::ChannelOptions Target() const {
    if (robot.empty()) return {.server = server, .ca = ca, .cert = cert, .key = key};
    if (fleet.empty()) Exit("--robot needs --fleet FILE (the fleet file naming the robots)");
    absl::StatusOr<std::vector<client::FleetRobot>> robots = client::LoadFleet(fleet);
    if (!robots.ok()) Exit(std::string(robots.status().message()));
    absl::StatusOr<client::FleetRobot> found = client::FindRobot(*robots, robot);
    if (!found.ok()) Exit(std::string(found.status().message()));
    return found->channel;
  }

  /// The channel to Target(); a TLS file that is missing or unreadable ends the program (exit 2).
  std::shared_ptr<grpc::Channel> Channel() const {
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::MakeChannel(Target());
    if (!channel.ok()) {
      std::cerr << "designate-cli: " << channel.status().message() << std::endl;
      std::exit(2);
    }
    return *channel;
  }
  [[noreturn]] static void Exit(const std::string& why) {
    std::cerr << "designate-cli: " << why << std::endl;
    std::exit(2);
  }
  std::chrono::milliseconds Timeout() const {
    return std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  }
  void SetDeadline(grpc::ClientContext* context) const {
    context->set_deadline(std::chrono::system_clock::now() + Timeout());
  }
};

inline int Fail(const std::string& what) {
  std::cerr << "designate-cli: " << what << std::endl;
  return 1;
}

inline int Fail(const grpc::Status& status, const std::string& rpc) {
  return Fail(rpc + " failed: " +
              absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code())) + ": " +
              status.error_message());
}

}  // namespace designate::cli
