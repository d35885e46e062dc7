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
       .build = [](const chassis::ChassisConfig&) -> absl::StatusOr<chassis::ServiceBundle> {
         chassis::ServiceBundle bundle;
         bundle.services.push_back(gateway_service::BuildHardwareGatewayService());
         return bundle;
       }});
}
