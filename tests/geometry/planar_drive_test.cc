// Properties of the planar base's drive (turn, straight, turn) over random start and goal poses:
// it starts and ends where it says, at rest, never exceeds its limits, and its displacement
// helpers agree with its end pose.

#include "libs/geometry/planar_drive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace designate::geometry {
namespace {

double WrapAngle(double a) { return std::remainder(a, 2 * M_PI); }

TEST(PlanarDriveTest, EveryDriveEndsAtItsGoalAtRestWithinItsLimits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  const BaseLimits limits;
  for (int i = 0; i < 300; ++i) {
    const Pose2d start{u(rng), u(rng), u(rng)}, goal{u(rng), u(rng), u(rng)};
    const PlanarDrive drive(start, goal, limits);
    ASSERT_GE(drive.duration_s(), 0.0);
    const DriveSample first = drive.At(0), last = drive.At(drive.duration_s());
    EXPECT_NEAR(first.pose.x, start.x, 1e-9);
    EXPECT_NEAR(first.pose.y, start.y, 1e-9);
    EXPECT_NEAR(last.pose.x, goal.x, 1e-6);
    EXPECT_NEAR(last.pose.y, goal.y, 1e-6);
    EXPECT_NEAR(WrapAngle(last.pose.yaw - goal.yaw), 0.0, 1e-6);
    EXPECT_NEAR(last.forward_mps, 0.0, 1e-9);
    EXPECT_NEAR(last.yaw_rate_rps, 0.0, 1e-9);
    EXPECT_NEAR(drive.distance_m(), std::hypot(goal.x - start.x, goal.y - start.y), 1e-9);
    for (double t = 0; t <= drive.duration_s(); t += drive.duration_s() / 50 + 1e-3) {
      const DriveSample s = drive.At(t);
      EXPECT_LE(std::abs(s.forward_mps), limits.max_speed_mps + 1e-9);
      EXPECT_LE(std::abs(s.yaw_rate_rps), limits.max_yaw_rate_rps + 1e-9);
    }
    // Past the end it stays at the goal.
    EXPECT_NEAR(drive.At(drive.duration_s() + 5).pose.x, goal.x, 1e-6);
  }
}

TEST(PlanarDriveTest, DisplacementInBaseAndToOdomAgree) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 500; ++i) {
    const Pose2d from{u(rng), u(rng), u(rng)}, to{u(rng), u(rng), u(rng)};
    const Eigen::Vector3d d = DisplacementInBase(from, to);
    const Eigen::Vector2d p_O = ToOdom(from, d.head<2>());
    EXPECT_NEAR(p_O.x(), to.x, 1e-9);
    EXPECT_NEAR(p_O.y(), to.y, 1e-9);
    EXPECT_NEAR(WrapAngle(from.yaw + d.z() - to.yaw), 0.0, 1e-9);
    EXPECT_GT(d.z(), -M_PI - 1e-12);
    EXPECT_LE(d.z(), M_PI + 1e-12);
  }
}

}  // namespace
}  // namespace designate::geometry
