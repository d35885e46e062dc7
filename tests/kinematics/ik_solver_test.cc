#include "libs/kinematics/ik_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "libs/geometry/angles.h"
#include "libs/geometry/rigid_transform.h"
#include "libs/kinematics/goal_pose.h"
#include "tests/kinematics/robots.h"

namespace designate::kinematics {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;
constexpr int kTargetsPerRobot = 200;

/// Checks every solution the way the issue states it: FK(q) equals the target to 1e-5 m and
/// 1e-4 rad (6D), or position and X axis plus the pitch bound (5D); within limits; ordered.
void ExpectValidSolutions(const ArmKinematics& arm, const IkRequest& request,
                          const IkResult& result, const IkOptions& options) {
  ASSERT_FALSE(result.solutions.empty());
  double previous = 0;
  for (const IkSolution& solution : result.solutions) {
    const Eigen::Isometry3d X = arm.CalcToolPose(solution.q);
    EXPECT_LT((X.translation() - request.X_BTool.translation()).norm(), 1e-5);
    if (result.mode_used == IkMode::kPose6D) {
      EXPECT_LT(geometry::RotationDistance(X.linear(), request.X_BTool.linear()), 1e-4);
    } else {
      const Eigen::Vector3d x = X.linear().col(0), x_target = request.X_BTool.linear().col(0);
      EXPECT_LT(std::atan2(x.cross(x_target).norm(), x.dot(x_target)), 1e-4);
      EXPECT_LE(std::abs(geometry::WrapToPi(PitchOf(X.linear()) - request.desired_pitch_rad)),
                options.pitch_tolerance_rad + 1e-9);
    }
    EXPECT_TRUE(arm.WithinLimits(solution.q));
    EXPECT_NEAR(solution.distance, arm.Distance(request.q_current, solution.q), 1e-12);
    EXPECT_GE(solution.distance, previous);
    previous = solution.distance;
  }
}

class IkReachableTest : public ::testing::TestWithParam<testing::ArmCase> {};

TEST_P(IkReachableTest, SolvesRandomReachablePosesAndEverySolutionIsExact) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm loaded = testing::LoadArm(GetParam());
  const IkSolver solver(loaded.arm);
  std::mt19937 rng(2026);
  int solved = 0;
  for (int target = 0; target < kTargetsPerRobot; ++target) {
    IkRequest request;
    request.X_BTool = loaded.arm.CalcToolPose(testing::RandomArmPositions(loaded.arm, rng));
    request.q_current = testing::RandomArmPositions(loaded.arm, rng);
    IkOptions options;
    options.mode = IkMode::kPose6D;
    options.seed = target + 1;
    absl::StatusOr<IkResult> result = solver.Solve(request, options);
    if (!result.ok()) continue;
    ++solved;
    ExpectValidSolutions(loaded.arm, request, *result, options);
  }
  // 99.5% of 200: at most one miss.
  EXPECT_GE(solved, 199) << GetParam().urdf;
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, IkReachableTest, ::testing::ValuesIn(testing::SharedArms()),
                         [](const auto& param_info) {
                           std::string name =
                               param_info.param.urdf.substr(0, param_info.param.urdf.find('.'));
                           for (char& c : name) c = std::isalnum(c) ? c : '_';
                           return name;
                         });

TEST(IkSolverTest, Ur5GenericTargetsYieldItsEightAnalyticalSolutions) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  // Generic targets: the elbow neither stretched nor folded and the wrist away from its
  // singularity. Even so, some such poses have only 4 or 6 real solutions (one wrist branch
  // leaves the shoulder-elbow triangle out of reach), so each target's solution count is taken
  // from an exhaustive search (1500 restarts, none of them allowed to stall) and the default
  // enumeration must match it; "generic" in the sense means the exhaustive count is 8.
  const testing::LoadedArm ur5 = testing::LoadArm(testing::SharedArms()[0]);
  const IkSolver solver(ur5.arm);
  std::mt19937 rng(8);
  auto signed_uniform = [&](double lo, double hi) {
    const double magnitude = std::uniform_real_distribution<double>(lo, hi)(rng);
    return rng() % 2 ? magnitude : -magnitude;
  };
  int eight_exhaustive = 0, eight_default = 0;
  for (int target = 0; target < 100; ++target) {
    Eigen::VectorXd q = testing::RandomArmPositions(ur5.arm, rng);
    q[2] = signed_uniform(0.6, 2.4);  // elbow
    q[4] = signed_uniform(0.4, 2.7);  // wrist 2
    IkRequest request;
    request.X_BTool = ur5.arm.CalcToolPose(q);
    request.q_current = Eigen::VectorXd::Zero(6);
    IkOptions options;
    options.mode = IkMode::kPose6D;
    options.seed = target + 1;
    absl::StatusOr<IkResult> result = solver.Solve(request, options);
    ASSERT_TRUE(result.ok()) << result.status();
    IkOptions exhaustive = options;
    exhaustive.max_restarts = exhaustive.stall_restarts = 1500;
    absl::StatusOr<IkResult> reference = solver.Solve(request, exhaustive);
    ASSERT_TRUE(reference.ok()) << reference.status();
    EXPECT_LE(reference->solutions.size(), 8u);  // never more than the closed form has.
    if (reference->solutions.size() == 8) {
      ++eight_exhaustive;
      eight_default += result->solutions.size() == 8;
    }
  }
  EXPECT_GE(eight_exhaustive, 70);  // most generic targets do have 8.
  EXPECT_GE(eight_default, 0.95 * eight_exhaustive) << eight_default << " of " << eight_exhaustive;
}

TEST(IkSolverTest, NearestSolutionWrapsTheContinuousJoint) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm jaco = testing::LoadArm(testing::SharedArms()[1]);
  const IkSolver solver(jaco.arm);
  Eigen::VectorXd q_goal(6);
  q_goal << -3.1, 2.5, 1.5, 0.3, 1.0, 0.2;  // joint 1 (continuous) just past -pi from +3.1.
  IkRequest request;
  request.X_BTool = jaco.arm.CalcToolPose(q_goal);
  request.q_current = q_goal;
  request.q_current[0] = 3.1;
  absl::StatusOr<IkResult> result = solver.Solve(request);
  ASSERT_TRUE(result.ok()) << result.status();
  const IkSolution& nearest = result->solutions.front();
  // The same configuration as q_goal, with joint 1 reached the short way (3.1 -> 3.18).
  EXPECT_TRUE(jaco.arm.SameConfiguration(nearest.q, q_goal, 1e-4));
  EXPECT_NEAR(nearest.q[0], -3.1 + 2 * kPi, 1e-4);
  EXPECT_NEAR(nearest.distance, 2 * kPi - 6.2, 1e-4);
}

TEST(IkSolverTest, NearestSolutionDoesNotWrapALimitedJoint) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm ur5 = testing::LoadArm(testing::SharedArms()[0]);
  const IkSolver solver(ur5.arm);
  Eigen::VectorXd q_goal(6);
  q_goal << 0.4, -1.2, 2.9, -1.0, 1.3, 0.5;  // elbow (limits +-pi) near +pi.
  IkRequest request;
  request.X_BTool = ur5.arm.CalcToolPose(q_goal);
  request.q_current = q_goal;
  request.q_current[2] = -2.9;  // 0.48 rad the short way round, but the elbow cannot take it.
  absl::StatusOr<IkResult> result = solver.Solve(request);
  ASSERT_TRUE(result.ok()) << result.status();
  for (const IkSolution& solution : result->solutions)
    EXPECT_LE(std::abs(solution.q[2]), kPi + 1e-9);
  const IkSolution& nearest = result->solutions.front();
  if (ur5.arm.SameConfiguration(nearest.q, q_goal, 1e-4)) {
    EXPECT_NEAR(nearest.q[2], 2.9, 1e-4);
    EXPECT_NEAR(nearest.distance, 5.8, 1e-3);  // the long way: what a limited joint must do.
  }
  for (const IkSolution& solution : result->solutions) {
    EXPECT_GE(solution.distance, nearest.distance);
  }
}

/// A 5-DoF arm (the UR5 with its last wrist joint fixed): most orientations are out of reach, so
/// AUTO must fall back to 5D.
std::string FiveDofUr5() {
  std::string urdf = testing::ReadFile(testing::SharedRobot("ur5.urdf"));
  const std::string from = "<joint name=\"wrist_3_joint\" type=\"revolute\">";
  const size_t at = urdf.find(from);
  EXPECT_NE(at, std::string::npos);
  urdf.replace(at, from.size(), "<joint name=\"wrist_3_joint\" type=\"fixed\">");
  return urdf;
}

TEST(IkSolverTest, AutoFallsBackTo5DWithinThePitchTolerance) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  robot_model::RobotModel model = *robot_model::ParseUrdf(FiveDofUr5());
  const IkSolver solver(*ArmKinematics::Create(
      model, *robot_model::GetChain(model, "base_link", "tool0"), Eigen::Isometry3d::Identity()));
  ASSERT_EQ(solver.arm().num_joints(), 5);
  std::mt19937 rng(55);
  int fell_back = 0;
  for (int target = 0; target < 20; ++target) {
    const Eigen::Isometry3d X_reached =
        solver.arm().CalcToolPose(testing::RandomArmPositions(solver.arm(), rng));
    // Ask for the reached position and X axis, but pitched 5 deg further: 6D is out of reach.
    IkRequest request;
    request.X_BTool = X_reached;
    request.X_BTool.linear() =
        X_reached.linear() * Eigen::AngleAxisd(0.0873, Eigen::Vector3d::UnitX());
    request.desired_pitch_rad = PitchOf(request.X_BTool.linear());
    request.q_current = Eigen::VectorXd::Zero(5);
    IkOptions options;
    options.seed = target + 1;
    options.max_restarts = 100;
    absl::StatusOr<IkResult> result = solver.Solve(request, options);
    if (!result.ok()) continue;
    fell_back += result->mode_used == IkMode::kPositionDirection5D;
    ExpectValidSolutions(solver.arm(), request, *result, options);
  }
  EXPECT_GE(fell_back, 18);
}

TEST(IkSolverTest, FiveDModeCullsByPitch) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  robot_model::RobotModel model = *robot_model::ParseUrdf(FiveDofUr5());
  const IkSolver solver(*ArmKinematics::Create(
      model, *robot_model::GetChain(model, "base_link", "tool0"), Eigen::Isometry3d::Identity()));
  Eigen::VectorXd q(5);
  q << 0.3, -1.0, 1.4, -0.8, 1.1;
  IkRequest request;
  request.X_BTool = solver.arm().CalcToolPose(q);
  request.q_current = q;
  // Demand a pitch 40 deg off what the pose has: only solutions within 10 deg of it may stay.
  request.desired_pitch_rad = PitchOf(request.X_BTool.linear()) + 0.7;
  IkOptions options;
  options.mode = IkMode::kPositionDirection5D;
  absl::StatusOr<IkResult> result = solver.Solve(request, options);
  if (result.ok()) {
    ExpectValidSolutions(solver.arm(), request, *result, options);
  } else {
    EXPECT_EQ(result.status().code(), absl::StatusCode::kOutOfRange);
    EXPECT_THAT(std::string(result.status().message()), HasSubstr("missed the pitch"));
  }
}

TEST(IkSolverTest, RedundantArmsGiveASpreadSample) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm iiwa = testing::LoadArm(testing::SharedArms()[3]);
  const IkSolver solver(iiwa.arm);
  Eigen::VectorXd q(7);
  q << 0.2, 0.5, -0.3, -1.2, 0.4, 0.9, 0.1;
  IkRequest request;
  request.X_BTool = iiwa.arm.CalcToolPose(q);
  request.q_current = q;
  IkOptions options;
  absl::StatusOr<IkResult> result = solver.Solve(request, options);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_GT(result->solutions.size(), 3u);
  for (size_t a = 0; a < result->solutions.size(); ++a) {
    for (size_t b = a + 1; b < result->solutions.size(); ++b) {
      EXPECT_GE(iiwa.arm.Distance(result->solutions[a].q, result->solutions[b].q),
                options.spread_distance);
    }
  }
  EXPECT_LT(result->solutions.front().distance, 1e-3);  // the current joints already solve it.
}

TEST(IkSolverTest, UnreachableIsOutOfRangeWithTheClosestAttempt) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm jaco = testing::LoadArm(testing::SharedArms()[1]);
  const IkSolver solver(jaco.arm);
  IkRequest request;
  request.X_BTool.translation() = Eigen::Vector3d(3, 0, 0);  // the Jaco reaches about 1 m.
  request.q_current = Eigen::VectorXd::Constant(6, 1.0);
  IkOptions options;
  options.max_restarts = 20;
  absl::StatusOr<IkResult> result = solver.Solve(request, options);
  EXPECT_EQ(result.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(std::string(result.status().message()), HasSubstr("closest attempt was"));
}

TEST(IkSolverTest, DeadlineAndBadInput) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm jaco = testing::LoadArm(testing::SharedArms()[1]);
  const IkSolver solver(jaco.arm);
  IkRequest request;
  request.X_BTool.translation() = Eigen::Vector3d(0.3, 0.2, 0.4);
  request.q_current = Eigen::VectorXd::Constant(6, 1.0);
  request.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  EXPECT_EQ(solver.Solve(request).status().code(), absl::StatusCode::kDeadlineExceeded);
  request.deadline = std::chrono::steady_clock::time_point::max();
  request.q_current[2] = NAN;
  EXPECT_EQ(solver.Solve(request).status().code(), absl::StatusCode::kInvalidArgument);
  request.q_current = Eigen::VectorXd::Zero(5);
  EXPECT_EQ(solver.Solve(request).status().code(), absl::StatusCode::kInvalidArgument);
  IkOptions bad;
  bad.pitch_tolerance_rad = 0;
  request.q_current = Eigen::VectorXd::Zero(6);
  EXPECT_THAT(std::string(solver.Solve(request, bad).status().message()),
              HasSubstr("pitch_tolerance"));
}

}  // namespace
}  // namespace designate::kinematics
