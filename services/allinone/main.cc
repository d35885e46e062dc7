// designate-allinone: the four services in one process, the embedded default. Only the
// orchestrator listens on the OCU's port (--listen); the gateway, perception and kinematics are
// served apart (server.internal_listen, or in process only), and the orchestrator and perception
// reach them through that server's in-process channel (docs/deploy.md "Roles").
#include <filesystem>

#include "services/chassis/service_main.h"
#include "services/hardware_gateway/gateway_service.h"
#include "services/kinematics/build.h"
#include "services/orchestrator/orchestrator_service.h"
#include "services/perception/perception_service.h"

namespace {
std::string BaseDir(const designate::chassis::ChassisConfig& config) {
  return config.source_path.empty()
             ? ""
             : std::filesystem::path(config.source_path).parent_path().string();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace designate;
  static chassis::PeerChannels peers;  // set to the in-process channel once the server listens.
  return chassis::RunServiceMain(
      argc, argv,
      {.program = "designate-allinone",
       .description = "All four designate services in one process (the orchestrator on --listen)",
       .default_listen = "127.0.0.1:50050",
       .config_sections = {"kinematics", "hardware_gateway", "perception", "orchestrator"},
       .build = [](const chassis::ChassisConfig& config) -> absl::StatusOr<chassis::ServiceBundle> {
         absl::StatusOr<chassis::NamedService> kinematics =
             kinematics_service::BuildKinematicsService(config.document, BaseDir(config));
         if (!kinematics.ok()) return kinematics.status();
         absl::StatusOr<chassis::NamedService> gateway =
             gateway_service::BuildHardwareGatewayService(config);
         if (!gateway.ok()) return gateway.status();
         chassis::ServiceBundle bundle;
         bundle.internal_services.push_back(*std::move(gateway));
         absl::StatusOr<chassis::NamedService> perception =
             perception_service::BuildPerceptionService(config.document, BaseDir(config), &peers);
         if (!perception.ok()) return perception.status();
         bundle.internal_services.push_back(*std::move(perception));
         bundle.internal_services.push_back(*std::move(kinematics));
         absl::StatusOr<chassis::NamedService> orchestrator =
             orchestrator_service::BuildOrchestratorService(config.document, BaseDir(config),
                                                            &peers);
         if (!orchestrator.ok()) return orchestrator.status();
         bundle.services.push_back(*std::move(orchestrator));
         bundle.on_started = [](chassis::RunningServer& server) {
           peers.SetAll(server.InProcessChannel());
         };
         return bundle;
       }});
}
