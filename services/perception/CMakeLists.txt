designate_library(designate_perception_service
  SOURCES perception_service.cc map_rpcs.cc cloud_decoder.cc build.cc description_follower.cc
          continuous_feed.cc
  PUBLIC_DEPS designate_chassis designate_proto designate_camera designate_perception designate_robot_model
  DEPS designate_assets designate_config designate_wire)
designate_executable(designate-perception SOURCES main.cc DEPS designate_perception_service)
