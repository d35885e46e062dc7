// The approach search's pieces: the planar drive both the simulated base and the search use,
// the candidates, and the map's verdict on a drive. Properties over random poses, then cases.
#include "libs/orchestration/approach.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace designate::orchestration {
namespace {

using geometry::BaseLimits;
using geometry::PlanarDrive;
using geometry::Pose2d;

const std::vector<Eigen::Vector2d> kCart = {
    {0.45, -0.36}, {0.45, 0.36}, {-0.45, 0.36}, {-0.45, -0.36}};

Pose2d RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-3, 3), yaw(-M_PI, M_PI);
  return {xy(rng), xy(rng), yaw(rng)};
}

// A drive starts where it starts, ends at its goal, never exceeds the limits, and moves no
// faster between samples than its peak speed allows.
TEST(PlanarDriveTest, EndsAtTheGoalWithinTheLimits) {
  std::mt19937 rng(7);
  const BaseLimits limits;
  for (int trial = 0; trial < 500; ++trial) {
    const Pose2d from = RandomPose(rng), to = RandomPose(rng);
    const PlanarDrive drive(from, to, limits);
    const geometry::DriveSample start = drive.At(0), end = drive.At(drive.duration_s());
    EXPECT_NEAR(start.pose.x, from.x, 1e-9);
    EXPECT_NEAR(std::remainder(start.pose.yaw - from.yaw, 2 * M_PI), 0, 1e-9);
    EXPECT_NEAR(end.pose.x, to.x, 1e-9);
    EXPECT_NEAR(end.pose.y, to.y, 1e-9);
    EXPECT_NEAR(std::remainder(end.pose.yaw - to.yaw, 2 * M_PI), 0, 1e-9);
    EXPECT_NEAR(drive.distance_m(), std::hypot(to.x - from.x, to.y - from.y), 1e-9);
    const double dt = 0.01;
    for (double t = 0; t < drive.duration_s(); t += dt) {
      const geometry::DriveSample a = drive.At(t), b = drive.At(t + dt);
      EXPECT_LE(std::abs(a.forward_mps), limits.max_speed_mps + 1e-9);
      EXPECT_LE(std::abs(a.yaw_rate_rps), limits.max_yaw_rate_rps + 1e-9);
      EXPECT_LE(std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y),
                limits.max_speed_mps * dt + 1e-9);
    }
  }
}

TEST(PlanarDriveTest, DisplacementIsInTheBasesOwnFrame) {
  const Eigen::Vector3d d = geometry::DisplacementInBase({1, 1, M_PI / 2}, {1, 2, M_PI});
  EXPECT_NEAR(d.x(), 1.0, 1e-12);  // ahead of a base facing +y.
  EXPECT_NEAR(d.y(), 0.0, 1e-12);
  EXPECT_NEAR(d.z(), M_PI / 2, 1e-12);
}

// Every candidate puts the POI inside the workspace sphere of the arm base there, and the list
// runs nearest by drive time first.
TEST(ApproachCandidatesTest, EachPutsThePoiInReachSortedByDriveTime) {
  std::mt19937 rng(11);
  const ReachModel reach{.p_BaseC_Base = {0.3, 0, 0.63},
                         .radius_m = 1.05,
                         .X_BaseB = Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0.35))};
  for (int trial = 0; trial < 50; ++trial) {
    const Pose2d now = RandomPose(rng);
    std::uniform_real_distribution<double> far(1.2, 3.0), angle(-M_PI, M_PI);
    const double r = far(rng), a = angle(rng);
    const Eigen::Vector3d poi(now.x + r * std::cos(a), now.y + r * std::sin(a), 0.1);
    const std::vector<ApproachCandidate> candidates =
        ApproachCandidates(now, poi, reach, BaseLimits{}, 20.0, ApproachOptions{});
    ASSERT_FALSE(candidates.empty());
    for (size_t k = 0; k < candidates.size(); ++k) {
      const Eigen::Isometry3d X_OB = ArmBaseInOdom(candidates[k].pose, reach.X_BaseB);
      const Eigen::Vector3d c_O =
          ArmBaseInOdom(candidates[k].pose, Eigen::Isometry3d::Identity()) * reach.p_BaseC_Base;
      EXPECT_LT((poi - c_O).norm(), reach.radius_m) << k;
      EXPECT_NEAR(X_OB.translation().z(), 0.35, 1e-12);
      if (k > 0) {
        EXPECT_GE(candidates[k].drive_time_s, candidates[k - 1].drive_time_s);
      }
    }
  }
}

TEST(ApproachCandidatesTest, NoneForAPoiAboveTheSphere) {
  const ReachModel reach{.p_BaseC_Base = {0.3, 0, 0.63}, .radius_m = 1.05};
  EXPECT_TRUE(
      ApproachCandidates({}, {2, 0, 3.0}, reach, BaseLimits{}, 20.0, ApproachOptions{}).empty());
  // Nor one farther than one drive may go.
  EXPECT_TRUE(
      ApproachCandidates({}, {30, 0, 0.1}, reach, BaseLimits{}, 20.0, ApproachOptions{}).empty());
}

// A flat, seen floor with one post at (2, 0): a drive through it is blocked, naming the post; a
// drive beside it is free; ground beyond what was seen is unknown.
TEST(GroundMapTest, ObstaclesBlockUnseenGroundIsNotFree) {
  std::vector<Eigen::Vector3d> points;
  for (double x = -1; x <= 4; x += 0.05) {
    for (double y = -2; y <= 2; y += 0.05) points.emplace_back(x, y, 0.0);  // the ground.
  }
  for (double z = 0.1; z < 0.5; z += 0.05) points.emplace_back(2.0, 0.0, z);  // a post.
  ApproachOptions options;
  GroundMap ground(points, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), options);
  ground.MarkStanding({}, kCart);
  const GroundMap::Verdict through = ground.CheckDrive({}, {3, 0, 0}, kCart);
  ASSERT_EQ(through.kind, GroundMap::Verdict::Kind::kBlocked);
  EXPECT_NEAR(through.where_O.x(), 2.0, 1e-9);
  EXPECT_THAT(through.Describe("odom"), ::testing::HasSubstr("(2.00, 0.00, "));
  EXPECT_EQ(ground.CheckDrive({0, 1.2, 0}, {3, 1.2, 0}, kCart).kind,
            GroundMap::Verdict::Kind::kFree);
  EXPECT_EQ(ground.CheckDrive({}, {1.0, 0, 0}, kCart).kind, GroundMap::Verdict::Kind::kFree);
  const GroundMap::Verdict off_the_map = ground.CheckDrive({0, 1.2, 0}, {6, 1.2, 0}, kCart);
  EXPECT_EQ(off_the_map.kind, GroundMap::Verdict::Kind::kUnknown);
  EXPECT_GT(off_the_map.where_O.x(), 4.0);
  EXPECT_FALSE(ground.Unseen({0, 1.2, 0}, {.goal = {6, 1.2, 0}}, kCart).empty());
  EXPECT_TRUE(ground.Unseen({}, {.goal = {1.0, 0, 0}}, kCart).empty());
  // Round the post: through a via point, every leg free.
  const std::optional<ApproachRoute> route = ground.FreeRoute({}, {3, 0, 0}, kCart, {});
  ASSERT_TRUE(route.has_value());
  ASSERT_EQ(route->via.size(), 1u);
  EXPECT_EQ(ground.CheckDrive({}, route->via[0], kCart).kind, GroundMap::Verdict::Kind::kFree);
  EXPECT_EQ(ground.CheckDrive(route->via[0], {3, 0, 0}, kCart).kind,
            GroundMap::Verdict::Kind::kFree);
  EXPECT_GT(route->drive_time_s, PlanarDrive({}, {3, 0, 0}, {}).duration_s());
}

// A seen floor with two walls, the first open at its left end, the second at its right: no
// single via point gets round both (each leg straight), the lattice search does, every leg free.
// With the goal walled in on every side, there is no route.
std::vector<Eigen::Vector3d> TwoWalls(bool enclose_goal) {
  std::vector<Eigen::Vector3d> points;
  for (double x = -2; x <= 7; x += 0.05) {
    for (double y = -3; y <= 3; y += 0.05) points.emplace_back(x, y, 0.0);
  }
  const auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const int n = static_cast<int>((b - a).norm() / 0.05);
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * k / std::max(n, 1);
      for (double z = 0.1; z < 0.5; z += 0.1) points.emplace_back(p.x(), p.y(), z);
    }
  };
  wall({1.5, -3}, {1.5, 0.3});
  wall({3.5, -0.3}, {3.5, 3});
  if (enclose_goal) {
    wall({4.2, -1.0}, {6.0, -1.0});
    wall({4.2, 1.0}, {6.0, 1.0});
    wall({4.2, -1.0}, {4.2, 1.0});
    wall({6.0, -1.0}, {6.0, 1.0});
  }
  return points;
}

TEST(GroundMapTest, ALatticeSearchFindsTheWayRoundTwoWallsThroughSeveralVias) {
  GroundMap ground(TwoWalls(false), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                   ApproachOptions{});
  ground.MarkStanding({}, kCart);
  const Pose2d goal{5, 0, 0};
  ASSERT_EQ(ground.CheckDrive({}, goal, kCart).kind, GroundMap::Verdict::Kind::kBlocked);
  const std::optional<ApproachRoute> route = ground.FreeRoute({}, goal, kCart, {});
  ASSERT_TRUE(route.has_value());
  EXPECT_GE(route->via.size(), 2u);
  Pose2d at{};
  double time_s = 0;
  for (const Pose2d& next : route->via) {
    EXPECT_EQ(ground.CheckDrive(at, next, kCart).kind, GroundMap::Verdict::Kind::kFree)
        << "(" << at.x << ", " << at.y << ") to (" << next.x << ", " << next.y << ")";
    time_s += PlanarDrive(at, next, {}).duration_s();
    at = next;
  }
  EXPECT_EQ(ground.CheckDrive(at, goal, kCart).kind, GroundMap::Verdict::Kind::kFree);
  time_s += PlanarDrive(at, goal, {}).duration_s();
  EXPECT_NEAR(route->drive_time_s, time_s, 1e-9);
  EXPECT_GT(route->drive_time_s, PlanarDrive({}, goal, {}).duration_s());
  // Through the first wall's opening (y > 0.3) and the second's (y < -0.3): where the legs
  // (straight between the via points) cross each wall's line.
  std::vector<Pose2d> corners = {Pose2d{}};
  corners.insert(corners.end(), route->via.begin(), route->via.end());
  corners.push_back(goal);
  const auto crossing_y = [&](double x) {
    for (size_t k = 0; k + 1 < corners.size(); ++k) {
      const Pose2d &p = corners[k], &q = corners[k + 1];
      if ((p.x - x) * (q.x - x) <= 0 && p.x != q.x)
        return p.y + (q.y - p.y) * (x - p.x) / (q.x - p.x);
    }
    return std::nan("");
  };
  EXPECT_GT(crossing_y(1.5), 0.3);
  EXPECT_LT(crossing_y(3.5), -0.3);

  GroundMap walled(TwoWalls(true), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                   ApproachOptions{});
  walled.MarkStanding({}, kCart);
  EXPECT_FALSE(walled.FreeRoute({}, goal, kCart, {}).has_value());
}

// Points the cart stands on, or under the clearance (the ground), never block it.
TEST(GroundMapTest, TheGroundAndTheRobotsOwnPlaceDoNotBlock) {
  std::vector<Eigen::Vector3d> points = {{0.5, 0, 0.03}, {1.0, 0.1, 0.05}};
  GroundMap ground(points, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), ApproachOptions{});
  ground.MarkStanding({}, kCart);
  EXPECT_EQ(ground.CheckDrive({}, {0.2, 0, 0}, kCart).kind, GroundMap::Verdict::Kind::kFree);
}

// The optimistic map takes unseen ground as free, but never an obstacle, nor ground a look was
// already aimed at; a route's unseen cells are those of every leg.
TEST(GroundMapTest, TheOptimisticMapOpensUnseenGroundButNotWhatALookMissed) {
  std::vector<Eigen::Vector3d> points;
  for (double x = -1; x <= 2; x += 0.05) {
    for (double y = -2; y <= 2; y += 0.05) points.emplace_back(x, y, 0.0);  // seen to x = 2.
  }
  for (double z = 0.1; z < 0.5; z += 0.05) points.emplace_back(1.0, -1.2, z);  // a post.
  GroundMap ground(points, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), ApproachOptions{});
  ground.MarkStanding({}, kCart);
  const Pose2d beyond{3.5, 0, 0};
  ASSERT_EQ(ground.CheckDrive({}, beyond, kCart).kind, GroundMap::Verdict::Kind::kUnknown);
  EXPECT_EQ(ground.Optimistic({}).CheckDrive({}, beyond, kCart).kind,
            GroundMap::Verdict::Kind::kFree);
  EXPECT_EQ(ground.Optimistic({}).CheckDrive({0, -1.2, 0}, {3, -1.2, 0}, kCart).kind,
            GroundMap::Verdict::Kind::kBlocked);
  const std::vector<Eigen::Vector3d> unseen = ground.Unseen({}, {.goal = beyond}, kCart);
  ASSERT_FALSE(unseen.empty());
  for (const Eigen::Vector3d& p : unseen) EXPECT_GT(p.x(), 2.0);
  EXPECT_EQ(ground.Optimistic(unseen).CheckDrive({}, beyond, kCart).kind,
            GroundMap::Verdict::Kind::kUnknown);
  // Through a via: the second leg's cells count too.
  const ApproachRoute dogleg{.via = {{1.0, 0, 0}}, .goal = {1.0, 0, M_PI / 2}};
  EXPECT_TRUE(ground.Unseen({}, dogleg, kCart).empty());
  const ApproachRoute out{.via = {{1.0, 0, 0}}, .goal = {3.0, 0, 0}};
  EXPECT_EQ(ground.Unseen({}, out, kCart).size(),
            ground.Unseen({1.0, 0, 0}, {.goal = {3.0, 0, 0}}, kCart).size());
}

// Ground a look was aimed at and still did not see counts as seen within blind_zone_m of the
// footprint only; what a look saw, and what lies farther, is left as it is.
TEST(GroundMapTest, OnlyTheBlindZoneBesideTheRobotIsAcceptedAfterALook) {
  ApproachOptions options;
  options.near_field_m = 0.2;
  options.blind_zone_m = 1.0;
  std::vector<Eigen::Vector3d> points;
  for (double x = -2.5; x <= 2.5; x += 0.05) {
    for (double y = -2.5; y <= 2.5; y += 0.05) {
      if (std::abs(y) < 0.9 || std::abs(y) > 1.3) points.emplace_back(x, y, 0.0);
    }
  }
  GroundMap ground(points, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), options);
  ground.MarkStanding({}, kCart);
  const Pose2d left{0, 1.4, 0};
  const std::vector<Eigen::Vector3d> unseen = ground.Unseen({}, {.goal = left}, kCart);
  ASSERT_FALSE(unseen.empty());
  std::vector<Eigen::Vector3d> looked = unseen;
  looked.emplace_back(0.0, -3.5, 0.0);  // unseen, but far beyond the blind zone.
  looked.emplace_back(0.0, 0.0, 0.0);   // seen.
  EXPECT_EQ(ground.AcceptBlind(looked, {}, kCart), static_cast<int>(unseen.size()));
  EXPECT_EQ(ground.CheckDrive({}, left, kCart).kind, GroundMap::Verdict::Kind::kFree);
  EXPECT_EQ(ground.AcceptBlind(looked, {}, kCart), 0) << "each cell is accepted once";
  options.blind_zone_m = 0;
  GroundMap strict(points, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), options);
  strict.MarkStanding({}, kCart);
  EXPECT_EQ(strict.AcceptBlind(looked, {}, kCart), 0);
  EXPECT_EQ(strict.CheckDrive({}, left, kCart).kind, GroundMap::Verdict::Kind::kUnknown);
}

}  // namespace
}  // namespace designate::orchestration
