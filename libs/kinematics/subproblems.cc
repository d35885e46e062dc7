#include "libs/kinematics/subproblems.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace designate::kinematics::subproblem {
namespace {

/// The solutions of A cos(theta) + B sin(theta) = C.
Angles SolveSinusoid(double A, double B, double C) {
  Angles out;
  const double amplitude = std::hypot(A, B);
  if (amplitude < 1e-14) return out;  // the equation does not depend on theta.
  const double ratio = C / amplitude;
  if (std::abs(ratio) > 1.0 + kTangentTolerance) return out;
  const double phase = std::atan2(B, A);
  const double spread = std::acos(std::clamp(ratio, -1.0, 1.0));
  out.Add(std::remainder(phase + spread, 2 * std::numbers::pi));
  out.Add(std::remainder(phase - spread, 2 * std::numbers::pi));
  return out;
}

}  // namespace

Eigen::Vector3d Rotate(const Eigen::Vector3d& k, double theta, const Eigen::Vector3d& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return c * v + s * k.cross(v) + (1.0 - c) * k.dot(v) * k;
}

double RotationAngle(const Eigen::Vector3d& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  // With p' and q' the parts perpendicular to k: R(k, theta) p' = cos p' + sin (k x p').
  const Eigen::Vector3d p_perp = p - k.dot(p) * k;
  return std::atan2(k.cross(p_perp).dot(q), p_perp.dot(q));
}

AnglePairs TwoRotations(const Eigen::Vector3d& k1, const Eigen::Vector3d& k2,
                        const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  // z = R(k2, theta2) p = R(k1, -theta1) q lies on both cones: k1.z = k1.q, k2.z = k2.p, |z| =
  // |p|. Write z = a k1 + b k2 + c (k1 x k2).
  AnglePairs out;
  const double k12 = k1.dot(k2);
  const double det = 1.0 - k12 * k12;
  if (det < 1e-12) return out;
  const double u = k1.dot(q), w = k2.dot(p);
  const double a = (u - k12 * w) / det;
  const double b = (w - k12 * u) / det;
  const Eigen::Vector3d k1xk2 = k1.cross(k2);
  const double in_plane = a * a + b * b + 2.0 * a * b * k12;
  const double c_squared = (p.squaredNorm() - in_plane) / k1xk2.squaredNorm();
  const double scale = std::max(p.squaredNorm(), 1e-30);
  if (c_squared < -kTangentTolerance * scale) return out;
  const Eigen::Vector3d z0 = a * k1 + b * k2;
  const double c = std::sqrt(std::max(c_squared, 0.0));
  for (double sign : {1.0, -1.0}) {
    const Eigen::Vector3d z = z0 + sign * c * k1xk2;
    out.Add(RotationAngle(k1, z, q), RotationAngle(k2, p, z));
  }
  return out;
}

Angles RotationToDistance(const Eigen::Vector3d& k, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& q, double d) {
  // Along k nothing changes; in the plane, |R p' - q'|^2 = |p'|^2 + |q'|^2 - 2 (R p') . q'.
  const Eigen::Vector3d p_perp = p - k.dot(p) * k, q_perp = q - k.dot(q) * k;
  const double along = k.dot(p - q);
  const double d_perp_squared = d * d - along * along;
  // (R p') . q' = cos (p'.q') + sin ((k x p').q').
  const double A = p_perp.dot(q_perp), B = k.cross(p_perp).dot(q_perp);
  const double C = 0.5 * (p_perp.squaredNorm() + q_perp.squaredNorm() - d_perp_squared);
  return SolveSinusoid(A, B, C);
}

Angles RotationToHeight(const Eigen::Vector3d& k, const Eigen::Vector3d& h,
                        const Eigen::Vector3d& p, double d) {
  // h . R p = (k.p)(h.k) + cos h.(p - (k.p) k) + sin h.(k x p).
  const double kp = k.dot(p);
  return SolveSinusoid(h.dot(p - kp * k), h.dot(k.cross(p)), d - kp * h.dot(k));
}

}  // namespace designate::kinematics::subproblem
