designate_executable(designate-allinone SOURCES main.cc
  DEPS designate_gateway_service designate_perception_service designate_kinematics_service
       designate_orchestrator_service designate_hardware_drivers)
