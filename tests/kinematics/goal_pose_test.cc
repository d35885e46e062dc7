// Hand-worked goal poses for both pitch methods (SPEC "Goal pose").
#include "libs/kinematics/goal_pose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace designate::kinematics {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;
const double kHalfRoot2 = std::sqrt(0.5);

void ExpectFrame(const Eigen::Isometry3d& X, const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                 const Eigen::Vector3d& z, const Eigen::Vector3d& p) {
  EXPECT_TRUE(X.linear().col(0).isApprox(x, 1e-12)) << X.linear().col(0).transpose();
  EXPECT_TRUE(X.linear().col(1).isApprox(y, 1e-12)) << X.linear().col(1).transpose();
  EXPECT_TRUE(X.linear().col(2).isApprox(z, 1e-12)) << X.linear().col(2).transpose();
  EXPECT_TRUE(X.translation().isApprox(p, 1e-12)) << X.translation().transpose();
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
}

EndEffectorSpec Method(EndEffectorSpec::PitchMethod method, double value) {
  EndEffectorSpec spec;
  spec.pitch_method = method;
  spec.pitch_value = value;
  return spec;
}

TEST(GoalPoseTest, AimingPointAtBaseHeightPointsStraightOut) {
  // POI 1 m ahead on x; aiming point at the base origin: Z_E = +x, X_E = z x p = +y, Y_E = +z.
  GoalPose goal = *CalcGoalPose({1, 0, 0}, Method(EndEffectorSpec::PitchMethod::kAimingPoint, 0));
  ExpectFrame(goal.X_BTool, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {1 - 0.0508, 0, 0});
  EXPECT_NEAR(goal.pitch_rad, 0, 1e-12);
}

TEST(GoalPoseTest, RaisedAimingPointTipsTheApproachDown) {
  // h = 1 m: Z_E = normalize((1, 0, -1)), 45 deg down; Y_E = Z_E x X_E = (1, 0, 1)/sqrt 2.
  GoalPose goal = *CalcGoalPose({1, 0, 0}, Method(EndEffectorSpec::PitchMethod::kAimingPoint, 1.0));
  const Eigen::Vector3d z(kHalfRoot2, 0, -kHalfRoot2);
  ExpectFrame(goal.X_BTool, {0, 1, 0}, {kHalfRoot2, 0, kHalfRoot2}, z,
              Eigen::Vector3d(1, 0, 0) - 0.0508 * z);
  EXPECT_NEAR(goal.pitch_rad, kPi / 4, 1e-12);
}

TEST(GoalPoseTest, FixedPitchZeroIsHorizontalTowardsThePoi) {
  // POI at (0, 2, 0.5): horizontal direction +y; X_E = z x p = (-2, 0, 0) -> -x; Y_E = +z.
  GoalPoseOptions options;
  options.standoff_m = 0.1;
  options.vertical_offset_m = 0.05;
  GoalPose goal =
      *CalcGoalPose({0, 2, 0.5}, Method(EndEffectorSpec::PitchMethod::kFixedPitch, 0), options);
  ExpectFrame(goal.X_BTool, {-1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 2 - 0.1, 0.5 + 0.05});
  EXPECT_NEAR(goal.pitch_rad, 0, 1e-12);
}

TEST(GoalPoseTest, FixedPitchOffsetRotatesAboutX) {
  // A rake at 45 deg: Z_E = Ry(45 deg) * x = (1, 0, -1)/sqrt 2, whatever the POI's height.
  GoalPose goal =
      *CalcGoalPose({1, 0, 0.2}, Method(EndEffectorSpec::PitchMethod::kFixedPitch, kPi / 4));
  const Eigen::Vector3d z(kHalfRoot2, 0, -kHalfRoot2);
  ExpectFrame(goal.X_BTool, {0, 1, 0}, {kHalfRoot2, 0, kHalfRoot2}, z,
              Eigen::Vector3d(1, 0, 0.2) - 0.0508 * z);
  EXPECT_NEAR(goal.pitch_rad, kPi / 4, 1e-12);
}

TEST(GoalPoseTest, ToolOffsetMovesTheTipBack) {
  EndEffectorSpec spec = Method(EndEffectorSpec::PitchMethod::kAimingPoint, 0);
  spec.X_TipTool.translation() = Eigen::Vector3d(0, 0, 0.12);  // tool point 12 cm along tip z.
  GoalPose goal = *CalcGoalPose({1, 0, 0}, spec);
  EXPECT_TRUE(goal.X_BTip.translation().isApprox(Eigen::Vector3d(1 - 0.0508 - 0.12, 0, 0), 1e-12));
  EXPECT_TRUE((goal.X_BTip * spec.X_TipTool).isApprox(goal.X_BTool, 1e-12));
}

TEST(GoalPoseTest, BadInputIsInvalidArgument) {
  const EndEffectorSpec spec;
  absl::StatusOr<GoalPose> on_axis = CalcGoalPose({0, 0, 0.7}, spec);
  EXPECT_EQ(on_axis.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(on_axis.status().message()), HasSubstr("base Z axis"));
  EXPECT_EQ(CalcGoalPose({NAN, 0, 0}, spec).status().code(), absl::StatusCode::kInvalidArgument);
  GoalPoseOptions negative;
  negative.standoff_m = -0.1;
  EXPECT_THAT(std::string(CalcGoalPose({1, 0, 0}, spec, negative).status().message()),
              HasSubstr("standoff_m"));
  EndEffectorSpec bad = spec;
  bad.pitch_method = static_cast<EndEffectorSpec::PitchMethod>(3);
  EXPECT_THAT(std::string(CalcGoalPose({1, 0, 0}, bad).status().message()), HasSubstr("1 or 2"));
}

}  // namespace
}  // namespace designate::kinematics
