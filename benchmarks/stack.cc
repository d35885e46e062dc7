#include "benchmarks/stack.h"

#include "services/hardware_gateway/gateway_service.h"
#include "services/kinematics/build.h"
#include "services/orchestrator/orchestrator_service.h"
#include "services/perception/perception_service.h"

namespace designate::bench {

std::unique_ptr<Stack> MakeStack(const std::string& variant) {
  auto stack = std::make_unique<Stack>();
  const YAML::Node document =
      YAML::Load("{hardware_gateway: {time_scale: 0, variant: " + variant +
                 "}, orchestrator: {audit_db: ':memory:', reuse_age_s: 0}}");
  chassis::ChassisConfig config;
  config.document = document;
  std::vector<chassis::NamedService> services;
  services.push_back(*gateway_service::BuildHardwareGatewayService(config));
  services.push_back(*perception_service::BuildPerceptionService(document, "", &stack->peers));
  services.push_back(*kinematics_service::BuildKinematicsService(YAML::Node()));
  services.push_back(*orchestrator_service::BuildOrchestratorService(document, "", &stack->peers));
  stack->server =
      *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
  stack->peers.SetAll(stack->server->InProcessChannel());
  stack->stub = v1::Orchestrator::NewStub(stack->server->InProcessChannel());
  stack->gateway = v1::HardwareGateway::NewStub(stack->server->InProcessChannel());
  return stack;
}

}  // namespace designate::bench
