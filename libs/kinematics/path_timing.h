#pragma once

// Timing a collision-free joint-space polyline for the arm to follow.
//
// Rest to rest, each segment is the fastest trapezoid (or triangle) of velocity the limits allow.
// Blended, the arm passes each interior corner without stopping: the two segments' constant
// velocities are joined by a parabolic blend, the same blend duration for every joint, so the blend
// is a quadratic Bezier curve in joint space that cuts the corner inside the triangle of its two
// segments. The blend is sent as samples whose chords stay within `max_chord_error` of the curve,
// and each run of blends is checked whole, point to point, as densely as the planner checks its
// segments: the trajectory the arm follows point to point is the trajectory that was checked. Where
// a corner's blend meets something, the arm stops at that corner instead, and the runs on either
// side are blended on their own. The start and the goal are at rest; every joint stays within its
// velocity limit, `acceleration_limit` and the corners' convex hull (so within its position
// limits).

#include <Eigen/Core>
#include <vector>

#include "libs/kinematics/arm_kinematics.h"
#include "libs/kinematics/collision_checker.h"

namespace designate::kinematics {

struct TimedPath {
  std::vector<Eigen::VectorXd> waypoints;   // arm joints, start first, goal last.
  std::vector<double> times_s;              // from the start, one per waypoint, increasing.
  std::vector<Eigen::VectorXd> velocities;  // one per waypoint; zero at the start and the goal.
};

struct BlendOptions {
  double acceleration_limit = 1.0;    // rad/s^2 or m/s^2, every joint.
  double max_step_m = 0.01;           // largest motion of any link point between checks.
  double max_chord_error = 1e-3;      // rad or m: a blend's samples against the curve they sample.
  bool stop_at_every_corner = false;  // rest at every corner: no blends.
};

struct BlendedPath {
  TimedPath path;
  int stops = 0;  // interior corners where a blend met something and the arm stops instead.
};

/// Times `corners` (start first, goal last, no repeated corner, every segment already checked
/// free by `checker` at `options.max_step_m`) with blends at the interior corners.
BlendedPath BlendCorners(const ArmKinematics& arm, const CollisionChecker& checker,
                         const std::vector<Eigen::VectorXd>& corners, const BlendOptions& options);

}  // namespace designate::kinematics
