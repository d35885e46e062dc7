#pragma once

// Forward kinematics and the geometric Jacobian of an arm chain's tool point, fast enough for IK
// inner loops. Built once from a RobotModel, a KinematicChain and the tool offset.
//
// Positions: q has one entry per actuated joint of the chain (movable, not a mimic), base to tip,
// named by joint_names(). A mimic joint inside the chain follows its source, which must be in the
// chain too. Frames: B is the chain's base link; the tool frame is X_TipTool in the tip link.
//
// Thread safety: immutable after Create(); const methods may run concurrently.

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/robot_model.h"

namespace designate::kinematics {

using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // rows: v (3), then omega (3), in B.

class ArmKinematics {
 public:
  /// INVALID_ARGUMENT when the chain has no actuated joint, a mimic joint in it follows a joint
  /// outside it, or X_TipTool is not finite.
  static absl::StatusOr<ArmKinematics> Create(const robot_model::RobotModel& model,
                                              const robot_model::KinematicChain& chain,
                                              const Eigen::Isometry3d& X_TipTool);

  int num_joints() const { return static_cast<int>(joint_names_.size()); }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const Eigen::VectorXd& lower() const { return lower_; }  // rad or m; -inf for continuous.
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& velocity_limit() const { return velocity_; }
  bool is_continuous(int i) const { return kinds_[i] == Kind::kContinuous; }
  bool is_prismatic(int i) const { return kinds_[i] == Kind::kPrismatic; }
  const Eigen::Isometry3d& X_TipTool() const { return X_TipTool_; }
  /// True when a mimic joint inside the chain follows one of the actuated joints.
  bool has_mimic_joints() const { return has_mimic_joints_; }

  /// X_BTool at q.
  Eigen::Isometry3d CalcToolPose(const Eigen::VectorXd& q) const;
  /// X_BTool and the Jacobian J with [v_BTool; omega_B] = J * qdot.
  void CalcToolPoseAndJacobian(const Eigen::VectorXd& q, Eigen::Isometry3d* X_BTool,
                               Jacobian* J) const;

  /// Uniform within the position limits; continuous joints in [-pi, pi).
  Eigen::VectorXd RandomPositions(std::mt19937& rng) const;

  /// True when q is within the position limits (to `tolerance`).
  bool WithinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  /// The SPEC's joint distance s(q) = sqrt(sum f_j^2), with f the shortest angular displacement
  /// for continuous joints and the plain difference for limited revolute and prismatic joints.
  double Distance(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to) const;

  /// The same configuration (each revolute angle moved by whole turns, staying within limits)
  /// that is nearest to q_reference under Distance().
  Eigen::VectorXd NearestEquivalent(const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& q_reference) const;

  /// True when q_a and q_b put every link in the same place: equal up to whole turns of revolute
  /// joints, to `tolerance` (rad or m).
  bool SameConfiguration(const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                         double tolerance) const;

 private:
  enum class Kind { kRevolute, kContinuous, kPrismatic };
  struct Element {
    Eigen::Isometry3d X_PJ;
    robot_model::JointType type;
    Eigen::Vector3d axis_J;
    int q_index = -1;  // -1: fixed.
    double multiplier = 1.0;
    double offset = 0.0;
    // Found at Create, for a faster FK: the joint axis as +-x, y or z (most URDFs' axes), where a
    // turn is two columns' blend instead of a rotation matrix's product; and whether X_PJ turns.
    int principal_axis = -1;
    double axis_sign = 1.0;
    bool origin_rotates = true;
  };

  ArmKinematics() = default;
  template <bool kWithJacobian>
  void Evaluate(const Eigen::VectorXd& q, Eigen::Isometry3d* X_BTool, Jacobian* J) const;

  std::vector<Element> elements_;
  std::vector<std::string> joint_names_;
  std::vector<Kind> kinds_;
  Eigen::VectorXd lower_, upper_, velocity_;
  Eigen::Isometry3d X_TipTool_ = Eigen::Isometry3d::Identity();
  bool has_mimic_joints_ = false;
};

}  // namespace designate::kinematics
