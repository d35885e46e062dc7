#pragma once

// gRPC adapter for the arm's kinematics (designate.v1.Kinematics). Implemented so far: LoadRobot
// and GetWorkspace, over libs/robot_model. The other RPCs (goal pose, IK, planning) answer
// UNIMPLEMENTED until the kinematics issue lands.
//
// Thread safety: RPCs run concurrently; the loaded arm is swapped atomically under a mutex, so a
// call sees either the old arm or the new one.

#include <memory>
#include <mutex>

#include "designate/v1/kinematics.grpc.pb.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/robot_model.h"

namespace designate::kinematics_service {

/// A robot with its selected arm chain.
struct LoadedArm {
  robot_model::RobotModel model;
  robot_model::KinematicChain chain;
  robot_model::WorkspaceSphere workspace;
  v1::EndEffectorDescription end_effector;
};

/// Parses and checks a LoadRobot request into a LoadedArm. INVALID_ARGUMENT with the reason.
absl::StatusOr<std::unique_ptr<LoadedArm>> LoadArm(const v1::LoadRobotRequest& request);

class KinematicsService final : public v1::Kinematics::Service {
 public:
  KinematicsService() = default;
  /// Starts with an arm already loaded (from the configuration).
  explicit KinematicsService(std::unique_ptr<LoadedArm> arm);

  grpc::Status LoadRobot(grpc::ServerContext* context, const v1::LoadRobotRequest* request,
                         v1::LoadRobotResponse* response) override;
  grpc::Status GetWorkspace(grpc::ServerContext* context, const v1::GetWorkspaceRequest* request,
                            v1::Workspace* response) override;

 private:
  std::shared_ptr<const LoadedArm> arm() const;

  mutable std::mutex mutex_;
  // Shared so an RPC can keep using the arm it started with while LoadRobot replaces it.
  std::shared_ptr<const LoadedArm> arm_;
};

}  // namespace designate::kinematics_service
