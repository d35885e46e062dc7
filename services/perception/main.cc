// designate-perception: where, in 3D, is the thing the operator clicked (designate.v1.Perception).
#include <filesystem>

#include "services/chassis/service_main.h"
#include "services/perception/perception_service.h"

int main(int argc, char** argv) {
  using namespace designate;
  static std::unique_ptr<chassis::PeerChannels>
      peers;  // the gateway: the robot description, camera ids (peers.gateway, --gateway).
  return chassis::RunServiceMain(
      argc, argv,
      {.program = "designate-perception",
       .description = "Perception service: pixel to ray, POI estimate, octree map, ray casting",
       .default_listen = "127.0.0.1:50052",
       .takes_peers = true,  // only the gateway is used.
       .config_sections = {"perception"},
       .build = [](const chassis::ChassisConfig& config) -> absl::StatusOr<chassis::ServiceBundle> {
         peers = std::make_unique<chassis::PeerChannels>(config.peers);
         const std::string base_dir =
             config.source_path.empty()
                 ? ""
                 : std::filesystem::path(config.source_path).parent_path().string();
         absl::StatusOr<chassis::NamedService> service =
             perception_service::BuildPerceptionService(config.document, base_dir, peers.get());
         if (!service.ok()) return service.status();
         chassis::ServiceBundle bundle;
         bundle.services.push_back(*std::move(service));
         return bundle;
       }});
}
