#pragma once

// gRPC adapter for the arm's kinematics (designate.v1.Kinematics) over libs/robot_model and
// libs/kinematics: LoadRobot, GetWorkspace, ComputeGoalPose, SolveIk, PlanPath, CheckPath.
// Environments come as voxel sets in the arm base frame; a reference to the perception map
// (use_perception_map) answers UNIMPLEMENTED until the perception service exists.
//
// Thread safety: RPCs run concurrently; the loaded arm is swapped atomically under a mutex, and a
// call keeps using the arm it started with while LoadRobot replaces it.

#include <memory>
#include <mutex>

#include "absl/base/thread_annotations.h"
#include "designate/v1/kinematics.grpc.pb.h"
#include "libs/common/mutex.h"
#include "services/kinematics/loaded_arm.h"

namespace designate::kinematics_service {

class KinematicsService final : public v1::Kinematics::Service {
 public:
  KinematicsService() = default;
  /// Starts with an arm already loaded (from the configuration).
  explicit KinematicsService(std::unique_ptr<LoadedArm> arm);

  grpc::Status LoadRobot(grpc::ServerContext* context, const v1::LoadRobotRequest* request,
                         v1::LoadRobotResponse* response) override;
  grpc::Status GetWorkspace(grpc::ServerContext* context, const v1::GetWorkspaceRequest* request,
                            v1::Workspace* response) override;
  grpc::Status ComputeGoalPose(grpc::ServerContext* context,
                               const v1::ComputeGoalPoseRequest* request,
                               v1::ComputeGoalPoseResponse* response) override;
  grpc::Status SolveIk(grpc::ServerContext* context, const v1::SolveIkRequest* request,
                       v1::SolveIkResponse* response) override;
  grpc::Status PlanPath(grpc::ServerContext* context, const v1::PlanPathRequest* request,
                        v1::PlanPathResponse* response) override;  // path_rpcs.cc
  grpc::Status CheckPath(grpc::ServerContext* context, const v1::CheckPathRequest* request,
                         v1::CheckPathResponse* response) override;  // path_rpcs.cc

 private:
  /// The loaded arm, or FAILED_PRECONDITION when there is none.
  absl::StatusOr<std::shared_ptr<const LoadedArm>> arm() const;

  mutable Mutex mutex_;
  std::shared_ptr<const LoadedArm> arm_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace designate::kinematics_service
