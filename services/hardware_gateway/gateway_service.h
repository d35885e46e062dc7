#pragma once

// gRPC adapter for the devices (designate.v1.HardwareGateway). The device interfaces and the
// simulated and replay rigs live in hardware_gateway/ (the hardware gateway issue); until they land
// every RPC answers UNIMPLEMENTED, gRPC's honest "not here yet".

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "services/chassis/server.h"

namespace designate::gateway_service {

class HardwareGatewayService final : public v1::HardwareGateway::Service {};

chassis::NamedService BuildHardwareGatewayService();

}  // namespace designate::gateway_service
