#pragma once

// The four services in one process on the simulated rig, for the benchmarks: served on a loopback
// TCP port (for clients that measure the wire) and in-process (for those that do not).

#include <memory>
#include <string>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "services/chassis/peer_channels.h"
#include "services/chassis/server.h"

namespace designate::bench {

struct Stack {
  chassis::PeerChannels peers;
  std::unique_ptr<chassis::RunningServer> server;
  std::unique_ptr<v1::Orchestrator::Stub> stub;  // in-process.
  std::unique_ptr<v1::HardwareGateway::Stub> gateway;
};

/// Rig `variant` at time_scale 0 (devices report the time they would take, the run does not wait
/// for it), every designation scanning (no reuse), on 127.0.0.1 at a free port.
std::unique_ptr<Stack> MakeStack(const std::string& variant);

}  // namespace designate::bench
