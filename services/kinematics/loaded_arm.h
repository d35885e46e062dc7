#pragma once

// The arm the kinematics service works on: a robot, its arm chain, the end effector, and the IK
// solver built for them, made from a LoadRobot request.

#include <grpcpp/server_context.h>

#include <chrono>
#include <memory>

#include "designate/v1/kinematics.pb.h"
#include "libs/kinematics/collision_checker.h"
#include "libs/kinematics/goal_pose.h"
#include "libs/kinematics/ik_solver.h"
#include "libs/kinematics/via_memory.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/robot_model.h"

namespace designate::kinematics_service {

struct LoadedArm {
  robot_model::RobotModel model;
  robot_model::KinematicChain chain;
  robot_model::WorkspaceSphere workspace;
  kinematics::EndEffectorSpec end_effector;
  kinematics::IkSolver solver;
  // The arm's collision geometry and checked pairs, found once at load (no environment);
  // requests place it in their scene with WithScene().
  std::unique_ptr<kinematics::CollisionChecker> self_collision;
  // The via points of this arm's recent paths, offered to its next plans (docs/kinematics.md
  // "Via hints"); a new LoadRobot starts with none.
  std::unique_ptr<kinematics::ViaMemory> via_memory = std::make_unique<kinematics::ViaMemory>();
};

/// An arm's movable joints at most (docs/limits.md): loading costs grow with their cube.
inline constexpr size_t kMaxArmJoints = 64;

/// Parses and checks a LoadRobot request. INVALID_ARGUMENT with the reason; RESOURCE_EXHAUSTED
/// for a URDF or an arm over the limits (urdf_limits.h, kMaxArmJoints).
absl::StatusOr<std::unique_ptr<LoadedArm>> LoadArm(const v1::LoadRobotRequest& request);

/// The arm's joints from a JointState that names them all (other joints are ignored).
/// INVALID_ARGUMENT naming a missing arm joint or a bad value.
absl::StatusOr<Eigen::VectorXd> ArmPositions(const LoadedArm& arm, const v1::JointState& state,
                                             absl::string_view field);

/// Every model joint's position: the model's defaults, overwritten by the joints `state` names
/// that the model has (others, such as another device's joints, are ignored).
absl::StatusOr<Eigen::VectorXd> ModelPositions(const LoadedArm& arm, const v1::JointState& state,
                                               absl::string_view field);

/// A steady-clock deadline from an RPC's (at most an hour away).
std::chrono::steady_clock::time_point SteadyDeadline(const grpc::ServerContext& context);

}  // namespace designate::kinematics_service
