designate_library(designate_gateway_service
  SOURCES gateway_service.cc motion_rpcs.cc base_rpcs.cc proto_convert.cc
  PUBLIC_DEPS designate_chassis designate_proto designate_hardware
  DEPS designate_wire)
# Executables link the drivers' object library themselves: objects reached only through a static
# library would be dropped, and their registrations with them.
designate_executable(designate-hardware-gateway SOURCES main.cc
  DEPS designate_gateway_service designate_hardware_drivers)
