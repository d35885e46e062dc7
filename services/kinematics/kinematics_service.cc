#include "services/kinematics/kinematics_service.h"

#include "absl/strings/str_cat.h"
#include "libs/robot_model/urdf_parser.h"
#include "services/chassis/status.h"

namespace designate::kinematics_service {
namespace {

using chassis::ToGrpcStatus;

void FillWorkspace(const LoadedArm& arm, v1::Workspace* out) {
  out->set_frame_id(arm.model.link(arm.chain.base_link).name);
  v1::Point* center = out->mutable_sphere()->mutable_center();
  center->set_x(arm.workspace.p_BoC_B.x());
  center->set_y(arm.workspace.p_BoC_B.y());
  center->set_z(arm.workspace.p_BoC_B.z());
  out->mutable_sphere()->set_radius(arm.workspace.radius);
  out->set_lowest_joint(arm.model.joint(arm.workspace.lowest_joint).name);
}

}  // namespace

absl::StatusOr<std::unique_ptr<LoadedArm>> LoadArm(const v1::LoadRobotRequest& request) {
  if (request.tip_link().empty()) {
    return absl::InvalidArgumentError("tip_link is empty: name the arm's last link");
  }
  absl::StatusOr<robot_model::RobotModel> model = robot_model::ParseUrdf(request.urdf());
  if (!model.ok()) return model.status();
  const std::string base_link =
      request.base_link().empty() ? model->link(model->root_link()).name : request.base_link();
  absl::StatusOr<robot_model::KinematicChain> chain =
      robot_model::GetChain(*model, base_link, request.tip_link());
  if (!chain.ok()) return chain.status();
  absl::StatusOr<robot_model::WorkspaceSphere> workspace =
      robot_model::CalcWorkspaceSphere(*model, *chain);
  if (!workspace.ok()) return absl::InvalidArgumentError(workspace.status().message());
  return std::make_unique<LoadedArm>(
      LoadedArm{*std::move(model), *std::move(chain), *workspace, request.end_effector()});
}

KinematicsService::KinematicsService(std::unique_ptr<LoadedArm> arm) : arm_(std::move(arm)) {}

std::shared_ptr<const LoadedArm> KinematicsService::arm() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return arm_;
}

grpc::Status KinematicsService::LoadRobot(grpc::ServerContext*, const v1::LoadRobotRequest* request,
                                          v1::LoadRobotResponse* response) {
  absl::StatusOr<std::unique_ptr<LoadedArm>> loaded = LoadArm(*request);
  if (!loaded.ok()) return ToGrpcStatus(loaded.status());
  const LoadedArm& arm = **loaded;
  response->set_robot_name(arm.model.name());
  for (int j : arm.chain.movable_joints) response->add_joint_names(arm.model.joint(j).name);
  response->set_link_count(static_cast<uint32_t>(arm.model.links().size()));
  FillWorkspace(arm, response->mutable_workspace());
  std::lock_guard<std::mutex> lock(mutex_);
  arm_ = *std::move(loaded);
  return grpc::Status::OK;
}

grpc::Status KinematicsService::GetWorkspace(grpc::ServerContext*, const v1::GetWorkspaceRequest*,
                                             v1::Workspace* response) {
  std::shared_ptr<const LoadedArm> loaded = arm();
  if (!loaded) {
    return ToGrpcStatus(absl::FailedPreconditionError("no robot loaded: call LoadRobot first"));
  }
  FillWorkspace(*loaded, response);
  return grpc::Status::OK;
}

}  // namespace designate::kinematics_service
