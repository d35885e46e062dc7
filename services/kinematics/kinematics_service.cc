#include "services/kinematics/kinematics_service.h"

#include "absl/strings/str_cat.h"
#include "proto/wire/convert.h"
#include "proto/wire/status.h"

namespace designate::kinematics_service {
namespace {

using wire::ToGrpcStatus;

void FillWorkspace(const LoadedArm& arm, v1::Workspace* out) {
  out->set_frame_id(arm.model.link(arm.chain.base_link).name);
  wire::ToProto(arm.workspace.p_BoC_B, out->mutable_sphere()->mutable_center());
  out->mutable_sphere()->set_radius(arm.workspace.radius);
  out->set_collision_radius_m(arm.self_collision->GeometryReach());
  out->set_lowest_joint(arm.model.joint(arm.workspace.lowest_joint).name);
  for (const std::string& name : arm.solver.arm().joint_names()) out->add_joint_names(name);
}

absl::StatusOr<kinematics::GoalPose> GoalFor(const LoadedArm& arm, const v1::Point& poi,
                                             double standoff_m, double vertical_offset_m) {
  absl::StatusOr<Eigen::Vector3d> p_BoPoi_B = wire::FromProto(poi, "poi");
  if (!p_BoPoi_B.ok()) return p_BoPoi_B.status();
  kinematics::GoalPoseOptions options;
  if (standoff_m != 0.0) options.standoff_m = standoff_m;
  options.vertical_offset_m = vertical_offset_m;
  return kinematics::CalcGoalPose(*p_BoPoi_B, arm.end_effector, options);
}

absl::StatusOr<kinematics::IkMode> ToMode(v1::SolveIkRequest::Mode mode) {
  switch (mode) {
    case v1::SolveIkRequest::MODE_UNSPECIFIED:
    case v1::SolveIkRequest::AUTO:
      return kinematics::IkMode::kAuto;
    case v1::SolveIkRequest::POSE_6D:
      return kinematics::IkMode::kPose6D;
    case v1::SolveIkRequest::POSITION_DIRECTION_5D:
      return kinematics::IkMode::kPositionDirection5D;
    default:
      return absl::InvalidArgumentError(absl::StrCat("unknown IK mode ", mode));
  }
}

/// The IK request and options a SolveIk call asks for, with its target's tool pose.
absl::StatusOr<std::pair<kinematics::IkRequest, kinematics::IkOptions>> ToIk(
    const LoadedArm& arm, const v1::SolveIkRequest& request, const grpc::ServerContext& context) {
  kinematics::IkRequest ik;
  if (request.has_pose()) {
    absl::StatusOr<Eigen::Isometry3d> X_BTool = wire::FromProto(request.pose(), "pose");
    if (!X_BTool.ok()) return X_BTool.status();
    ik.X_BTool = *X_BTool;
    ik.desired_pitch_rad = kinematics::PitchOf(X_BTool->linear());
  } else if (request.has_poi()) {
    absl::StatusOr<kinematics::GoalPose> goal = GoalFor(arm, request.poi(), 0.0, 0.0);
    if (!goal.ok()) return goal.status();
    ik.X_BTool = goal->X_BTool;
    ik.desired_pitch_rad = goal->pitch_rad;
  } else {
    return absl::InvalidArgumentError("set a target: pose or poi");
  }
  absl::StatusOr<Eigen::VectorXd> current = ArmPositions(arm, request.current(), "current");
  if (!current.ok()) return current.status();
  ik.q_current = *std::move(current);
  ik.deadline = SteadyDeadline(context);
  kinematics::IkOptions options;
  absl::StatusOr<kinematics::IkMode> mode = ToMode(request.mode());
  if (!mode.ok()) return mode.status();
  options.mode = *mode;
  if (request.pitch_tolerance() != 0.0) options.pitch_tolerance_rad = request.pitch_tolerance();
  options.max_solutions = static_cast<int>(std::min<uint32_t>(request.max_solutions(), 1000));
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  return std::make_pair(ik, options);
}

}  // namespace

KinematicsService::KinematicsService(std::unique_ptr<LoadedArm> arm) : arm_(std::move(arm)) {}

absl::StatusOr<std::shared_ptr<const LoadedArm>> KinematicsService::arm() const {
  MutexLock lock(&mutex_);
  if (!arm_) return absl::FailedPreconditionError("no robot loaded: call LoadRobot first");
  return arm_;
}

grpc::Status KinematicsService::LoadRobot(grpc::ServerContext*, const v1::LoadRobotRequest* request,
                                          v1::LoadRobotResponse* response) {
  absl::StatusOr<std::unique_ptr<LoadedArm>> loaded = LoadArm(*request);
  if (!loaded.ok()) return ToGrpcStatus(loaded.status());
  const LoadedArm& arm = **loaded;
  response->set_robot_name(arm.model.name());
  for (const std::string& name : arm.solver.arm().joint_names()) response->add_joint_names(name);
  response->set_link_count(static_cast<uint32_t>(arm.model.links().size()));
  FillWorkspace(arm, response->mutable_workspace());
  response->set_ik_method(arm.solver.closed_form_summary());
  MutexLock lock(&mutex_);
  arm_ = *std::move(loaded);
  return grpc::Status::OK;
}

grpc::Status KinematicsService::GetWorkspace(grpc::ServerContext*, const v1::GetWorkspaceRequest*,
                                             v1::Workspace* response) {
  absl::StatusOr<std::shared_ptr<const LoadedArm>> loaded = arm();
  if (!loaded.ok()) return ToGrpcStatus(loaded.status());
  FillWorkspace(**loaded, response);
  return grpc::Status::OK;
}

grpc::Status KinematicsService::ComputeGoalPose(grpc::ServerContext*,
                                                const v1::ComputeGoalPoseRequest* request,
                                                v1::ComputeGoalPoseResponse* response) {
  absl::StatusOr<std::shared_ptr<const LoadedArm>> loaded = arm();
  if (!loaded.ok()) return ToGrpcStatus(loaded.status());
  absl::StatusOr<kinematics::GoalPose> goal =
      GoalFor(**loaded, request->poi(), request->standoff_m(), request->vertical_offset_m());
  if (!goal.ok()) return ToGrpcStatus(goal.status());
  wire::ToProto(goal->X_BTool, response->mutable_goal());
  wire::ToProto(goal->X_BTip, response->mutable_tip_goal());
  response->set_pitch(goal->pitch_rad);
  return grpc::Status::OK;
}

grpc::Status KinematicsService::SolveIk(grpc::ServerContext* context,
                                        const v1::SolveIkRequest* request,
                                        v1::SolveIkResponse* response) {
  absl::StatusOr<std::shared_ptr<const LoadedArm>> loaded = arm();
  if (!loaded.ok()) return ToGrpcStatus(loaded.status());
  const LoadedArm& arm = **loaded;
  auto ik = ToIk(arm, *request, *context);
  if (!ik.ok()) return ToGrpcStatus(ik.status());
  absl::StatusOr<kinematics::IkResult> result = arm.solver.Solve(ik->first, ik->second);
  if (!result.ok()) return ToGrpcStatus(result.status());
  const std::vector<std::string>& names = arm.solver.arm().joint_names();
  for (const kinematics::IkSolution& solution : result->solutions) {
    v1::JointState* state = response->add_solutions();
    for (size_t i = 0; i < names.size(); ++i) {
      state->add_name(names[i]);
      state->add_position(solution.q[i]);
    }
    response->add_distances(solution.distance);
  }
  response->set_mode_used(kinematics::IkModeName(result->mode_used));
  wire::ToProto(ik->first.X_BTool, response->mutable_goal());
  return grpc::Status::OK;
}

}  // namespace designate::kinematics_service
