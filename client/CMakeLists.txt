# The client library: channels (plaintext or mutual TLS), reflection and health probes. With the
# API (designate_proto) and the wire conversions, it is all a client needs; clients never include
# services/ (tests/layout/layout_test.sh checks).
designate_library(designate_client
  SOURCES channel.cc probe.cc fleet.cc
  PUBLIC_DEPS designate_wire gRPC::grpc++ absl::status absl::statusor
  DEPS designate_proto designate_probe_proto absl::strings yaml-cpp)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs highgui)
# The overlay (clicked pixel, POIs, goal) both clients draw, and the CLI's annotated image.
designate_library(designate_client_annotate
  SOURCES annotate.cc overlay.cc
  PUBLIC_DEPS designate_proto absl::statusor opencv_core
  DEPS designate_wire designate_camera absl::str_format opencv_imgproc opencv_imgcodecs)
target_include_directories(designate_client_annotate PUBLIC ${OpenCV_INCLUDE_DIRS})
designate_executable(designate-cli
  SOURCES cli/main.cc cli/kinematics_commands.cc cli/gateway_commands.cc cli/orchestrator_commands.cc
          cli/record_command.cc cli/fleet_commands.cc
  DEPS designate_client designate_client_annotate designate_organised_pcd designate_camera
       designate_robot_model designate_wire designate_proto CLI11::CLI11)
# designate-ocu: the session state machine is a library of its own so it is tested without a window.
designate_library(designate_ocu_session
  SOURCES ocu/session.cc
  PUBLIC_DEPS designate_proto absl::status
  DEPS absl::strings absl::str_format)
designate_library(designate_ocu_view
  SOURCES ocu/view.cc
  PUBLIC_DEPS designate_ocu_session opencv_core
  DEPS designate_client_annotate designate_camera absl::strings opencv_imgproc opencv_imgcodecs)
designate_executable(designate-ocu
  SOURCES ocu/main.cc ocu/runner.cc
  DEPS designate_ocu_session designate_ocu_view designate_client designate_proto gRPC::grpc++ CLI11::CLI11 absl::strings absl::statusor
       opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)

# The container health check: gRPC only, so it stays small in every image.
designate_executable(designate-health
  SOURCES health_main.cc
  DEPS designate_client CLI11::CLI11)
