#include "libs/kinematics/screw_chain.h"

#include "libs/kinematics/subproblems.h"

namespace designate::kinematics {

Eigen::Vector3d JointScrew::MovePoint(double q, const Eigen::Vector3d& x_B) const {
  return p + subproblem::Rotate(h, q, x_B - p);
}

Eigen::Isometry3d JointScrew::Motion(double q) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(q, h).toRotationMatrix();
  X.translation() = p - X.linear() * p;
  return X;
}

ScrewChain CalcScrewChain(const ArmKinematics& arm, const Eigen::VectorXd& q_home) {
  // The Jacobian's columns are the joint twists at q_home: omega = h and v = h x (p_tool - o),
  // so the point of the axis nearest the tool is p_tool + h x v.
  ScrewChain chain;
  Jacobian J(6, arm.num_joints());
  arm.CalcToolPoseAndJacobian(q_home, &chain.X_BTool_home, &J);
  const Eigen::Vector3d p_tool = chain.X_BTool_home.translation();
  for (int i = 0; i < arm.num_joints(); ++i) {
    const Eigen::Vector3d h = J.col(i).tail<3>().normalized();
    chain.joints.push_back({h, p_tool + h.cross(J.col(i).head<3>())});
  }
  return chain;
}

bool AreParallel(const JointScrew& a, const JointScrew& b, double tolerance) {
  return a.h.cross(b.h).norm() <= tolerance;
}

Eigen::Vector3d MeetingPoint(const JointScrew& a, const JointScrew& b) {
  // Closest points a.p + s a.h and b.p + t b.h.
  const Eigen::Vector3d n = a.h.cross(b.h), d = b.p - a.p;
  const double n2 = n.squaredNorm();
  const double s = d.cross(b.h).dot(n) / n2, t = d.cross(a.h).dot(n) / n2;
  return 0.5 * (a.p + s * a.h + b.p + t * b.h);
}

Eigen::Vector3d MeetingPoint(const JointScrew& a, const JointScrew& b, const JointScrew& c) {
  return (MeetingPoint(a, b) + MeetingPoint(b, c) + MeetingPoint(a, c)) / 3.0;
}

bool Intersect(const JointScrew& a, const JointScrew& b, double tolerance,
               Eigen::Vector3d* meet_B) {
  const Eigen::Vector3d n = a.h.cross(b.h);
  if (n.norm() <= tolerance) return false;
  if (std::abs((b.p - a.p).dot(n)) / n.norm() > tolerance) return false;
  *meet_B = MeetingPoint(a, b);
  return true;
}

bool MeetAtPoint(const JointScrew& a, const JointScrew& b, const JointScrew& c, double tolerance,
                 Eigen::Vector3d* meet_B) {
  Eigen::Vector3d ab, bc, ac;
  if (!Intersect(a, b, tolerance, &ab) || !Intersect(b, c, tolerance, &bc) ||
      !Intersect(a, c, tolerance, &ac)) {
    return false;
  }
  if ((ab - bc).norm() > tolerance || (ab - ac).norm() > tolerance) return false;
  *meet_B = MeetingPoint(a, b, c);
  return true;
}

}  // namespace designate::kinematics
