#include "libs/kinematics/closed_form_ik.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "libs/geometry/rigid_transform.h"
#include "libs/kinematics/ik_solver.h"
#include "libs/robot_model/urdf_parser.h"
#include "tests/kinematics/robots.h"
#include "tests/kinematics/serial_urdf.h"

namespace designate::kinematics {
namespace {

using ::testing::HasSubstr;
using testing::SerialJoint;
using V = Eigen::Vector3d;

struct SyntheticArm {
  std::string name;
  std::vector<SerialJoint> joints;
  std::string structure;  // expected in the description.
};

// One arm per structure, with offsets that keep every other structure from fitting.
std::vector<SyntheticArm> SyntheticArms() {
  const V x = V::UnitX(), y = V::UnitY(), z = V::UnitZ();
  const V tilt_a = V(0.5, 0, 0.866).normalized(), tilt_b = V(-0.5, 0, 0.866).normalized();
  return {
      {"puma_like",  // skew shoulder, 2 and 3 parallel, spherical wrist.
       {{V(0, 0, 0.5), z},
        {V(0.15, 0, 0), y},
        {V(0.4, 0, 0), y},
        {V(0.3, 0.05, 0), x},
        {V(0, 0, 0), y},
        {V(0, 0, 0), z}},
       "spherical wrist (joints 4, 5, 6 meet)"},
      {"ur_like",
       {{V(0, 0, 0.1), z},
        {V(0, 0.13, 0), y},
        {V(-0.42, 0, 0), y},
        {V(-0.39, 0, 0), y},
        {V(0, 0.1, 0), z},
        {V(0, 0, -0.09), y}},
       "three parallel axes (joints 2, 3, 4)"},
      {"offset_wrist",  // Jaco-like: 4 meets 5, 5 meets 6, at 60 degrees, no common point.
       {{V(0, 0, 0.15), z},
        {V(0, 0, 0.12), y},
        {V(0.41, 0, 0), y},
        {V(0.2, 0, 0.01), x},
        {V(0.08, 0, 0), tilt_a},
        {0.08 * tilt_a, tilt_b}},
       "1D search over joint 6"},
      {"spherical_shoulder",  // 1-3 meet; the reversed chain has the spherical wrist.
       {{V(0, 0, 0.3), z},
        {V(0, 0, 0), y},
        {V(0, 0, 0), x},
        {V(0.4, 0, 0), y},
        {V(0.3, 0, 0), y},
        {V(0.1, 0, 0.05), z}},
       "spherical wrist (joints 1, 2, 3 meet)"},
      {"srs_seven",  // shoulder 1-3 and wrist 5-7 spherical, as an iiwa.
       {{V(0, 0, 0.3), z},
        {V(0, 0, 0), y},
        {V(0, 0, 0), z},
        {V(0, 0, 0.4), y},
        {V(0, 0, 0.4), z},
        {V(0, 0, 0), y},
        {V(0, 0, 0), z}},
       "held"},
  };
}

ArmKinematics LoadSynthetic(const std::vector<SerialJoint>& joints) {
  robot_model::RobotModel model = *robot_model::ParseUrdf(testing::SerialUrdf(joints));
  return *ArmKinematics::Create(model, *robot_model::GetChain(model, "link0", "tool"),
                                Eigen::Isometry3d::Identity());
}

/// Every configuration's pose gives back that configuration among the closed form's candidates,
/// and every candidate reaches the pose.
void ExpectGivesBackConfigurations(const ArmKinematics& arm, const ClosedFormIk& ik,
                                   double candidate_tolerance_m, const std::string& name) {
  std::mt19937 rng(7);
  int missed = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::VectorXd q = arm.RandomPositions(rng);
    const Eigen::Isometry3d X = arm.CalcToolPose(q);
    std::vector<Eigen::VectorXd> candidates;
    ik.Solve(X, ik.locked_joint() >= 0 ? q[ik.locked_joint()] : 0.0, &candidates);
    bool found = false;
    for (const Eigen::VectorXd& c : candidates) {
      found |= arm.SameConfiguration(c, q, 1e-6);
      const Eigen::Isometry3d X_c = arm.CalcToolPose(c);
      EXPECT_LT((X_c.translation() - X.translation()).norm(), candidate_tolerance_m) << name;
      EXPECT_LT(geometry::RotationDistance(X_c.linear(), X.linear()), candidate_tolerance_m)
          << name;
    }
    missed += !found;
  }
  EXPECT_EQ(missed, 0) << name;
}

TEST(ClosedFormIkTest, EverySyntheticStructureIsFoundAndGivesBackItsConfigurations) {
  for (const SyntheticArm& synthetic : SyntheticArms()) {
    const ArmKinematics arm = LoadSynthetic(synthetic.joints);
    absl::StatusOr<ClosedFormIk> ik = ClosedFormIk::Create(arm);
    ASSERT_TRUE(ik.ok()) << synthetic.name << ": " << ik.status();
    EXPECT_THAT(ik->description(), HasSubstr(synthetic.structure)) << synthetic.name;
    ExpectGivesBackConfigurations(arm, *ik, 1e-7, synthetic.name);
  }
}

TEST(ClosedFormIkTest, SharedRobotsHaveTheirClosedForms) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const std::vector<std::string> expected = {"three parallel axes", "1D search", "held", "held"};
  const std::vector<testing::ArmCase> arms = testing::SharedArms();
  for (size_t i = 0; i < arms.size(); ++i) {
    const testing::LoadedArm loaded = testing::LoadArm(arms[i]);
    absl::StatusOr<ClosedFormIk> ik = ClosedFormIk::Create(loaded.arm);
    ASSERT_TRUE(ik.ok()) << arms[i].urdf << ": " << ik.status();
    EXPECT_THAT(ik->description(), HasSubstr(expected[i])) << arms[i].urdf;
    ExpectGivesBackConfigurations(loaded.arm, *ik, 1e-7, arms[i].urdf);
  }
}

TEST(ClosedFormIkTest, ArmsWithoutAStructureSayWhy) {
  // Axes in general directions: no pair parallel or meeting.
  const std::vector<SerialJoint> general = {{V(0, 0, 0.3), V(0, 0, 1)},
                                            {V(0.1, 0.05, 0), V(0.3, 1, 0).normalized()},
                                            {V(0.3, 0.02, 0.04), V(0.2, 1, 0.1).normalized()},
                                            {V(0.2, 0.03, 0.01), V(1, 0.1, 0.2).normalized()},
                                            {V(0.1, 0.02, 0.03), V(0.1, 1, 0.3).normalized()},
                                            {V(0.05, 0.01, 0.02), V(0.2, 0.1, 1).normalized()}};
  absl::StatusOr<ClosedFormIk> none = ClosedFormIk::Create(LoadSynthetic(general));
  EXPECT_EQ(none.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(none.status().message()), HasSubstr("no closed-form structure"));

  std::vector<SerialJoint> prismatic = SyntheticArms()[0].joints;
  prismatic[2].prismatic = true;
  prismatic[2].lower = 0;
  prismatic[2].upper = 0.3;
  absl::StatusOr<ClosedFormIk> slider = ClosedFormIk::Create(LoadSynthetic(prismatic));
  EXPECT_EQ(slider.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(slider.status().message()), HasSubstr("'joint3' is prismatic"));

  std::vector<SerialJoint> five = SyntheticArms()[0].joints;
  five.pop_back();
  EXPECT_THAT(std::string(ClosedFormIk::Create(LoadSynthetic(five)).status().message()),
              HasSubstr("six or seven joints, not 5"));
}

TEST(ClosedFormIkTest, SolverFindsEveryNumericalSolutionAndNoOther) {
  // On the six-joint arms, the closed form's solution set must contain every solution the
  // numerical enumeration finds (it is exhaustive), and each of its own solutions is exact.
  for (const SyntheticArm& synthetic : SyntheticArms()) {
    const ArmKinematics arm = LoadSynthetic(synthetic.joints);
    if (arm.num_joints() != 6) continue;
    const IkSolver solver(arm);
    ASSERT_NE(solver.closed_form(), nullptr) << synthetic.name;
    std::mt19937 rng(11);
    for (int target = 0; target < 20; ++target) {
      IkRequest request;
      request.X_BTool = arm.CalcToolPose(arm.RandomPositions(rng));
      request.q_current = arm.RandomPositions(rng);
      IkOptions closed, numeric;
      closed.mode = numeric.mode = IkMode::kPose6D;
      numeric.use_closed_form = false;
      absl::StatusOr<IkResult> by_closed_form = solver.Solve(request, closed);
      absl::StatusOr<IkResult> by_numbers = solver.Solve(request, numeric);
      ASSERT_TRUE(by_closed_form.ok()) << synthetic.name << ": " << by_closed_form.status();
      ASSERT_TRUE(by_numbers.ok()) << synthetic.name << ": " << by_numbers.status();
      EXPECT_TRUE(by_closed_form->closed_form);
      for (const IkSolution& numerical : by_numbers->solutions) {
        const bool found = std::any_of(
            by_closed_form->solutions.begin(), by_closed_form->solutions.end(),
            [&](const IkSolution& s) { return arm.SameConfiguration(s.q, numerical.q, 1e-4); });
        EXPECT_TRUE(found) << synthetic.name << " target " << target;
      }
      for (const IkSolution& s : by_closed_form->solutions) {
        const Eigen::Isometry3d X = arm.CalcToolPose(s.q);
        EXPECT_LT((X.translation() - request.X_BTool.translation()).norm(), 1e-6);
        EXPECT_TRUE(arm.WithinLimits(s.q));
      }
    }
  }
}

TEST(ClosedFormIkTest, OutOfReachIsAnsweredByTheGeometry) {
  const IkSolver solver(LoadSynthetic(SyntheticArms()[1].joints));  // ur_like: exhaustive.
  ASSERT_NE(solver.closed_form(), nullptr);
  EXPECT_TRUE(solver.closed_form()->exhaustive());
  IkRequest request;
  request.X_BTool.translation() = V(3, 0, 0);  // the arm reaches about 1 m.
  request.q_current = Eigen::VectorXd::Zero(6);
  absl::StatusOr<IkResult> result = solver.Solve(request);
  EXPECT_EQ(result.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(result.status().message()),
              HasSubstr("the arm's geometry cannot reach the target"));
}

}  // namespace
}  // namespace designate::kinematics

namespace designate::kinematics {
namespace {

TEST(ClosedFormIkTest, FiveDWithAnUnreachablePitchSaysSo) {
  // With the tool's X axis vertical, every turn about it keeps Z level: pitch 0 only.
  const IkSolver solver(LoadSynthetic(SyntheticArms()[1].joints));
  std::mt19937 rng(3);
  IkRequest request;
  request.X_BTool = solver.arm().CalcToolPose(solver.arm().RandomPositions(rng));
  Eigen::Matrix3d R;
  R.col(0) = -V::UnitZ();
  R.col(1) = V::UnitY();
  R.col(2) = V::UnitX();
  request.X_BTool.linear() = R;
  request.desired_pitch_rad = 0.8;
  request.q_current = Eigen::VectorXd::Zero(6);
  IkOptions options;
  options.mode = IkMode::kPositionDirection5D;
  absl::StatusOr<IkResult> result = solver.Solve(request, options);
  EXPECT_EQ(result.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(result.status().message()),
              HasSubstr("no tool orientation with the target's X axis has the desired pitch"));
}

}  // namespace
}  // namespace designate::kinematics
