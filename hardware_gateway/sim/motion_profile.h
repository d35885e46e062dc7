#pragma once

// A rest-to-rest trapezoidal velocity profile for one axis: accelerate at a_max, cruise at
// v_max, decelerate (a triangle when the move is too short to reach v_max).

#include <algorithm>
#include <cmath>

namespace designate::hardware {

class TrapezoidProfile {
 public:
  TrapezoidProfile(double from, double to, double v_max, double a_max)
      : from_(from), distance_(std::abs(to - from)), sign_(to >= from ? 1.0 : -1.0), a_(a_max) {
    if (distance_ * a_max >= v_max * v_max) {
      v_peak_ = v_max;
      t_accel_ = v_max / a_max;
      duration_ = distance_ / v_max + t_accel_;
    } else {
      t_accel_ = std::sqrt(distance_ / a_max);
      v_peak_ = a_max * t_accel_;
      duration_ = 2 * t_accel_;
    }
  }

  double duration() const { return duration_; }  // s.

  double Position(double t) const {
    t = std::clamp(t, 0.0, duration_);
    double s;
    if (t < t_accel_) {
      s = 0.5 * a_ * t * t;
    } else if (t < duration_ - t_accel_) {
      s = 0.5 * a_ * t_accel_ * t_accel_ + v_peak_ * (t - t_accel_);
    } else {
      const double remaining = duration_ - t;
      s = distance_ - 0.5 * a_ * remaining * remaining;
    }
    return from_ + sign_ * s;
  }

  double Velocity(double t) const {
    if (t <= 0 || t >= duration_) return 0.0;
    const double v =
        t < t_accel_ ? a_ * t : (t > duration_ - t_accel_ ? a_ * (duration_ - t) : v_peak_);
    return sign_ * v;
  }

 private:
  double from_, distance_, sign_, a_;
  double v_peak_ = 0.0, t_accel_ = 0.0, duration_ = 0.0;
};

}  // namespace designate::hardware
