// designate-orchestrator: the API operator control units call (designate.v1.Orchestrator).
#include <filesystem>

#include "services/chassis/service_main.h"
#include "services/orchestrator/orchestrator_service.h"

int main(int argc, char** argv) {
  using namespace designate;
  // Lives for the whole process, which the service does not outlive.
  static std::unique_ptr<chassis::PeerChannels> peers;
  return chassis::RunServiceMain(
      argc, argv,
      {.program = "designate-orchestrator",
       .description = "Orchestrator: the Designate RPC that operator control units call",
       .default_listen = "127.0.0.1:50050",
       .takes_peers = true,
       .config_sections = {"orchestrator"},
       .build = [](const chassis::ChassisConfig& config) -> absl::StatusOr<chassis::ServiceBundle> {
         peers = std::make_unique<chassis::PeerChannels>(config.peers);
         const std::string base_dir =
             config.source_path.empty()
                 ? ""
                 : std::filesystem::path(config.source_path).parent_path().string();
         absl::StatusOr<chassis::NamedService> service =
             orchestrator_service::BuildOrchestratorService(config.document, base_dir, peers.get());
         if (!service.ok()) return service.status();
         chassis::ServiceBundle bundle;
         bundle.services.push_back(*std::move(service));
         return bundle;
       }});
}
