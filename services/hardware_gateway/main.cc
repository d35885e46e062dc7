// designate-hardware-gateway: the robot's devices (designate.v1.HardwareGateway).
#include "services/chassis/service_main.h"
#include "services/hardware_gateway/gateway_service.h"

int main(int argc, char** argv) {
  using namespace designate;
  return chassis::RunServiceMain(
      argc, argv,
      {.program = "designate-hardware-gateway",
       .description = "Hardware gateway: cameras, 3D sensor and pan-tilt unit, arm",
       .default_listen = "127.0.0.1:50051",
       .config_sections = {"hardware_gateway"},
       .build = [](const chassis::ChassisConfig& config) -> absl::StatusOr<chassis::ServiceBundle> {
         absl::StatusOr<chassis::NamedService> gateway =
             gateway_service::BuildHardwareGatewayService(config);
         if (!gateway.ok()) return gateway.status();
         chassis::ServiceBundle bundle;
         bundle.services.push_back(*std::move(gateway));
         return bundle;
       }});
}
