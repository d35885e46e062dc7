// REFINE (the verdict itself is refine_verdict.h), GOAL, IK, PLAN and MOVE: from the refined POI
// to the arm at the goal.

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "libs/orchestration/designation_run.h"
#include "libs/orchestration/refine_verdict.h"

namespace designate::orchestration::internal {

absl::Status DesignationRun::Refine() {
  StageTimer timer(Stage::kRefine, result_);
  absl::StatusOr<CastOutcome> cast = ports_.perception->CastRay(InMap(ray_B_), CastMode::kRefined);
  if (!cast.ok()) return AtStage(Stage::kRefine, cast.status());
  const RefineContext context{.source = estimate_B_.source,
                              .segment_far_m = estimate_B_.segment_far_m,
                              .sphere_exit_m = sphere_exit_m_,
                              .workspace_radius_m = robot_.bounds.workspace_radius_m};
  if (absl::Status verdict = JudgeRefinedCast(*cast, context, options_.refine_limits());
      !verdict.ok()) {
    return AtStage(Stage::kRefine, verdict);
  }
  absl::StatusOr<Hit> hit = InBase(*cast->hit);
  if (!hit.ok()) return AtStage(Stage::kRefine, hit.status());
  result_->refined = *hit;
  emit_(Event{.stage = Stage::kRefine,
              .message = absl::StrCat(
                  "refined POI ", hit->distance_m, " m along the ray, confidence ", hit->confidence,
                  " (fit residual ", 1e3 * hit->fit_rms_m, " mm over ", hit->points_fitted,
                  " points, ", hit->incidence_rad * 180 / M_PI, " deg from the normal)"),
              .point = hit->p_FoPoi_F});
  return Cancelled(Stage::kRefine);
}

absl::Status DesignationRun::Goal(double standoff_m) {
  StageTimer timer(Stage::kGoal, result_);
  absl::StatusOr<Eigen::Isometry3d> X_BG =
      ports_.kinematics->ComputeGoalPose(result_->refined->p_FoPoi_F, standoff_m);
  if (!X_BG.ok()) return AtStage(Stage::kGoal, X_BG.status());
  result_->X_BG = *X_BG;
  emit_(Event{.stage = Stage::kGoal,
              .message = absl::StrCat("goal pose ", standoff_m, " m off the POI"),
              .pose = *X_BG});
  return Cancelled(Stage::kGoal);
}

absl::Status DesignationRun::Ik() {
  StageTimer timer(Stage::kIk, result_);
  absl::StatusOr<JointState> now = JointsNow(Stage::kIk);
  if (!now.ok()) return now.status();
  current_ = ArmJoints(*now, robot_.arm_joint_names);
  absl::StatusOr<IkSolutions> solved = ports_.kinematics->SolveIk(*result_->X_BG, current_);
  if (!solved.ok()) return AtStage(Stage::kIk, solved.status());
  if (solved->solutions.empty())
    return AtStage(Stage::kIk, absl::OutOfRangeError("kinematics: no solution"));
  solutions_ = solved->solutions;
  result_->joint_solution = solutions_[0];
  result_->ik_mode = solved->mode;
  const double nearest = solved->distances.empty() ? 0.0 : solved->distances[0];
  Emit(Stage::kIk, absl::StrCat(solutions_.size(), " solutions (", solved->mode, "), the nearest ",
                                nearest, " from the current joints"));
  return Cancelled(Stage::kIk);
}

// The nearest solution first; when its goal is in collision, or no path to it is found in time,
// the next ones (a different elbow or wrist may be free), up to max_solutions_tried.
absl::Status DesignationRun::Plan(double standoff_m) {
  StageTimer timer(Stage::kPlan, result_);
  // Only what the arm can touch: a map grows with every scan and every drive.
  const MapRegion reach{.p_MoC_M = X_MB_ * robot_.bounds.workspace_center_B,
                        .radius_m = robot_.bounds.collision_radius_m};
  absl::StatusOr<VoxelSet> voxels = ports_.perception->GetOccupiedVoxels(reach);
  if (!voxels.ok()) return AtStage(Stage::kPlan, voxels.status());
  if (MapFrame() != robot_.base_frame) {  // into B, where the planner works.
    const Eigen::Isometry3d X_BM = X_MB_.inverse();
    for (Eigen::Vector3d& center : voxels->centers) center = X_BM * center;
    voxels->frame_id = robot_.base_frame;
  }
  std::string failures;
  const size_t tries =
      std::min(solutions_.size(), static_cast<size_t>(options_.max_solutions_tried));
  for (size_t k = 0; k < tries; ++k) {
    absl::StatusOr<bool> planned = PlanTo(k, standoff_m, *voxels, &failures);
    if (!planned.ok()) return planned.status();
    if (*planned) return Cancelled(Stage::kPlan);
    if (absl::Status s = Cancelled(Stage::kPlan); !s.ok()) return s;
  }
  return AtStage(Stage::kPlan, absl::AbortedError(absl::StrCat(
                                   "kinematics: no collision-free path (", failures, ")")));
}

// True when solution k has a path (now the result's); false to try the next one.
absl::StatusOr<bool> DesignationRun::PlanTo(size_t k, double standoff_m, const VoxelSet& voxels,
                                            std::string* failures) {
  const PathRequest path_request{
      .start = current_,
      .goal = solutions_[k],
      .voxels = &voxels,
      .allowed_zone_center_B = result_->refined->p_FoPoi_F,
      .allowed_zone_radius_m = standoff_m + options_.allowed_zone_extra_m,
      .max_planning_time_s = options_.plan_time_s,
      .stop_at_corners = options_.stop_at_corners};
  absl::StatusOr<PathPlan> plan = ports_.kinematics->PlanPath(path_request, cancelled_);
  if (absl::Status s = Cancelled(Stage::kPlan); !s.ok()) return s;  // the call was cut short.
  if (!plan.ok()) return AtStage(Stage::kPlan, plan.status());
  if (plan->outcome == PlanOutcome::kExact) {
    result_->joint_solution = solutions_[k];
    result_->path = std::move(plan->trajectory);
    Emit(Stage::kPlan, absl::StrCat("collision-checked path of ", result_->path.points.size(),
                                    " points to IK solution ", k + 1, " of ", solutions_.size(),
                                    ", against ", voxels.centers.size(), " map voxels"));
    return true;
  }
  absl::StrAppend(failures, failures->empty() ? "" : "; ", "solution ", k + 1, ": ",
                  PlanOutcomeName(plan->outcome), " ", plan->message);
  if (plan->outcome == PlanOutcome::kInvalidStart) {  // no other goal helps then.
    return AtStage(Stage::kPlan, absl::FailedPreconditionError(absl::StrCat(
                                     "kinematics: the arm's start is invalid (", *failures, ")")));
  }
  Emit(Stage::kPlan,
       absl::StrCat("no path to IK solution ", k + 1, " (", PlanOutcomeName(plan->outcome), ")"));
  return false;
}

absl::Status DesignationRun::Move() {
  StageTimer timer(Stage::kMove, result_);
  if (result_->path.points.size() <= 1) {  // the planner found the arm at the goal already.
    Emit(Stage::kMove, "the arm is already at the goal: nothing to move");
    result_->executed = true;
    return absl::OkStatus();
  }
  int reported = -1;
  const auto progress = [&](double fraction) {
    const int tenth = static_cast<int>(10 * fraction);
    if (tenth <= reported) return;
    reported = tenth;
    Emit(Stage::kMove, absl::StrCat("moving: ", 10 * tenth, "%"));
  };
  const auto t0 = StageTimer::Clock::now();
  absl::StatusOr<bool> done = ports_.devices->Execute(result_->path, progress, cancelled_);
  timer.AddDevice(static_cast<int64_t>(result_->path.duration_s() * 1e9), StageTimer::Since(t0));
  if (cancelled_())
    return AtStage(Stage::kMove,
                   absl::CancelledError("the designation was cancelled; the arm stopped"));
  if (!done.ok()) return AtStage(Stage::kMove, done.status());
  result_->executed = *done;
  return absl::OkStatus();
}

}  // namespace designate::orchestration::internal
