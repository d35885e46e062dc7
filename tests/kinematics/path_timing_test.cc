// Blended timing of joint-space polylines (libs/kinematics/path_timing.h), on the planar arm:
// properties over random polylines, and a corner whose blend would cut into the wall.
#include "libs/kinematics/path_timing.h"

#include <gtest/gtest.h>

#include <random>

#include "libs/kinematics/path_planner.h"
#include "libs/robot_model/urdf_parser.h"
#include "tests/kinematics/planar_arm.h"

namespace designate::kinematics {
namespace {

struct Planar {
  robot_model::RobotModel model = *robot_model::ParseUrdf(testing::kPlanarArm);
  robot_model::KinematicChain chain = *robot_model::GetChain(model, "base", "tool");
  ArmKinematics arm = *ArmKinematics::Create(model, chain, Eigen::Isometry3d::Identity());

  std::unique_ptr<CollisionChecker> Checker(const Environment& environment) const {
    absl::StatusOr<std::unique_ptr<CollisionChecker>> checker =
        CollisionChecker::Create(model, chain, arm, model.DefaultPositions(), environment, {});
    EXPECT_TRUE(checker.ok()) << checker.status();
    return *std::move(checker);
  }
};

Eigen::VectorXd Q(double a, double b, double c) { return Eigen::Vector3d(a, b, c); }

// What every timed path must be: it starts and ends at rest on the first and last corner, its
// times increase, each step between points is what constant acceleration from one point's
// velocity to the next gives (so the velocities are the motion's own), within the velocity and
// acceleration limits, and inside the corners' bounding box.
void ExpectAFollowableTrajectory(const ArmKinematics& arm, const std::vector<Eigen::VectorXd>& c,
                                 const TimedPath& path, double a_max) {
  ASSERT_FALSE(path.waypoints.empty());
  ASSERT_EQ(path.times_s.size(), path.waypoints.size());
  ASSERT_EQ(path.velocities.size(), path.waypoints.size());
  EXPECT_TRUE(path.waypoints.front().isApprox(c.front(), 1e-12));
  EXPECT_TRUE(path.waypoints.back().isApprox(c.back(), 1e-9));
  EXPECT_EQ(path.times_s.front(), 0.0);
  EXPECT_LT(path.velocities.front().norm(), 1e-12);
  EXPECT_LT(path.velocities.back().norm(), 1e-9);
  Eigen::VectorXd lower = c.front(), upper = c.front();
  for (const Eigen::VectorXd& q : c) {
    lower = lower.cwiseMin(q);
    upper = upper.cwiseMax(q);
  }
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    const double dt = path.times_s[i] - path.times_s[i - 1];
    ASSERT_GT(dt, 0) << "point " << i;
    const Eigen::VectorXd step = path.waypoints[i] - path.waypoints[i - 1];
    const Eigen::VectorXd mean_v = 0.5 * (path.velocities[i] + path.velocities[i - 1]);
    EXPECT_LT((step - dt * mean_v).cwiseAbs().maxCoeff(), 1e-9) << "point " << i;
    const Eigen::VectorXd accel = (path.velocities[i] - path.velocities[i - 1]) / dt;
    EXPECT_LE(accel.cwiseAbs().maxCoeff(), a_max * (1 + 1e-9) + 1e-9) << "point " << i;
    for (int j = 0; j < arm.num_joints(); ++j) {
      EXPECT_LE(std::abs(path.velocities[i][j]), arm.velocity_limit()[j] * (1 + 1e-9))
          << "point " << i << " joint " << j;
      EXPECT_GE(path.waypoints[i][j], lower[j] - 1e-9);
      EXPECT_LE(path.waypoints[i][j], upper[j] + 1e-9);
    }
  }
}

TEST(PathTimingTest, RandomPolylinesInFreeSpaceAreFollowableAndNeverStop) {
  const Planar planar;
  const auto checker = planar.Checker(Environment{});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> joint(-1.0, 1.0), count(0.0, 1.0);
  int faster = 0, polylines = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::VectorXd> corners;
    const int n = 2 + static_cast<int>(count(rng) * 5);
    for (int k = 0; k < n; ++k) corners.push_back(Q(joint(rng), joint(rng), 0.3 * joint(rng)));
    for (const double a_max : {0.5, 1.0, 8.0}) {
      const BlendedPath blended =
          BlendCorners(planar.arm, *checker, corners, {.acceleration_limit = a_max});
      SCOPED_TRACE(::testing::Message() << "trial " << trial << ", a " << a_max);
      ExpectAFollowableTrajectory(planar.arm, corners, blended.path, a_max);
      // A random polyline may cross itself, and the arm with it: only a free one must not stop.
      if (!FindInvalidWaypoint(*checker, corners, 0.01)) {
        EXPECT_EQ(blended.stops, 0);
        ++polylines;
        const BlendedPath stopping =
            BlendCorners(planar.arm, *checker, corners,
                         {.acceleration_limit = a_max, .stop_at_every_corner = true});
        ExpectAFollowableTrajectory(planar.arm, corners, stopping.path, a_max);
        EXPECT_EQ(stopping.stops, n - 2);
        faster += blended.path.times_s.back() <= stopping.path.times_s.back() + 1e-12;
      }
    }
  }
  EXPECT_GT(polylines, 100);
  EXPECT_EQ(faster, polylines) << "blended paths that took longer than stopping at every corner";
}

TEST(PathTimingTest, CornersOnOneLineTakeAsLongAsTheLineAlone) {
  const Planar planar;
  const auto checker = planar.Checker(Environment{});
  const Eigen::VectorXd a = Q(-1.0, 0.5, 0.0), b = Q(1.0, -0.5, 0.2);
  const BlendedPath line = BlendCorners(planar.arm, *checker, {a, b}, {});
  const BlendedPath through =
      BlendCorners(planar.arm, *checker, {a, a + 0.3 * (b - a), a + 0.7 * (b - a), b}, {});
  EXPECT_NEAR(through.path.times_s.back(), line.path.times_s.back(), 1e-9);
  // Velocity-limited: j1 (2 rad at 1 rad/s) cruises, with a v / a ramp at each end.
  EXPECT_NEAR(line.path.times_s.back(), 2.0 / 1.0 + 1.0 / 1.0, 1e-9);
  // From rest to rest in one short step, acceleration-limited: 2 sqrt(distance / a).
  const BlendedPath hop = BlendCorners(planar.arm, *checker, {a, a + Q(0.04, 0, 0)}, {});
  EXPECT_NEAR(hop.path.times_s.back(), 2 * std::sqrt(0.04 / 1.0), 1e-9);
}

// Folding the arm's second joint, then swinging it back past the wall: both segments are free,
// but the blend starts the swing before the fold is done, and the last link would meet the wall
// (found by a search over random polylines). The arm must stop at that corner, and the
// trajectory is free at every checked step.
TEST(PathTimingTest, ABlendThatWouldMeetTheWallStopsAtItsCorner) {
  const Planar planar;
  const auto walled = planar.Checker(testing::Wall());
  const auto open = planar.Checker(Environment{});
  const std::vector<Eigen::VectorXd> corners = {Q(1.3, -0.3, -1.9), Q(1.1, -2.0, -1.9),
                                                Q(-0.9, -1.5, -1.9)};
  ASSERT_FALSE(FindInvalidWaypoint(*walled, corners, 0.01)) << "the segments themselves are free";
  const BlendedPath blocked = BlendCorners(planar.arm, *walled, corners, {});
  EXPECT_EQ(blocked.stops, 1);
  ExpectAFollowableTrajectory(planar.arm, corners, blocked.path, 1.0);
  EXPECT_FALSE(FindInvalidWaypoint(*walled, blocked.path.waypoints, 0.01));
  bool rests_at_corner = false;
  for (size_t i = 0; i < blocked.path.waypoints.size(); ++i) {
    rests_at_corner |= blocked.path.waypoints[i].isApprox(corners[1], 1e-12) &&
                       blocked.path.velocities[i].norm() < 1e-12;
  }
  EXPECT_TRUE(rests_at_corner);
  // Without the wall the same corner is blended, and the path is faster.
  const BlendedPath blended = BlendCorners(planar.arm, *open, corners, {});
  EXPECT_EQ(blended.stops, 0);
  EXPECT_LT(blended.path.times_s.back(), blocked.path.times_s.back());
  EXPECT_TRUE(FindInvalidWaypoint(*walled, blended.path.waypoints, 0.01))
      << "the blend this test is about does not reach the wall";
}

}  // namespace
}  // namespace designate::kinematics
