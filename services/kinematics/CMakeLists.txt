designate_library(designate_kinematics_service
  SOURCES kinematics_service.cc path_rpcs.cc loaded_arm.cc build.cc
  PUBLIC_DEPS designate_chassis designate_robot_model designate_kinematics designate_proto
  DEPS absl::strings yaml-cpp)
designate_executable(designate-kinematics SOURCES main.cc DEPS designate_kinematics_service)
