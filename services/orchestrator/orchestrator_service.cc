#include "services/orchestrator/orchestrator_service.h"

namespace designate::orchestrator_service {

chassis::NamedService BuildOrchestratorService(const chassis::PeerChannels* peers) {
  return {v1::Orchestrator::service_full_name(), std::make_unique<OrchestratorService>(peers)};
}

}  // namespace designate::orchestrator_service
