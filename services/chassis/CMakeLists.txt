designate_library(designate_chassis
  SOURCES status.cc server.cc config.cc service_main.cc peer_channels.cc convert.cc tls.cc
  PUBLIC_DEPS designate_proto designate_geometry gRPC::grpc++ yaml-cpp absl::status absl::statusor
  DEPS gRPC::grpc++_reflection spdlog::spdlog CLI11::CLI11 absl::strings)
# Calibration conversions: apart from the chassis so that only what handles cameras links perception.
designate_library(designate_camera_info
  SOURCES camera_info.cc
  PUBLIC_DEPS designate_proto designate_perception absl::statusor
  DEPS absl::strings)
