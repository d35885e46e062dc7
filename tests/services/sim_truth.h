#pragma once

// Ground truth for designations on the built-in simulated rig: which pixel of the mast camera
// shows a point of the default scene, and where that pixel's ray truly meets a surface. Used by
// the in-process Designate tests and by the system test against separate processes.

#include <Eigen/Geometry>
#include <memory>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "libs/robot_model/robot_model.h"

namespace designate::testing {

/// The robot as the gateway describes it (its URDF with the base's planar joints, when it has a
/// base): the model the joint states it sends belong to.
std::unique_ptr<robot_model::RobotModel> DescribedModel(v1::HardwareGateway::Stub& gateway);

/// The robot's joint positions from the gateway's state (the model's defaults elsewhere).
Eigen::VectorXd JointsOf(const robot_model::RobotModel& model, const v1::RobotState& state);
v1::RobotState StateOf(v1::HardwareGateway::Stub& gateway);

/// The mast camera's pixel of `p_W` (rig root frame), and the true surface point along that
/// pixel's ray in the arm base frame, from the scene's analytic shapes.
struct Click {
  v1::Pixel pixel;
  Eigen::Vector3d truth_B;
};
Click ClickOn(v1::HardwareGateway::Stub& gateway, const robot_model::RobotModel& model,
              const Eigen::Vector3d& p_W);

/// The tool point (arm_end_effector) in the arm base frame at the gateway's current joints.
Eigen::Vector3d ToolPosition(v1::HardwareGateway::Stub& gateway,
                             const robot_model::RobotModel& model);

}  // namespace designate::testing
