#include "services/hardware_gateway/gateway_service.h"

namespace designate::gateway_service {

chassis::NamedService BuildHardwareGatewayService() {
  return {v1::HardwareGateway::service_full_name(), std::make_unique<HardwareGatewayService>()};
}

}  // namespace designate::gateway_service
