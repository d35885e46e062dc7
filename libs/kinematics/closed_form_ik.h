#pragma once

// Closed-form inverse kinematics for the arms that have one, found when the arm is loaded, with
// no code generation (SPEC "Inverse kinematics"; docs/kinematics.md "Closed-form IK"). The arm's
// joint axes are read at a generic configuration as screws and classified (closed_form_families.h):
// a spherical wrist, three parallel axes as in the UR family, or two meeting wrist axes solved
// by a 1D search over the last joint. A seven-joint arm is solved with one joint held at given
// values, choosing the joint whose remaining six have such a structure whatever its value.
//
// Before a structure is trusted, Create() checks it on random configurations within the limits:
// the closed form must give back each one. An arm that fails keeps the numerical solver alone.
//
// Thread safety: immutable after Create(); Solve() is const.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/kinematics/arm_kinematics.h"
#include "libs/kinematics/closed_form_families.h"
#include "libs/kinematics/screw_chain.h"

namespace designate::kinematics {

class ClosedFormIk {
 public:
  /// NOT_FOUND, saying why, when the arm has no closed form here: a prismatic or mimic joint,
  /// other than six or seven joints, no known structure, or a structure that failed the check.
  static absl::StatusOr<ClosedFormIk> Create(const ArmKinematics& arm);

  /// "UR-type: three parallel axes (joints 2-4) ..." for logs and LoadRobot replies.
  const std::string& description() const { return description_; }
  /// The held joint of a seven-joint arm (ArmKinematics order), or -1.
  int locked_joint() const { return locked_joint_; }
  /// True when Solve() gives every solution (a six-joint closed form without a search): no
  /// solution from it means none exists.
  bool exhaustive() const { return locked_joint_ < 0 && !structure_.searches(); }

  /// Appends to *out every joint vector (ArmKinematics order, limits not applied, not polished)
  /// that the structure yields for X_BTool; a held joint is at `locked_value`.
  void Solve(const Eigen::Isometry3d& X_BTool, double locked_value,
             std::vector<Eigen::VectorXd>* out) const;

 private:
  ClosedFormIk() = default;
  ScrewChain LockedChain(double locked_value) const;

  Eigen::VectorXd q_home_;  // where the screws are taken.
  ScrewChain screws_;       // every actuated joint at q_home_.
  int locked_joint_ = -1;
  closed_form::Structure structure_;
  std::string description_;
};

}  // namespace designate::kinematics
