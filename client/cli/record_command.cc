// designate-cli record: what a camera sees, with a 3D sensor's points, as one organised colour PCD
// and its camera_info YAML, to replay later with the "recording" driver.
#include "client/cli/record_command.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "hardware_gateway/replay/organised_pcd.h"
#include "libs/camera/camera_info_yaml.h"
#include "libs/camera/image_codec_cv.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"

namespace designate::cli {
namespace {

struct RecordFlags {
  std::string camera, sensor;
  std::string output = "scene.pcd";
};

/// Every joint position of `state` set in the model's default configuration.
Eigen::VectorXd Positions(const robot_model::RobotModel& model, const v1::JointState& state) {
  Eigen::VectorXd q = model.DefaultPositions();
  std::vector<std::string> names;
  std::vector<double> values;
  for (int i = 0; i < state.name_size() && i < state.position_size(); ++i) {
    absl::StatusOr<int> joint = model.FindJoint(state.name(i));
    if (!joint.ok() || model.joint(*joint).position_index < 0) continue;
    names.push_back(state.name(i));
    values.push_back(state.position(i));
  }
  (void)model.SetNamedPositions(names, values, &q);
  return q;
}

int RunRecord(const Common& common, const RecordFlags& flags) {
  auto gateway = v1::HardwareGateway::NewStub(common.Channel());
  v1::RobotDescription description;
  {
    grpc::ClientContext context;
    common.SetDeadline(&context);
    if (grpc::Status s = gateway->GetRobotDescription(&context, {}, &description); !s.ok())
      return Fail(s, "GetRobotDescription");
  }
  absl::StatusOr<robot_model::RobotModel> model = robot_model::ParseUrdf(description.urdf());
  if (!model.ok()) return Fail("the gateway's URDF: " + std::string(model.status().message()));
  v1::GetCameraInfoRequest info_request;
  info_request.set_camera_id(flags.camera);
  v1::CameraInfo info;
  {
    grpc::ClientContext context;
    common.SetDeadline(&context);
    if (grpc::Status s = gateway->GetCameraInfo(&context, info_request, &info); !s.ok())
      return Fail(s, "GetCameraInfo");
  }
  absl::StatusOr<camera::CameraModel> camera = wire::CameraModelFromProto(info);
  if (!camera.ok())
    return Fail("the camera's calibration: " + std::string(camera.status().message()));
  v1::GetFrameRequest frame_request;
  frame_request.set_camera_id(flags.camera);
  v1::Frame frame;
  v1::RobotState state;
  {
    grpc::ClientContext context, state_context;
    common.SetDeadline(&context);
    common.SetDeadline(&state_context);
    if (grpc::Status s = gateway->GetFrame(&context, frame_request, &frame); !s.ok())
      return Fail(s, "GetFrame");
    if (grpc::Status s = gateway->GetRobotState(&state_context, {}, &state); !s.ok())
      return Fail(s, "GetRobotState");
  }
  absl::StatusOr<int> camera_link = model->FindLink(frame.frame_id());
  if (!camera_link.ok()) return Fail("camera frame '" + frame.frame_id() + "' is not in the URDF");
  const Eigen::Isometry3d X_CW =
      model->CalcLinkPose(*camera_link, Positions(*model, state.joints())).inverse();
  // The sensor's frame that starts at or after the camera's (a recording: the same frame).
  v1::ScanRequest scan;
  scan.set_sensor_id(flags.sensor);
  scan.set_not_before_ns(frame.stamp_ns());
  grpc::ClientContext scan_context;
  scan_context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto reader = gateway->Scan(&scan_context, scan);
  std::vector<Eigen::Vector3f> p_CP_C;
  v1::ScanChunk chunk;
  while (reader->Read(&chunk)) {
    if (chunk.last() || chunk.cloud().data().empty()) continue;
    absl::StatusOr<Eigen::Isometry3d> X_WS =
        wire::FromProto(chunk.cloud().sensor_pose().transform(), "sensor_pose");
    if (!X_WS.ok()) return Fail(std::string(X_WS.status().message()));
    const Eigen::Isometry3f X_CS = (X_CW * *X_WS).cast<float>();
    const std::string& data = chunk.cloud().data();
    for (size_t at = 0; at + 12 <= data.size(); at += 12) {  // the gateway's x y z float32.
      Eigen::Vector3f p_S;
      std::memcpy(p_S.data(), data.data() + at, 12);
      p_CP_C.push_back(X_CS * p_S);
    }
  }
  if (grpc::Status s = reader->Finish(); !s.ok()) return Fail(s, "Scan");
  absl::StatusOr<hardware::OrganisedCloud> cloud =
      hardware::OrganiseInCamera(*camera, p_CP_C, camera::DecodeImage(frame.jpeg()));
  if (!cloud.ok()) return Fail("record: " + std::string(cloud.status().message()));
  if (absl::Status s = hardware::WriteColourPcd(flags.output, *cloud); !s.ok())
    return Fail(std::string(s.message()));
  const std::string yaml = std::filesystem::path(flags.output).replace_extension(".yaml").string();
  std::ofstream(yaml) << camera::FormatCameraInfoYaml(
      {frame.camera_id(), wire::CalibrationFromProto(info)});
  std::printf(
      "%s: %dx%d organised colour cloud, %d of its pixels with a point (of %zu points "
      "from the 3D sensor), camera %s at frame %s; calibration in %s\n",
      flags.output.c_str(), cloud->width, cloud->height, cloud->points_kept, p_CP_C.size(),
      frame.camera_id().c_str(), frame.frame_id().c_str(), yaml.c_str());
  return 0;
}

}  // namespace

void AddRecordCommand(CLI::App& app, const Common& common, int* result) {
  static RecordFlags flags;
  CLI::App* record = app.add_subcommand(
      "record",
      "save what a camera sees with a 3D sensor's points as an organised colour PCD "
      "and its camera_info YAML (hardware gateway), for the recording driver");
  record->add_option("--camera", flags.camera, "camera id (default: the first camera)");
  record->add_option("--sensor", flags.sensor, "3D sensor id (default: the rig's)");
  record->add_option("-o,--output", flags.output,
                     "PCD file to write (default scene.pcd; the YAML goes beside it)");
  record->callback([&common, result] { *result = RunRecord(common, flags); });
}

}  // namespace designate::cli
