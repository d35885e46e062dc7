designate_library(designate_gateway_service
  SOURCES gateway_service.cc
  PUBLIC_DEPS designate_chassis designate_proto)
designate_executable(designate-hardware-gateway SOURCES main.cc DEPS designate_gateway_service)
