designate_library(designate_perception_service
  SOURCES perception_service.cc
  PUBLIC_DEPS designate_chassis designate_proto
  DEPS designate_perception)
designate_executable(designate-perception SOURCES main.cc DEPS designate_perception_service)
