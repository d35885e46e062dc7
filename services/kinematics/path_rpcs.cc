// KinematicsService::PlanPath and CheckPath: proto to libs/kinematics/path_planner and back.
#include "absl/strings/str_cat.h"
#include "libs/kinematics/path_planner.h"
#include "proto/wire/convert.h"
#include "proto/wire/enums.h"
#include "proto/wire/status.h"
#include "services/kinematics/kinematics_service.h"

namespace designate::kinematics_service {
namespace {

using wire::ToGrpcStatus;

absl::Status CheckVoxelFrame(const LoadedArm& arm, const v1::VoxelSet& voxels) {
  const std::string& base = arm.model.link(arm.chain.base_link).name;
  if (!voxels.frame_id().empty() && voxels.frame_id() != base) {
    return absl::InvalidArgumentError(absl::StrCat("voxels are in frame '", voxels.frame_id(),
                                                   "'; give them in the arm base frame '", base,
                                                   "'"));
  }
  return absl::OkStatus();
}

// One PlanPath holds a worker thread this long at most (docs/limits.md).
constexpr double kMaxPlanningTimeS = 600.0;

/// The environment a request describes: its voxels, minus the allowed zone.
template <typename Request>
absl::StatusOr<kinematics::Environment> EnvironmentOf(const LoadedArm& arm,
                                                      const Request& request) {
  if (request.use_perception_map()) {
    return absl::UnimplementedError(
        "use_perception_map: the perception map is not available yet; send the voxels instead");
  }
  kinematics::Environment environment;
  if (!request.has_voxels()) return environment;
  if (absl::Status s = CheckVoxelFrame(arm, request.voxels()); !s.ok()) return s;
  if (request.voxels().resolution_m() != 0.0)
    environment.resolution_m = request.voxels().resolution_m();
  for (int i = 0; i < request.voxels().centers_size(); ++i) {
    absl::StatusOr<Eigen::Vector3d> center =
        wire::FromProto(request.voxels().centers(i), absl::StrCat("voxels.centers[", i, "]"));
    if (!center.ok()) return center.status();
    environment.voxel_centers_B.push_back(*center);
  }
  return environment;
}

absl::StatusOr<std::unique_ptr<kinematics::CollisionChecker>> Checker(
    const LoadedArm& arm, const v1::JointState& state, kinematics::Environment environment) {
  absl::StatusOr<Eigen::VectorXd> q_model = ModelPositions(arm, state, "start");
  if (!q_model.ok()) return q_model.status();
  return arm.self_collision->WithScene(*q_model, environment);
}

void FillTrajectory(const LoadedArm& arm, const kinematics::TimedPath& path,
                    v1::JointTrajectory* out) {
  const std::vector<std::string>& names = arm.solver.arm().joint_names();
  out->mutable_header()->set_frame_id(arm.model.link(arm.chain.base_link).name);
  for (const std::string& name : names) out->add_joint_names(name);
  for (size_t i = 0; i < path.waypoints.size(); ++i) {
    v1::JointTrajectoryPoint* point = out->add_points();
    for (int j = 0; j < path.waypoints[i].size(); ++j) {
      point->add_positions(path.waypoints[i][j]);
      point->add_velocities(path.velocities[i][j]);
    }
    point->set_time_from_start_ns(static_cast<int64_t>(path.times_s[i] * 1e9));
  }
}

absl::StatusOr<std::vector<Eigen::VectorXd>> Waypoints(const LoadedArm& arm,
                                                       const v1::JointTrajectory& trajectory) {
  if (absl::Status s = wire::CheckTrajectoryValues(trajectory); !s.ok()) return s;
  std::vector<Eigen::VectorXd> waypoints;
  for (int i = 0; i < trajectory.points_size(); ++i) {
    const int64_t t_ns = trajectory.points(i).time_from_start_ns();
    if (t_ns < 0 || (i > 0 && t_ns < trajectory.points(i - 1).time_from_start_ns())) {
      return absl::InvalidArgumentError(absl::StrCat(
          "trajectory.points[", i, "].time_from_start_ns ", t_ns,
          t_ns < 0 ? " is negative" : " is before the previous point's: times must not decrease"));
    }
    v1::JointState state;
    *state.mutable_name() = trajectory.joint_names();
    *state.mutable_position() = trajectory.points(i).positions();
    absl::StatusOr<Eigen::VectorXd> q =
        ArmPositions(arm, state, absl::StrCat("trajectory.points[", i, "]"));
    if (!q.ok()) return q.status();
    waypoints.push_back(*std::move(q));
  }
  if (waypoints.empty()) return absl::InvalidArgumentError("trajectory has no points");
  return waypoints;
}

}  // namespace

grpc::Status KinematicsService::PlanPath(grpc::ServerContext* context,
                                         const v1::PlanPathRequest* request,
                                         v1::PlanPathResponse* response) {
  absl::StatusOr<std::shared_ptr<const LoadedArm>> loaded = arm();
  if (!loaded.ok()) return ToGrpcStatus(loaded.status());
  const LoadedArm& arm = **loaded;
  absl::StatusOr<Eigen::VectorXd> start = ArmPositions(arm, request->start(), "start");
  if (!start.ok()) return ToGrpcStatus(start.status());
  absl::StatusOr<Eigen::VectorXd> goal = ArmPositions(arm, request->goal(), "goal");
  if (!goal.ok()) return ToGrpcStatus(goal.status());
  absl::StatusOr<kinematics::Environment> environment = EnvironmentOf(arm, *request);
  if (!environment.ok()) return ToGrpcStatus(environment.status());
  absl::StatusOr<Eigen::Vector3d> zone =
      wire::FromProto(request->allowed_zone_center(), "allowed_zone_center");
  if (!zone.ok()) return ToGrpcStatus(zone.status());
  environment->allowed_center_B = *zone;
  environment->allowed_radius_m = request->allowed_zone_radius_m();
  if (absl::Status s = environment->Validate(); !s.ok()) return ToGrpcStatus(s);
  size_t on_the_arm = 0;
  auto checker = Checker(
      arm, request->start(),
      arm.self_collision->WithoutVoxelsOnTheArm(*start, *std::move(environment), &on_the_arm));
  if (!checker.ok()) return ToGrpcStatus(checker.status());
  kinematics::PlannerOptions options;
  if (!request->planner().empty()) options.planner = request->planner();
  if (request->max_planning_time_s() > kMaxPlanningTimeS) {
    return ToGrpcStatus(absl::InvalidArgumentError(
        absl::StrCat("max_planning_time_s ", request->max_planning_time_s(),
                     " is over the limit of ", kMaxPlanningTimeS, " s")));
  }
  if (request->max_planning_time_s() != 0.0)
    options.max_planning_time_s = request->max_planning_time_s();
  options.via_hints = arm.via_memory->Hints();
  options.blend_corners = !request->stop_at_corners();
  // The client's deadline, and its cancellation (a Stop, an OCU gone) polled during the search.
  const kinematics::PlanTermination termination{
      .deadline = SteadyDeadline(*context),
      .cancelled = [context] { return context->IsCancelled(); }};
  absl::StatusOr<kinematics::PlanResult> result =
      kinematics::PlanPath(arm.solver.arm(), **checker, *start, *goal, options, termination);
  if (!result.ok()) return ToGrpcStatus(result.status());
  if (result->cancelled) {
    return ToGrpcStatus(absl::CancelledError(
        absl::StrCat("the call was cancelled after ", result->planning_time_s, " s of planning")));
  }
  if (result->outcome == kinematics::PlanOutcome::kExact) {
    arm.via_memory->Remember(result->corners);
  }
  response->set_planning_time_s(result->planning_time_s);
  // The RPC's own deadline cut the planning short: the caller asked for no later answer.
  if (result->deadline_bound && result->outcome != kinematics::PlanOutcome::kExact) {
    return ToGrpcStatus(absl::DeadlineExceededError(
        absl::StrCat("the call's deadline passed before a path was found: ", result->message)));
  }
  response->set_message(on_the_arm == 0
                            ? result->message
                            : absl::StrCat(result->message, result->message.empty() ? "" : "; ",
                                           on_the_arm,
                                           " map voxels on the arm at its start were "
                                           "taken for the arm itself"));
  // Every other planner outcome is an answer the caller branches on (the orchestrator tries the
  // next IK solution on INVALID_GOAL or TIMEOUT): a trajectory comes only with EXACT, and an
  // approximate path is never returned.
  response->set_outcome(wire::ToProto(result->outcome));
  if (result->outcome == kinematics::PlanOutcome::kExact) {
    FillTrajectory(arm, result->path, response->mutable_trajectory());
  }
  return grpc::Status::OK;
}

grpc::Status KinematicsService::CheckPath(grpc::ServerContext*, const v1::CheckPathRequest* request,
                                          v1::CheckPathResponse* response) {
  absl::StatusOr<std::shared_ptr<const LoadedArm>> loaded = arm();
  if (!loaded.ok()) return ToGrpcStatus(loaded.status());
  const LoadedArm& arm = **loaded;
  absl::StatusOr<std::vector<Eigen::VectorXd>> waypoints = Waypoints(arm, request->trajectory());
  if (!waypoints.ok()) return ToGrpcStatus(waypoints.status());
  absl::StatusOr<kinematics::Environment> environment = EnvironmentOf(arm, *request);
  if (!environment.ok()) return ToGrpcStatus(environment.status());
  v1::JointState first;
  *first.mutable_name() = request->trajectory().joint_names();
  *first.mutable_position() = request->trajectory().points(0).positions();
  auto checker = Checker(arm, first, *std::move(environment));
  if (!checker.ok()) return ToGrpcStatus(checker.status());
  const auto invalid = kinematics::FindInvalidWaypoint(**checker, *waypoints,
                                                       kinematics::PlannerOptions().max_step_m);
  response->set_valid(!invalid.has_value());
  response->set_first_invalid_point(invalid ? invalid->first : -1);
  if (invalid) {
    response->add_colliding_links(invalid->second.link_a);
    if (!invalid->second.link_b.empty()) response->add_colliding_links(invalid->second.link_b);
  }
  return grpc::Status::OK;
}

}  // namespace designate::kinematics_service
