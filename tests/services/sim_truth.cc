#include "tests/services/sim_truth.h"

#include <gtest/gtest.h>

#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/shapes.h"
#include "libs/camera/camera_model.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/camera_info.h"

namespace designate::testing {

std::unique_ptr<robot_model::RobotModel> DescribedModel(v1::HardwareGateway::Stub& gateway) {
  grpc::ClientContext context;
  v1::RobotDescription description;
  const grpc::Status status = gateway.GetRobotDescription(&context, {}, &description);
  EXPECT_TRUE(status.ok()) << status.error_message();
  absl::StatusOr<robot_model::RobotModel> model = robot_model::ParseUrdf(description.urdf());
  EXPECT_TRUE(model.ok()) << model.status();
  return std::make_unique<robot_model::RobotModel>(*std::move(model));
}

v1::RobotState StateOf(v1::HardwareGateway::Stub& gateway) {
  grpc::ClientContext context;
  v1::RobotState state;
  const grpc::Status status = gateway.GetRobotState(&context, {}, &state);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return state;
}

Eigen::VectorXd JointsOf(const robot_model::RobotModel& model, const v1::RobotState& state) {
  Eigen::VectorXd q = model.DefaultPositions();
  EXPECT_TRUE(model
                  .SetNamedPositions(
                      {state.joints().name().begin(), state.joints().name().end()},
                      {state.joints().position().begin(), state.joints().position().end()}, &q)
                  .ok());
  return q;
}

Click ClickOn(v1::HardwareGateway::Stub& gateway, const robot_model::RobotModel& model,
              const Eigen::Vector3d& p_W) {
  grpc::ClientContext context;
  v1::GetCameraInfoRequest request;
  request.set_camera_id("mast_camera");
  v1::CameraInfo info;
  EXPECT_TRUE(gateway.GetCameraInfo(&context, request, &info).ok());
  const camera::CameraModel camera = *wire::CameraModelFromProto(info);
  const Eigen::VectorXd q = JointsOf(model, StateOf(gateway));
  const Eigen::Isometry3d X_WC =
      model.CalcLinkPose(*model.FindLink("mast_camera_optical_frame"), q);
  const Eigen::Vector2d px = *camera.Project(X_WC.inverse() * p_W);
  const Eigen::Vector3d d_W = X_WC.linear() * *camera.PixelToRay(px);
  const hardware::Scene scene = *hardware::LoadScene("objects_on_ground");
  const auto hit =
      hardware::ShapeSet(scene.ground, scene.objects).Cast(X_WC.translation(), d_W, 1e-4, 50);
  EXPECT_TRUE(hit.has_value());
  const Eigen::Isometry3d X_BW = model.CalcLinkPose(*model.FindLink("arm_base_link"), q).inverse();
  Click click;
  click.pixel.set_u(px.x());
  click.pixel.set_v(px.y());
  click.truth_B = X_BW * (X_WC.translation() + (hit ? hit->distance : 0.0) * d_W);
  return click;
}

Eigen::Vector3d ToolPosition(v1::HardwareGateway::Stub& gateway,
                             const robot_model::RobotModel& model) {
  const Eigen::VectorXd q = JointsOf(model, StateOf(gateway));
  return model
      .CalcRelativePose(*model.FindLink("arm_base_link"), *model.FindLink("arm_end_effector"), q)
      .translation();
}

}  // namespace designate::testing
