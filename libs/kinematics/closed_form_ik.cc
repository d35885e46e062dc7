#include "libs/kinematics/closed_form_ik.h"

#include <algorithm>
#include <optional>
#include <random>

#include "absl/strings/str_cat.h"

namespace designate::kinematics {
namespace {

constexpr double kStructureTolerance = 1e-6;  // rad and m: URDF rounding, not design offsets.
constexpr int kCheckConfigurations = 32;
constexpr double kCheckTolerance = 1e-5;  // rad, per joint.

bool SameStructure(const closed_form::Structure& a, const closed_form::Structure& b) {
  return a.family == b.family && a.positioning == b.positioning && a.reversed == b.reversed;
}

}  // namespace

ScrewChain ClosedFormIk::LockedChain(double locked_value) const {
  if (locked_joint_ < 0) return screws_;
  // Holding joint k at v moves every later axis, and the home tool pose, by exp(xi_k dv).
  const Eigen::Isometry3d E =
      screws_.joints[locked_joint_].Motion(locked_value - q_home_[locked_joint_]);
  ScrewChain chain;
  for (int j = 0; j < static_cast<int>(screws_.joints.size()); ++j) {
    const JointScrew& s = screws_.joints[j];
    if (j < locked_joint_) chain.joints.push_back(s);
    if (j > locked_joint_) chain.joints.push_back({E.linear() * s.h, E * s.p});
  }
  chain.X_BTool_home = E * screws_.X_BTool_home;
  return chain;
}

void ClosedFormIk::Solve(const Eigen::Isometry3d& X_BTool, double locked_value,
                         std::vector<Eigen::VectorXd>* out) const {
  const ScrewChain chain = LockedChain(locked_value);
  std::vector<closed_form::Joints6> raw;
  closed_form::Solve(structure_, chain, X_BTool * chain.X_BTool_home.inverse(), &raw);
  const int n = static_cast<int>(screws_.joints.size());
  for (const closed_form::Joints6& dq : raw) {
    Eigen::VectorXd q(n);
    for (int i = 0, j = 0; i < n; ++i) {
      q[i] = i == locked_joint_ ? locked_value : q_home_[i] + dq[j++];
    }
    out->push_back(std::move(q));
  }
}

absl::StatusOr<ClosedFormIk> ClosedFormIk::Create(const ArmKinematics& arm) {
  const int n = arm.num_joints();
  if (n != 6 && n != 7) {
    return absl::NotFoundError(absl::StrCat("closed forms are for six or seven joints, not ", n));
  }
  for (int i = 0; i < n; ++i) {
    if (arm.is_prismatic(i)) {
      return absl::NotFoundError(
          absl::StrCat("joint '", arm.joint_names()[i], "' is prismatic: no closed form here"));
    }
  }
  if (arm.has_mimic_joints()) {
    return absl::NotFoundError("a mimic joint couples the arm's joints: no closed form here");
  }
  // The screws are taken at a random configuration, not at zero: URDFs often put the arm
  // straight at zero, where axes line up by accident (an iiwa's 1, 3, 5 and 7 are one line) and
  // a structure found there would not hold elsewhere. A second configuration confirms it.
  std::mt19937 rng(20261217);
  ClosedFormIk ik, elsewhere;
  ik.q_home_ = arm.RandomPositions(rng);
  elsewhere.q_home_ = arm.RandomPositions(rng);
  ik.screws_ = CalcScrewChain(arm, ik.q_home_);
  elsewhere.screws_ = CalcScrewChain(arm, elsewhere.q_home_);
  // The configurations the check must give back, the same for every candidate structure.
  std::vector<Eigen::VectorXd> checks;
  for (int i = 0; i < kCheckConfigurations; ++i) checks.push_back(arm.RandomPositions(rng));

  std::optional<ClosedFormIk> with_search;
  std::string rejected;
  const std::vector<int> locks =
      n == 6 ? std::vector<int>{-1} : std::vector<int>{2, 6, 5, 4, 3, 1, 0};
  for (int k : locks) {
    ik.locked_joint_ = elsewhere.locked_joint_ = k;
    const std::optional<closed_form::Structure> structure = closed_form::Classify(
        ik.LockedChain(ik.q_home_[std::max(k, 0)]).joints, kStructureTolerance);
    const std::optional<closed_form::Structure> confirmed = closed_form::Classify(
        elsewhere.LockedChain(elsewhere.q_home_[std::max(k, 0)]).joints, kStructureTolerance);
    if (!structure || !confirmed || !SameStructure(*structure, *confirmed)) continue;
    ik.structure_ = *structure;
    std::array<int, 6> numbers{};
    for (int i = 0, j = 0; i < n; ++i) {
      if (i != k) numbers[j++] = i + 1;
    }
    ik.description_ = absl::StrCat(
        k >= 0 ? absl::StrCat("joint ", k + 1, " (", arm.joint_names()[k], ") held; ") : "",
        ik.structure_.Describe(numbers));
    int missed = 0;
    for (const Eigen::VectorXd& q : checks) {
      std::vector<Eigen::VectorXd> solutions;
      ik.Solve(arm.CalcToolPose(q), k >= 0 ? q[k] : 0.0, &solutions);
      bool found = false;
      for (const Eigen::VectorXd& s : solutions)
        found |= arm.SameConfiguration(s, q, kCheckTolerance);
      missed += !found;
    }
    if (missed > 0) {
      absl::StrAppend(&rejected, "; ", ik.description_, " missed ", missed, " of ",
                      kCheckConfigurations, " check configurations");
      continue;
    }
    if (!ik.structure_.searches()) return ik;
    if (!with_search) with_search = ik;
  }
  if (with_search) return *std::move(with_search);
  return absl::NotFoundError(
      absl::StrCat("no closed-form structure fits the arm's joint axes", rejected));
}

}  // namespace designate::kinematics
