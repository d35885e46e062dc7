find_package(SQLite3 REQUIRED)
designate_library(designate_orchestrator_service
  SOURCES orchestrator_service.cc designation.cc reach_view.cc watch_hub.cc watch_rpcs.cc
          session.cc build.cc grpc_ports.cc grpc_devices.cc grpc_perception.cc grpc_kinematics.cc
          audit_log.cc
  PUBLIC_DEPS designate_chassis designate_proto designate_orchestration designate_robot_model
  DEPS designate_config designate_wire spdlog::spdlog SQLite::SQLite3)
designate_executable(designate-orchestrator SOURCES main.cc DEPS designate_orchestrator_service)
