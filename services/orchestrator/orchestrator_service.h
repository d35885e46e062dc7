#pragma once

// gRPC adapter for the OCU-facing API (designate.v1.Orchestrator). It holds channels to its three
// peers; the Designate pipeline itself is the orchestrator issue, and until it lands every RPC
// answers UNIMPLEMENTED.

#include <memory>

#include "designate/v1/orchestrator.grpc.pb.h"
#include "services/chassis/peer_channels.h"
#include "services/chassis/server.h"

namespace designate::orchestrator_service {

class OrchestratorService final : public v1::Orchestrator::Service {
 public:
  /// `peers` must outlive the service.
  explicit OrchestratorService(const chassis::PeerChannels* peers) : peers_(peers) {}

 private:
  [[maybe_unused]] const chassis::PeerChannels* peers_;
};

chassis::NamedService BuildOrchestratorService(const chassis::PeerChannels* peers);

}  // namespace designate::orchestrator_service
