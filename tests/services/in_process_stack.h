#pragma once

// The four services in one in-process server on a loopback port: perception and the
// orchestrator reach the others through `peers`, pointed at the server's in-process channel once
// it listens. For the tests that run whole designations and call every service directly
// (designate-allinone itself serves the internal services apart from the orchestrator's port).

#include <memory>
#include <vector>

#include "services/chassis/server.h"
#include "services/hardware_gateway/gateway_service.h"
#include "services/kinematics/build.h"
#include "services/orchestrator/orchestrator_service.h"
#include "services/perception/perception_service.h"

namespace designate::testing {

inline std::unique_ptr<chassis::RunningServer> StartFourServices(
    const chassis::ChassisConfig& config, chassis::PeerChannels* peers) {
  std::vector<chassis::NamedService> services;
  services.push_back(*gateway_service::BuildHardwareGatewayService(config));
  services.push_back(*perception_service::BuildPerceptionService(config.document, "", peers));
  services.push_back(*kinematics_service::BuildKinematicsService(YAML::Node()));
  services.push_back(*orchestrator_service::BuildOrchestratorService(config.document, "", peers));
  std::unique_ptr<chassis::RunningServer> server =
      *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
  peers->SetAll(server->InProcessChannel());
  return server;
}

}  // namespace designate::testing
