designate_library(designate_client_probe
  SOURCES probe.cc
  PUBLIC_DEPS gRPC::grpc++ absl::status absl::statusor
  DEPS designate_proto designate_probe_proto absl::strings)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
designate_library(designate_client_annotate
  SOURCES annotate.cc
  PUBLIC_DEPS designate_proto absl::statusor
  DEPS designate_perception designate_hardware absl::str_format opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(designate_client_annotate PRIVATE ${OpenCV_INCLUDE_DIRS})
designate_executable(designate-cli
  SOURCES cli/main.cc cli/kinematics_commands.cc cli/gateway_commands.cc cli/orchestrator_commands.cc
  DEPS designate_client_probe designate_client_annotate designate_proto designate_hardware CLI11::CLI11)
