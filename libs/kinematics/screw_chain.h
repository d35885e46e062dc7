#pragma once

// A revolute arm as a product of exponentials (Brockett; Murray, Li and Sastry, ch. 3): each
// joint is a unit axis h through a point p, both in B at a home configuration q_home, and
//   X_BTool(q_home + dq) = exp(xi_1 dq_1) ... exp(xi_n dq_n) X_BTool(q_home).
// The closed-form IK works on this form, where the geometry of the axes (parallel, meeting at a
// point) is plain to test.

#include <Eigen/Geometry>
#include <vector>

#include "libs/kinematics/arm_kinematics.h"

namespace designate::kinematics {

struct JointScrew {
  Eigen::Vector3d h = Eigen::Vector3d::UnitZ();  // unit axis direction, B.
  Eigen::Vector3d p = Eigen::Vector3d::Zero();   // a point on the axis, B, metres.

  /// exp(xi q) applied to the point x_B.
  Eigen::Vector3d MovePoint(double q, const Eigen::Vector3d& x_B) const;
  /// exp(xi q) as a rigid transform.
  Eigen::Isometry3d Motion(double q) const;
  /// The joint turned the other way: exp(xi' q) = exp(-xi q).
  JointScrew Reversed() const { return {-h, p}; }
};

struct ScrewChain {
  std::vector<JointScrew> joints;  // base first.
  Eigen::Isometry3d X_BTool_home = Eigen::Isometry3d::Identity();
};

/// The screws of every actuated joint of `arm` at q_home. The arm must be all revolute (or
/// continuous) with no mimic joint; the caller checks.
ScrewChain CalcScrewChain(const ArmKinematics& arm, const Eigen::VectorXd& q_home);

/// True when the two axes are parallel (or antiparallel) within `tolerance` rad.
bool AreParallel(const JointScrew& a, const JointScrew& b, double tolerance);

/// The midpoint of the closest points of two axes that are not parallel.
Eigen::Vector3d MeetingPoint(const JointScrew& a, const JointScrew& b);

/// The mean of the pairwise meeting points of three axes, no two of them parallel.
Eigen::Vector3d MeetingPoint(const JointScrew& a, const JointScrew& b, const JointScrew& c);

/// True when the two axes are not parallel and pass within `tolerance` m of each other; then
/// *meet_B is the midpoint of their closest points.
bool Intersect(const JointScrew& a, const JointScrew& b, double tolerance, Eigen::Vector3d* meet_B);

/// True when the three axes pass through one point (within `tolerance` m), set in *meet_B.
bool MeetAtPoint(const JointScrew& a, const JointScrew& b, const JointScrew& c, double tolerance,
                 Eigen::Vector3d* meet_B);

}  // namespace designate::kinematics
