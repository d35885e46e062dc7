#include "libs/geometry/planar_drive.h"

#include <algorithm>
#include <cmath>

namespace designate::geometry {
namespace {

double Wrap(double angle) { return std::remainder(angle, 2 * M_PI); }

constexpr double kTinyDistanceM = 1e-3;

}  // namespace

PlanarDrive::Leg PlanarDrive::MakeLeg(double amount, double v_max, double a_max) {
  Leg leg;
  leg.amount = amount;
  leg.a = a_max;
  const double d = std::abs(amount);
  if (d * a_max >= v_max * v_max) {
    leg.v_peak = v_max;
    leg.t_accel = v_max / a_max;
    leg.duration = d / v_max + leg.t_accel;
  } else {
    leg.t_accel = std::sqrt(d / a_max);
    leg.v_peak = a_max * leg.t_accel;
    leg.duration = 2 * leg.t_accel;
  }
  return leg;
}

double PlanarDrive::Leg::Progress(double t) const {
  t = std::clamp(t, 0.0, duration);
  const double d = std::abs(amount);
  double s;
  if (t < t_accel) {
    s = 0.5 * a * t * t;
  } else if (t < duration - t_accel) {
    s = 0.5 * a * t_accel * t_accel + v_peak * (t - t_accel);
  } else {
    const double remaining = duration - t;
    s = d - 0.5 * a * remaining * remaining;
  }
  return amount >= 0 ? s : -s;
}

double PlanarDrive::Leg::Rate(double t) const {
  if (t <= 0 || t >= duration) return 0.0;
  const double v = t < t_accel ? a * t : (t > duration - t_accel ? a * (duration - t) : v_peak);
  return amount >= 0 ? v : -v;
}

PlanarDrive::PlanarDrive(const Pose2d& start, const Pose2d& goal, const BaseLimits& limits)
    : start_(start) {
  const double dx = goal.x - start.x, dy = goal.y - start.y;
  distance_ = std::hypot(dx, dy);
  heading_ = distance_ < kTinyDistanceM ? start.yaw : std::atan2(dy, dx);
  if (distance_ < kTinyDistanceM) distance_ = 0;
  turn1_ = MakeLeg(Wrap(heading_ - start.yaw), limits.max_yaw_rate_rps,
                   limits.max_yaw_acceleration_rps2);
  straight_ = MakeLeg(distance_, limits.max_speed_mps, limits.max_acceleration_mps2);
  turn2_ =
      MakeLeg(Wrap(goal.yaw - heading_), limits.max_yaw_rate_rps, limits.max_yaw_acceleration_rps2);
  t_[1] = turn1_.duration;
  t_[2] = t_[1] + straight_.duration;
  t_[3] = t_[2] + turn2_.duration;
}

DriveSample PlanarDrive::At(double t_s) const {
  const double t = std::clamp(t_s, 0.0, t_[3]);
  DriveSample sample;
  const double yaw1 = start_.yaw + turn1_.Progress(t);
  const double along = straight_.Progress(t - t_[1]);
  sample.pose.x = start_.x + along * std::cos(heading_);
  sample.pose.y = start_.y + along * std::sin(heading_);
  sample.pose.yaw = Wrap(yaw1 + turn2_.Progress(t - t_[2]));
  sample.forward_mps = straight_.Rate(t - t_[1]);
  sample.yaw_rate_rps = turn1_.Rate(t) + turn2_.Rate(t - t_[2]);
  return sample;
}

Eigen::Vector3d DisplacementInBase(const Pose2d& from, const Pose2d& to) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double c = std::cos(from.yaw), s = std::sin(from.yaw);
  return {c * dx + s * dy, -s * dx + c * dy, Wrap(to.yaw - from.yaw)};
}

Eigen::Vector2d ToOdom(const Pose2d& pose, const Eigen::Vector2d& p_Base) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * p_Base.x() - s * p_Base.y(), pose.y + s * p_Base.x() + c * p_Base.y()};
}

}  // namespace designate::geometry
