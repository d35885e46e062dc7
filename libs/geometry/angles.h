#pragma once

#include <cmath>
#include <numbers>

namespace designate::geometry {

/// Wraps an angle in radians to [-pi, pi).
inline double WrapToPi(double angle_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle_rad + std::numbers::pi, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  return wrapped - std::numbers::pi;
}

/// Shortest signed rotation (radians, in [-pi, pi)) that takes angle `from` to angle `to`.
inline double ShortestAngularDisplacement(double from_rad, double to_rad) {
  return WrapToPi(to_rad - from_rad);
}

}  // namespace designate::geometry
