#pragma once

// A planar base's drive from one pose to another: turn in place toward the goal, drive straight,
// turn in place to the goal's heading, each leg a rest-to-rest trapezoid within the base's
// velocity and acceleration limits. The gateway's simulated base follows it; the orchestrator's
// approach search ranks base poses by its duration, so both agree on what a drive costs.
//
// Frames: poses are of the base link in the odometry frame O, on the ground (x, y in m, yaw in
// rad about the ground's normal).

#include <Eigen/Core>
#include <vector>

namespace designate::geometry {

struct Pose2d {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

struct BaseLimits {
  double max_speed_mps = 0.5;
  double max_yaw_rate_rps = 0.8;
  double max_acceleration_mps2 = 0.5;
  double max_yaw_acceleration_rps2 = 1.0;
};

/// The pose and velocity along a drive at one time.
struct DriveSample {
  Pose2d pose;
  double forward_mps = 0.0, yaw_rate_rps = 0.0;
};

/// Turn, straight, turn from `start` to `goal`. A goal closer than 1 mm is reached by the final
/// turn alone; a backward goal is driven forward after a half turn (the sensors look ahead).
class PlanarDrive {
 public:
  PlanarDrive(const Pose2d& start, const Pose2d& goal, const BaseLimits& limits);

  double duration_s() const { return t_[3]; }
  double distance_m() const { return distance_; }
  /// Where the base is `t_s` after the start (clamped to the drive).
  DriveSample At(double t_s) const;

 private:
  struct Leg {
    double from = 0, amount = 0;  // yaw or distance; signed.
    double v_peak = 0, a = 0, t_accel = 0, duration = 0;
    double Progress(double t) const;  // signed amount done by t.
    double Rate(double t) const;
  };
  static Leg MakeLeg(double amount, double v_max, double a_max);

  Pose2d start_;
  double heading_ = 0, distance_ = 0;
  Leg turn1_, straight_, turn2_;
  double t_[4] = {0, 0, 0, 0};  // leg boundaries.
};

/// The base's displacement from `from` to `to` in `from`'s own frame: forward, left (m) and the
/// change of heading (rad, wrapped to (-pi, pi]).
Eigen::Vector3d DisplacementInBase(const Pose2d& from, const Pose2d& to);

/// `p_Base` (a point in the base frame at `pose`) in O.
Eigen::Vector2d ToOdom(const Pose2d& pose, const Eigen::Vector2d& p_Base);

}  // namespace designate::geometry
