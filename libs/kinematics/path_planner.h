#pragma once

// Collision-checked joint-space paths with OMPL (SPEC "Beyond the paper"): plan, simplify, check
// every segment densely, and time-parameterise within the velocity and acceleration limits.
//
// Validity: a state is valid when CollisionChecker finds no contact. A segment is valid when
// every state on it, sampled so that no point of any link moves more than `max_step_m` between
// two samples (CollisionChecker::MotionBound), is valid; OMPL uses the same segment check, so
// simplification cannot skip it either, and OMPL's final path is checked again. Between two samples
// no point is more than max_step_m / 2 from where it was checked, so with the checker's padding at
// least that large the true (unpadded) geometry is free along the whole segment, not only at the
// samples; PlanPath refuses a max_step_m above twice the padding.
//
// Search: the straight joint-space segment from start to goal is checked first (densely, as any
// segment); when it is free it is the path, and OMPL is not called. Next the caller's via hints
// (earlier paths' via points) are tried the same way. Otherwise OMPL's planner searches, and its
// path is simplified by rounds of vertex reduction and shortcutting while a round shortens it by at
// least 1%. Segments are checked from their end and then at ever finer midpoints, so a blocked
// segment is usually refused within a few checks.
//
// Outcomes follow OMPL's PlannerStatus: exact, approximate (never returned as a path: the arm does
// not follow an approximate path), timeout, invalid start, invalid goal.
//
// Thread safety: PlanPath keeps no state between calls (each call builds its own OMPL setup), so
// calls may run concurrently, sharing one checker (whose const methods are thread-safe).
// Lifetimes: `arm` and `checker` are borrowed for the call only. An exception inside OMPL becomes
// INTERNAL naming its cause.
//
// Timing (path_timing.h): the arm passes the path's corners on parabolic blends, each checked as
// densely as the path and replaced by a stop where it meets something; every joint stays within
// its velocity limit and the acceleration limit (URDFs carry none: `acceleration_limit` applies
// to every joint). With `blend_corners` false it stops at every corner.

#include <Eigen/Core>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/kinematics/arm_kinematics.h"
#include "libs/kinematics/collision_checker.h"
#include "libs/kinematics/path_timing.h"
#include "libs/kinematics/plan_outcome.h"

namespace designate::kinematics {

struct PlannerOptions {
  std::string planner =
      "RRTConnect";  // RRTConnect, RRT, RRTstar, PRM, KPIECE1, BKPIECE1, LBKPIECE1, EST, SBL
  double max_planning_time_s = 5.0;
  double max_step_m = 0.01;         // largest motion of any link point between checks.
  double acceleration_limit = 1.0;  // rad/s^2 or m/s^2, every joint.
  bool simplify = true;
  /// Pass the path's interior corners without stopping, on blends checked as densely as the
  /// path (path_timing.h); false stops at every corner.
  bool blend_corners = true;
  /// Anytime planners (RRTstar, PRM) go on improving a path until the budget ends. By default they
  /// stop at the first exact path, as the others do (the simplifier shortens it); true lets them
  /// spend the whole of max_planning_time_s.
  bool refine_until_budget = false;
  /// Interior waypoints of earlier paths, tried in order after the straight segment and before
  /// the search: q_start, a hint's waypoints, q_goal. The first that is free (checked as densely
  /// as any segment) replaces the search, and is simplified as a search's path would be. An arm
  /// that starts from the same pose again and again (stowed) reaches goals near an earlier one
  /// through that one's via points.
  std::vector<std::vector<Eigen::VectorXd>> via_hints;

  absl::Status Validate() const;
};

struct PlanResult {
  PlanOutcome outcome = PlanOutcome::kTimeout;
  TimedPath path;  // set only for kExact: the trajectory, blends sampled.
  /// The checked polyline the trajectory follows: start, the corners it blends or stops at, goal.
  std::vector<Eigen::VectorXd> corners;
  int stops = 0;        // interior corners where a blend met something and the arm stops instead.
  std::string message;  // what collided, for invalid start or goal.
  double planning_time_s = 0;
  bool direct = false;  // the straight joint-space segment was free, and is the path.
  int via_hint = -1;    // the index of the via hint that was free, when one was.
  /// The caller's deadline, not max_planning_time_s, bounded the search (so a timeout or an
  /// approximate outcome says the deadline passed, not that the budget was too short).
  bool deadline_bound = false;
  bool cancelled = false;  // PlanTermination::cancelled stopped it.
};

/// When a search gives up besides its budget, in OMPL's PlannerTerminationCondition style: the
/// caller's deadline, or as soon as `cancelled` answers true (polled from another thread every
/// kCancelPollS during the search and between simplification rounds; it must be thread-safe).
struct PlanTermination {
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  std::function<bool()> cancelled;  // empty: never cancelled.
  static constexpr double kCancelPollS = 0.01;
  bool Cancelled() const { return cancelled && cancelled(); }
};

/// INVALID_ARGUMENT for bad options, an unknown planner name, joint vectors of the wrong size, or
/// a max_step_m more than twice the checker's padding. A cancelled search answers kTimeout with
/// `cancelled` set.
absl::StatusOr<PlanResult> PlanPath(const ArmKinematics& arm, const CollisionChecker& checker,
                                    const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                    const PlannerOptions& options,
                                    const PlanTermination& termination = {});

/// The first waypoint index whose segment (from the previous waypoint) or state is invalid, with
/// what collided; nullopt when the whole path is valid at `max_step_m`.
std::optional<std::pair<int, Contact>> FindInvalidWaypoint(const CollisionChecker& checker,
                                                           const std::vector<Eigen::VectorXd>& path,
                                                           double max_step_m);

}  // namespace designate::kinematics
