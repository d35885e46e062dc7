#pragma once

// The geometric subproblems that closed-form inverse kinematics is assembled from (Paden and
// Kahan; Murray, Li and Sastry, "A Mathematical Introduction to Robotic Manipulation", 3.3; the
// same four in Elias and Wen's IK-Geo). Each rotation is about a unit axis k through the origin:
// callers subtract a point on the joint axis first. Angles are in (-pi, pi].
//
// Subproblems 2 to 4 return their solutions as two branches or none: a tangent case returns its
// double root twice, so a branch keeps its index as the target moves (the 1D searches of the
// closed-form IK follow each branch). Where rounding puts a tangent case just outside the
// solvable range (a cosine of 1 + 1e-12), the argument is clamped within `kTangentTolerance`;
// farther out there is no solution.

#include <Eigen/Geometry>
#include <array>

namespace designate::kinematics::subproblem {

inline constexpr double kTangentTolerance = 1e-7;

/// At most two solutions of a scalar angle.
struct Angles {
  std::array<double, 2> value{};
  int count = 0;
  void Add(double angle) { value[count++] = angle; }
};

/// At most two solutions of an angle pair.
struct AnglePairs {
  std::array<std::array<double, 2>, 2> value{};
  int count = 0;
  void Add(double first, double second) { value[count++] = {first, second}; }
};

/// R(k, theta) v, by Rodrigues' formula.
Eigen::Vector3d Rotate(const Eigen::Vector3d& k, double theta, const Eigen::Vector3d& v);

/// Subproblem 1: the theta that brings R(k, theta) p closest to q. Exact when p and q have the
/// same component along k and the same distance from it; 0 when either lies on the axis.
double RotationAngle(const Eigen::Vector3d& k, const Eigen::Vector3d& p, const Eigen::Vector3d& q);

/// Subproblem 2: every (theta1, theta2) with R(k1, theta1) R(k2, theta2) p = q, for axes that are
/// not parallel. Requires |p| = |q|; none when the two cones do not meet.
AnglePairs TwoRotations(const Eigen::Vector3d& k1, const Eigen::Vector3d& k2,
                        const Eigen::Vector3d& p, const Eigen::Vector3d& q);

/// Subproblem 3: every theta with |R(k, theta) p - q| = d.
Angles RotationToDistance(const Eigen::Vector3d& k, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& q, double d);

/// Subproblem 4: every theta with h . R(k, theta) p = d.
Angles RotationToHeight(const Eigen::Vector3d& k, const Eigen::Vector3d& h,
                        const Eigen::Vector3d& p, double d);

}  // namespace designate::kinematics::subproblem
