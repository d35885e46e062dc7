# What every server shares: flags and YAML configuration, server start and stop, reflection,
# health, and peer channels.
designate_library(designate_chassis
  SOURCES server.cc config.cc service_main.cc peer_channels.cc stream_limiter.cc relay_cancel.cc
    unix_socket.cc
  PUBLIC_DEPS designate_proto designate_wire designate_config gRPC::grpc++ yaml-cpp absl::status absl::statusor
  DEPS gRPC::grpc++_reflection spdlog::spdlog CLI11::CLI11 absl::strings)
