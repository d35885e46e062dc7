designate_library(designate_client_probe
  SOURCES probe.cc
  PUBLIC_DEPS gRPC::grpc++ absl::status absl::statusor
  DEPS designate_proto designate_probe_proto absl::strings)
designate_executable(designate-cli SOURCES cli/main.cc cli/kinematics_commands.cc cli/gateway_commands.cc
  DEPS designate_client_probe designate_proto designate_hardware CLI11::CLI11)
