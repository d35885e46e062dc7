#include "client/cli/gateway_commands.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "libs/camera/calibration.h"
#include "libs/camera/image_codec.h"

namespace designate::cli {
namespace {

using v1::HardwareGateway;

struct SnapshotFlags {
  std::string camera;
  std::string output = "frame.jpg";
};

// The orchestrator relays frames (an OCU reaches only it); the gateway serves them itself.
grpc::Status GetFrame(const Common& common, const v1::GetFrameRequest& request, v1::Frame* frame) {
  const std::shared_ptr<grpc::Channel> channel = common.Channel();
  {
    grpc::ClientContext context;
    common.SetDeadline(&context);
    const grpc::Status status =
        v1::Orchestrator::NewStub(channel)->GetFrame(&context, request, frame);
    if (status.error_code() != grpc::StatusCode::UNIMPLEMENTED) return status;
  }
  grpc::ClientContext context;
  common.SetDeadline(&context);
  return HardwareGateway::NewStub(channel)->GetFrame(&context, request, frame);
}

int RunSnapshot(const Common& common, const SnapshotFlags& flags) {
  v1::GetFrameRequest request;
  request.set_camera_id(flags.camera);
  v1::Frame frame;
  const grpc::Status status = GetFrame(common, request, &frame);
  if (!status.ok()) return Fail(status, "GetFrame");
  absl::StatusOr<std::string> bytes = camera::EncodeForFile(frame.jpeg(), flags.output);
  if (!bytes.ok()) return Fail("snapshot: " + std::string(bytes.status().message()));
  std::ofstream out(flags.output, std::ios::binary);
  out << *bytes;
  if (!out) return Fail("cannot write '" + flags.output + "'");
  std::printf("%s: %ux%u frame of camera %s (%s) taken at %lld ns, %zu bytes\n",
              flags.output.c_str(), frame.width(), frame.height(), frame.camera_id().c_str(),
              frame.frame_id().c_str(), static_cast<long long>(frame.stamp_ns()),
              frame.jpeg().size());
  return 0;
}

int RunRobotState(const Common& common) {
  auto stub = HardwareGateway::NewStub(common.Channel());
  grpc::ClientContext context;
  common.SetDeadline(&context);
  v1::RobotState state;
  const grpc::Status status = stub->GetRobotState(&context, v1::GetRobotStateRequest(), &state);
  if (!status.ok()) return Fail(status, "GetRobotState");
  std::printf("stamp %lld ns%s%s%s\n", static_cast<long long>(state.joints().header().stamp_ns()),
              state.stopped() ? ", STOPPED" : "", state.arm_moving() ? ", arm moving" : "",
              state.ptu_moving() ? ", PTU moving" : "");
  for (int i = 0; i < state.joints().name_size(); ++i) {
    std::printf("  %-16s %+.4f\n", state.joints().name(i).c_str(), state.joints().position(i));
  }
  return 0;
}

struct CalibrateFlags {
  std::vector<std::string> images;
  int cols = 9, rows = 6;
  double square_m = 0.04;
  std::string name = "camera";
  std::string output = "camera_info.yaml";
};

int RunCalibrate(const CalibrateFlags& flags) {
  std::vector<std::pair<std::string, std::string>> images;
  for (const std::string& path : flags.images) {
    std::ifstream file(path, std::ios::binary);
    if (!file) return Fail("cannot read image '" + path + "'");
    std::ostringstream bytes;
    bytes << file.rdbuf();
    images.emplace_back(path, bytes.str());
  }
  absl::StatusOr<camera::CalibrationResult> result =
      camera::CalibrateCamera(images, {flags.cols, flags.rows, flags.square_m}, flags.name);
  if (!result.ok()) return Fail("calibrate: " + std::string(result.status().message()));
  for (const std::string& skipped : result->skipped) std::printf("skipped %s\n", skipped.c_str());
  std::ofstream out(flags.output);
  out << camera::FormatCameraInfoYaml(result->camera);
  if (!out) return Fail("cannot write '" + flags.output + "'");
  const auto& K = result->camera.calibration.K;
  std::printf(
      "%s: fx %.3f fy %.3f cx %.3f cy %.3f from %d images, RMS reprojection error %.4f px\n",
      flags.output.c_str(), K[0], K[4], K[2], K[5], result->images_used,
      result->rms_reprojection_px);
  return 0;
}

}  // namespace

void AddGatewayCommands(CLI::App& app, const Common& common, int* result) {
  static SnapshotFlags snapshot;
  CLI::App* snap = app.add_subcommand(
      "snapshot", "save one camera frame as a JPEG or PNG file (orchestrator or hardware gateway)");
  snap->add_option("--camera", snapshot.camera, "camera id (default: the first camera)");
  snap->add_option("-o,--output", snapshot.output,
                   "image file to write, .jpg or .png (default frame.jpg)");
  snap->callback([&common, result] { *result = RunSnapshot(common, snapshot); });

  app.add_subcommand("robot-state", "every joint of the robot, and whether it is stopped or moving")
      ->callback([&common, result] { *result = RunRobotState(common); });

  static CalibrateFlags calibrate;
  CLI::App* cal = app.add_subcommand(
      "calibrate",
      "calibrate a camera from checkerboard images and write a ROS camera_info YAML (offline)");
  cal->add_option("images", calibrate.images, "checkerboard images (PNG or JPEG), at least 3")
      ->required();
  cal->add_option("--cols", calibrate.cols, "inner corners along a row (default 9)");
  cal->add_option("--rows", calibrate.rows, "inner corners along a column (default 6)");
  cal->add_option("--square", calibrate.square_m, "square edge in metres (default 0.04)");
  cal->add_option("--name", calibrate.name, "camera_name written to the YAML (default camera)");
  cal->add_option("-o,--output", calibrate.output, "YAML file to write (default camera_info.yaml)");
  cal->callback([result] { *result = RunCalibrate(calibrate); });
}

}  // namespace designate::cli
