// Collision checking and OMPL planning on a small planar arm whose geometry can be reasoned about,
// and on the shared Jaco.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>

#include "libs/kinematics/path_planner.h"
#include "libs/kinematics/via_memory.h"
#include "libs/robot_model/urdf_parser.h"
#include "tests/kinematics/planar_arm.h"
#include "tests/kinematics/robots.h"

namespace designate::kinematics {
namespace {

using ::testing::HasSubstr;

struct Planar {
  robot_model::RobotModel model = *robot_model::ParseUrdf(testing::kPlanarArm);
  robot_model::KinematicChain chain = *robot_model::GetChain(model, "base", "tool");
  ArmKinematics arm = *ArmKinematics::Create(model, chain, Eigen::Isometry3d::Identity());

  std::unique_ptr<CollisionChecker> Checker(const Environment& environment,
                                            double padding_m = CollisionOptions().padding_m) const {
    CollisionOptions options;
    options.padding_m = padding_m;
    absl::StatusOr<std::unique_ptr<CollisionChecker>> checker =
        CollisionChecker::Create(model, chain, arm, model.DefaultPositions(), environment, options);
    EXPECT_TRUE(checker.ok()) << checker.status();
    return *std::move(checker);
  }
};

Eigen::VectorXd Q(double a, double b, double c) { return Eigen::Vector3d(a, b, c); }

bool FindContactOnStraightLine(const CollisionChecker& checker, const Eigen::VectorXd& a,
                               const Eigen::VectorXd& b) {
  return FindInvalidWaypoint(checker, {a, b}, 0.01).has_value();
}

TEST(CollisionCheckerTest, SkipsAdjacentLinksAndFindsContacts) {
  const Planar planar;
  const auto checker = planar.Checker(testing::Wall());
  // base-l1, l1-l2 and l2-l3 are adjacent (one joint apart) and never checked.
  for (const auto& [a, b] : checker->CheckedPairs()) {
    EXPECT_FALSE((a == "l1" && b == "l2") || (a == "l2" && b == "l3") || (a == "base" && b == "l1"))
        << a << "-" << b;
  }
  EXPECT_TRUE(checker->IsValid(Q(1.2, 0, 0)));                     // pointing away from the wall.
  std::optional<Contact> wall = checker->FindContact(Q(0, 0, 0));  // straight through it.
  ASSERT_TRUE(wall.has_value());
  EXPECT_EQ(wall->link_b, "environment");
  std::optional<Contact> folded = checker->FindContact(Q(1.2, 2.9, 2.9));  // l3 back onto l1.
  ASSERT_TRUE(folded.has_value());
  EXPECT_THAT(folded->Describe(), HasSubstr("l1"));
  std::optional<Contact> limit = checker->FindContact(Q(3.5, 0, 0));
  ASSERT_TRUE(limit.has_value());
  EXPECT_THAT(limit->link_a, HasSubstr("j1 outside its limits"));
}

TEST(CollisionCheckerTest, WithScenePlacesTheSameRobotInAnotherEnvironment) {
  const Planar planar;
  const auto empty = planar.Checker(Environment{});
  EXPECT_TRUE(empty->IsValid(Q(0, 0, 0)));
  absl::StatusOr<std::unique_ptr<CollisionChecker>> walled =
      empty->WithScene(planar.model.DefaultPositions(), testing::Wall());
  ASSERT_TRUE(walled.ok()) << walled.status();
  EXPECT_FALSE((*walled)->IsValid(Q(0, 0, 0)));
  EXPECT_EQ((*walled)->CheckedPairs(), empty->CheckedPairs());
  EXPECT_FALSE((*walled)->IsValid(Q(1.2, 2.9, 2.9)));  // self-collision still checked.
  Environment bad = testing::Wall();
  bad.resolution_m = -1;
  EXPECT_EQ(empty->WithScene(planar.model.DefaultPositions(), bad).status().code(),
            absl::StatusCode::kInvalidArgument);
}

// A post on a turret joint that is not the arm's: where q_model turns the turret, the post stays
// (the checker places only the arm's links per state), and WithScene's q_model moves it.
TEST(CollisionCheckerTest, PartsOffTheArmStandWhereTheModelPositionsPutThem) {
  std::string urdf = testing::kPlanarArm;
  urdf.insert(urdf.rfind("</robot>"), R"(
  <link name="post"><collision><origin xyz="0 0.75 0.15"/>
    <geometry><box size="0.1 0.1 0.3"/></geometry></collision></link>
  <joint name="turret" type="revolute"><parent link="base"/><child link="post"/>
    <axis xyz="0 0 1"/><limit lower="-4" upper="4" velocity="1" effort="1"/></joint>
)");
  const robot_model::RobotModel model = *robot_model::ParseUrdf(urdf);
  const robot_model::KinematicChain chain = *robot_model::GetChain(model, "base", "tool");
  const ArmKinematics arm = *ArmKinematics::Create(model, chain, Eigen::Isometry3d::Identity());
  Eigen::VectorXd q_model = model.DefaultPositions();  // the turret at 0: the post on +y.
  auto checker = CollisionChecker::Create(model, chain, arm, q_model, Environment{}, {});
  ASSERT_TRUE(checker.ok()) << checker.status();
  const Eigen::VectorXd toward_plus_y = Q(M_PI / 2, 0, 0), toward_minus_y = Q(-M_PI / 2, 0, 0);
  const std::optional<Contact> hit = (*checker)->FindContact(toward_plus_y);
  ASSERT_TRUE(hit.has_value());
  EXPECT_THAT(hit->Describe(), HasSubstr("post"));
  EXPECT_TRUE((*checker)->IsValid(toward_minus_y));
  q_model[model.joint(*model.FindJoint("turret")).position_index] = M_PI;  // the post on -y.
  auto turned = (*checker)->WithScene(q_model, Environment{});
  ASSERT_TRUE(turned.ok()) << turned.status();
  EXPECT_TRUE((*turned)->IsValid(toward_plus_y));
  EXPECT_FALSE((*turned)->IsValid(toward_minus_y));
}

// Voxels where the arm stands are the arm's own (self-filter leftovers): dropped, the others kept,
// so a start that touched only those is valid again.
TEST(CollisionCheckerTest, VoxelsOnTheArmAtItsStartAreDropped) {
  const Planar planar;
  const auto checker = planar.Checker(Environment{});
  const Eigen::VectorXd q = Q(0, 0, 0);
  Environment scene = testing::Wall();
  const size_t wall = scene.voxel_centers_B.size();
  // Points along the straight arm, from its base to its tool (1.1 m out along x).
  for (double x = 0.05; x < 1.05; x += 0.05) scene.voxel_centers_B.emplace_back(x, 0, 0);
  const auto touched = checker->WithScene(planar.model.DefaultPositions(), scene);
  ASSERT_TRUE(touched.ok());
  EXPECT_FALSE((*touched)->IsValid(q));
  size_t dropped = 0;
  const Environment kept = checker->WithoutVoxelsOnTheArm(q, scene, &dropped);
  EXPECT_GE(dropped, 10u);  // most of the 20 points: those on the moving links.
  EXPECT_EQ(kept.voxel_centers_B.size() + dropped, scene.voxel_centers_B.size());
  EXPECT_GE(kept.voxel_centers_B.size(), wall - 20);  // the wall, but where the arm crosses it.
  const auto cleared = checker->WithScene(planar.model.DefaultPositions(), kept);
  ASSERT_TRUE(cleared.ok());
  EXPECT_TRUE((*cleared)->IsValid(q)) << (*cleared)->FindContact(q)->Describe();
  // Folded away from the wall, nothing of it touches the arm: all kept.
  EXPECT_EQ(
      checker->WithoutVoxelsOnTheArm(Q(1.2, 2.9, 2.9), testing::Wall()).voxel_centers_B.size(),
      wall);
}

// The planar arm stretched along +x reaches 1.1 m from j1 with l3's padded end cap a little
// farther: the bound holds that and is not much looser.
TEST(CollisionCheckerTest, GeometryReachBoundsThePaddedArm) {
  const Planar planar;
  const auto checker = planar.Checker(Environment{});
  const double reach = checker->GeometryReach();
  EXPECT_GE(reach, std::hypot(1.1 + 0.01, 0.03 + 0.01));
  EXPECT_LE(reach, 1.2);
  // A voxel just outside the bound (j1's origin is 0.15 m up) is never touched; one just inside,
  // on the stretched arm's axis, is.
  Environment outside, inside;
  outside.resolution_m = inside.resolution_m = 0.01;
  outside.voxel_centers_B = {{reach + 0.01, 0, 0.15}};
  inside.voxel_centers_B = {{1.1, 0, 0.15}};
  EXPECT_TRUE((*checker->WithScene(planar.model.DefaultPositions(), outside))->IsValid(Q(0, 0, 0)));
  EXPECT_FALSE((*checker->WithScene(planar.model.DefaultPositions(), inside))->IsValid(Q(0, 0, 0)));
}

TEST(CollisionCheckerTest, MotionBoundCoversEveryLinkPoint) {
  const Planar planar;
  const auto checker = planar.Checker(Environment{});
  // Turning j1 by 0.1 rad moves the tool tip (1.1 m out) by about 0.11 m: the bound must cover it.
  const Eigen::VectorXd a = Q(0, 0, 0), b = Q(0.1, 0, 0);
  const double moved =
      (planar.arm.CalcToolPose(b).translation() - planar.arm.CalcToolPose(a).translation()).norm();
  EXPECT_GE(checker->MotionBound(b - a), moved);
  EXPECT_LE(checker->MotionBound(b - a), 0.2);  // and is not absurdly loose.
}

TEST(PathPlannerTest, FindsAPathAroundAWallAndEveryStateOnItIsValid) {
  const Planar planar;
  const auto checker = planar.Checker(testing::Wall());
  const Eigen::VectorXd start = Q(-1.2, 0, 0), goal = Q(1.2, 0, 0);
  ASSERT_TRUE(FindContactOnStraightLine(*checker, start, goal));  // the straight way is blocked.
  PlannerOptions options;
  absl::StatusOr<PlanResult> result = PlanPath(planar.arm, *checker, start, goal, options);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_EQ(result->outcome, PlanOutcome::kExact) << result->message;
  EXPECT_FALSE(result->direct);
  const TimedPath& path = result->path;
  EXPECT_GT(path.waypoints.size(), 2u);
  EXPECT_TRUE(path.waypoints.front().isApprox(start));
  EXPECT_TRUE(path.waypoints.back().isApprox(goal));
  // Independently of the planner's own check: 500 states per segment, all free of the true
  // (unpadded) geometry, which the padded 1 cm checks guarantee between their samples too.
  const auto unpadded = planar.Checker(testing::Wall(), 0.0);
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    for (int k = 0; k <= 500; ++k) {
      const Eigen::VectorXd q =
          path.waypoints[i - 1] + (k / 500.0) * (path.waypoints[i] - path.waypoints[i - 1]);
      ASSERT_TRUE(unpadded->IsValid(q)) << "segment " << i << " step " << k;
    }
    // Within the velocity limits: the mean speed between points is below the cruise speed.
    const double dt = path.times_s[i] - path.times_s[i - 1];
    ASSERT_GT(dt, 0);
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(path.waypoints[i][j] - path.waypoints[i - 1][j]) / dt,
                planar.arm.velocity_limit()[j] + 1e-12);
    }
  }
  EXPECT_FALSE(FindInvalidWaypoint(*checker, path.waypoints, options.max_step_m).has_value());
}

TEST(PathPlannerTest, AFreeStraightSegmentIsThePathWithoutASearch) {
  const Planar planar;
  const auto checker = planar.Checker(testing::Wall());
  // Both on the wall's near side: the straight way between them is free.
  const Eigen::VectorXd start = Q(-1.2, 0, 0), goal = Q(-0.9, 0.4, -0.3);
  ASSERT_FALSE(FindContactOnStraightLine(*checker, start, goal));
  absl::StatusOr<PlanResult> result = PlanPath(planar.arm, *checker, start, goal, {});
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_EQ(result->outcome, PlanOutcome::kExact) << result->message;
  EXPECT_TRUE(result->direct);
  ASSERT_EQ(result->corners.size(), 2u);
  EXPECT_EQ(result->stops, 0);
  EXPECT_TRUE(result->path.waypoints.front().isApprox(start));
  EXPECT_TRUE(result->path.waypoints.back().isApprox(goal));
  EXPECT_GT(result->path.times_s.back(), 0.0);
}

// An earlier path's via points, offered as a hint, replace the search when they lead to the goal
// free (here the earlier goal again, so that they surely do); a blocked or malformed hint is
// passed over and the search runs.
TEST(PathPlannerTest, AFreeViaHintReplacesTheSearchAndABlockedOneIsPassedOver) {
  const Planar planar;
  const auto checker = planar.Checker(testing::Wall());
  const Eigen::VectorXd start = Q(-1.2, 0, 0), goal = Q(1.2, 0, 0);
  absl::StatusOr<PlanResult> first = PlanPath(planar.arm, *checker, start, goal, {});
  ASSERT_TRUE(first.ok() && first->outcome == PlanOutcome::kExact) << first.status();
  ASSERT_GT(first->corners.size(), 2u);
  ASSERT_EQ(first->via_hint, -1);  // no hints offered.

  PlannerOptions options;
  const std::vector<Eigen::VectorXd>& earlier = first->corners;
  const std::vector<Eigen::VectorXd> through_the_wall = {Q(0, 0, 0)};
  options.via_hints = {{Eigen::Vector2d(1, 2)},  // the wrong size: passed over.
                       through_the_wall,
                       std::vector<Eigen::VectorXd>(earlier.begin() + 1, earlier.end() - 1)};
  absl::StatusOr<PlanResult> second = PlanPath(planar.arm, *checker, start, goal, options);
  ASSERT_TRUE(second.ok()) << second.status();
  ASSERT_EQ(second->outcome, PlanOutcome::kExact) << second->message;
  EXPECT_EQ(second->via_hint, 2);
  EXPECT_FALSE(second->direct);
  EXPECT_TRUE(second->path.waypoints.front().isApprox(start));
  EXPECT_TRUE(second->path.waypoints.back().isApprox(goal));
  EXPECT_FALSE(FindInvalidWaypoint(*checker, second->path.waypoints, options.max_step_m));

  options.via_hints = {through_the_wall};
  absl::StatusOr<PlanResult> searched = PlanPath(planar.arm, *checker, start, goal, options);
  ASSERT_TRUE(searched.ok() && searched->outcome == PlanOutcome::kExact) << searched.status();
  EXPECT_EQ(searched->via_hint, -1);
  EXPECT_FALSE(FindInvalidWaypoint(*checker, searched->path.waypoints, options.max_step_m));
}

TEST(ViaMemoryTest, KeepsTheNewestInteriorPointsOnceEachUpToItsCapacity) {
  ViaMemory memory(2);
  const Eigen::VectorXd a = Q(0, 0, 0), b = Q(1, 0, 0), c = Q(2, 0, 0), d = Q(3, 0, 0);
  memory.Remember({a, d});  // a straight segment has no via points.
  EXPECT_TRUE(memory.Hints().empty());
  memory.Remember({a, b, d});
  memory.Remember({a, c, b, d});
  memory.Remember({d, b, a});  // the same via points as the first: moved to the front.
  std::vector<std::vector<Eigen::VectorXd>> hints = memory.Hints();
  ASSERT_EQ(hints.size(), 2u);
  EXPECT_EQ(hints[0], std::vector<Eigen::VectorXd>{b});
  EXPECT_EQ(hints[1], (std::vector<Eigen::VectorXd>{c, b}));
  memory.Remember({a, c, d});  // over the capacity: the oldest, {c, b}, is forgotten.
  hints = memory.Hints();
  ASSERT_EQ(hints.size(), 2u);
  EXPECT_EQ(hints[0], std::vector<Eigen::VectorXd>{c});
  EXPECT_EQ(hints[1], std::vector<Eigen::VectorXd>{b});
}

TEST(PathPlannerTest, GoalInsideAnObstacleIsRefusedUnlessInTheAllowedZone) {
  const Planar planar;
  const Eigen::VectorXd start = Q(1.5, 0, 0);
  const Eigen::VectorXd goal = Q(0, 0, 0);  // the arm straight through the wall.
  absl::StatusOr<PlanResult> refused =
      PlanPath(planar.arm, *planar.Checker(testing::Wall()), start, goal, PlannerOptions{});
  ASSERT_TRUE(refused.ok()) << refused.status();
  EXPECT_EQ(refused->outcome, PlanOutcome::kInvalidGoal);
  EXPECT_THAT(refused->message, HasSubstr("environment"));

  // The wall is the object the end effector approaches: an allowed zone around it.
  Environment approach = testing::Wall();
  approach.allowed_center_B = Eigen::Vector3d(0.7, 0, 0.15);
  approach.allowed_radius_m = 0.25;
  absl::StatusOr<PlanResult> accepted =
      PlanPath(planar.arm, *planar.Checker(approach), start, goal, PlannerOptions{});
  ASSERT_TRUE(accepted.ok()) << accepted.status();
  EXPECT_EQ(accepted->outcome, PlanOutcome::kExact) << accepted->message;
}

TEST(PathPlannerTest, StartInCollisionNamesTheLinks) {
  const Planar planar;
  absl::StatusOr<PlanResult> result = PlanPath(planar.arm, *planar.Checker(testing::Wall()),
                                               Q(1.2, 2.9, 2.9), Q(1.2, 0, 0), PlannerOptions{});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->outcome, PlanOutcome::kInvalidStart);
  EXPECT_THAT(result->message, HasSubstr("l1"));
}

TEST(PathPlannerTest, BadOptionsAndAPastDeadline) {
  const Planar planar;
  const auto checker = planar.Checker(testing::Wall());
  PlannerOptions unknown;
  unknown.planner = "Dijkstra";
  EXPECT_THAT(
      std::string(
          PlanPath(planar.arm, *checker, Q(-1, 0, 0), Q(1, 0, 0), unknown).status().message()),
      HasSubstr("unknown planner 'Dijkstra'"));
  PlannerOptions coarse;
  coarse.max_step_m = 0.05;  // more than twice the 1 cm padding.
  EXPECT_THAT(
      std::string(
          PlanPath(planar.arm, *checker, Q(-1, 0, 0), Q(1, 0, 0), coarse).status().message()),
      HasSubstr("twice the collision padding"));
  absl::StatusOr<PlanResult> late = PlanPath(planar.arm, *checker, Q(-1.2, 0, 0), Q(1.2, 0, 0), {},
                                             {.deadline = std::chrono::steady_clock::now()});
  ASSERT_TRUE(late.ok());
  EXPECT_EQ(late->outcome, PlanOutcome::kTimeout);
}

// Cancellation ends a search the budget would not end for a minute: the wall leaves no path, so
// only the budget, the deadline or the cancellation can end it. The predicate answers true from
// its third call on: the first is PlanPath's own before the search, the rest OMPL's polls during
// it, so the cancellation comes mid-search whatever the machine's speed.
TEST(PathPlannerTest, ACancelledSearchEndsAsCancelled) {
  const Planar planar;
  // A wall along +x from the base out beyond the reach: the first link cannot pass angle 0 and
  // its limits keep it from going round (the service test's NoPathTest scene).
  Environment no_path;
  no_path.resolution_m = 0.05;
  for (double x = 0.125; x < 1.2; x += 0.05) no_path.voxel_centers_B.emplace_back(x, 0.0, 0.15);
  PlannerOptions options;
  options.max_planning_time_s = 60;
  std::atomic<int> polls{0};
  const PlanTermination termination{.cancelled = [&polls] { return ++polls >= 3; }};
  absl::StatusOr<PlanResult> result = PlanPath(planar.arm, *planar.Checker(no_path), Q(-1.2, 0, 0),
                                               Q(1.2, 0, 0), options, termination);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_TRUE(result->cancelled);
  EXPECT_EQ(result->outcome, PlanOutcome::kTimeout);
  EXPECT_TRUE(result->path.waypoints.empty());
  EXPECT_GE(polls.load(), 3);
  EXPECT_LT(result->planning_time_s, options.max_planning_time_s);
  std::printf("[ measured ] cancelled search ended after %.3f s (polled every %.0f ms)\n",
              result->planning_time_s, 1e3 * PlanTermination::kCancelPollS);
}

TEST(PathPlannerTest, StartAtTheGoalGivesOneWaypointAndIncreasingTimes) {
  const Planar planar;
  const auto checker = planar.Checker(testing::Wall());
  for (const Eigen::VectorXd& goal : {Q(1.2, 0, 0), Q(1.2, 1e-12, 0)}) {
    absl::StatusOr<PlanResult> result =
        PlanPath(planar.arm, *checker, Q(1.2, 0, 0), goal, PlannerOptions{});
    ASSERT_TRUE(result.ok()) << result.status();
    ASSERT_EQ(result->outcome, PlanOutcome::kExact) << result->message;
    ASSERT_EQ(result->path.waypoints.size(), 1u) << "a repeated waypoint would take no time";
    EXPECT_EQ(result->path.times_s, std::vector<double>{0.0});
  }
  absl::StatusOr<PlanResult> moved =
      PlanPath(planar.arm, *checker, Q(1.2, 0, 0), Q(1.0, 0.3, 0), PlannerOptions{});
  ASSERT_TRUE(moved.ok()) << moved.status();
  for (size_t i = 1; i < moved->path.times_s.size(); ++i)
    EXPECT_GT(moved->path.times_s[i], moved->path.times_s[i - 1]);
}

TEST(PathPlannerTest, EveryPlannerFindsTheWayAroundTheWall) {
  const Planar planar;
  const auto checker = planar.Checker(testing::Wall());
  for (const char* name :
       {"RRTConnect", "RRT", "KPIECE1", "BKPIECE1", "LBKPIECE1", "EST", "SBL", "PRM", "RRTstar"}) {
    PlannerOptions options;
    options.planner = name;
    // Every planner stops at its first exact path (the anytime ones too, by default), so a long
    // budget costs a fast build nothing and gives slow (sanitizer) builds time to spare.
    options.max_planning_time_s = 30;
    absl::StatusOr<PlanResult> result =
        PlanPath(planar.arm, *checker, Q(-1.2, 0, 0), Q(1.2, 0, 0), options);
    ASSERT_TRUE(result.ok()) << name << ": " << result.status();
    EXPECT_EQ(result->outcome, PlanOutcome::kExact) << name << ": " << result->message;
  }
}

TEST(PathPlannerTest, AnAnytimePlannerRefinesForItsWholeBudgetOnlyWhenAsked) {
  const Planar planar;
  const auto checker = planar.Checker(testing::Wall());
  PlannerOptions options;
  options.planner = "RRTstar";
  options.max_planning_time_s = 0.5;
  options.refine_until_budget = true;
  absl::StatusOr<PlanResult> result =
      PlanPath(planar.arm, *checker, Q(-1.2, 0, 0), Q(1.2, 0, 0), options);
  ASSERT_TRUE(result.ok()) << result.status();
  // A lower bound only: the timed termination cannot end the search before the budget.
  EXPECT_GE(result->planning_time_s, options.max_planning_time_s);
}

TEST(CollisionCheckerTest, JacoIsFreeOfSelfCollisionAtAComfortablePose) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm jaco = testing::LoadArm(testing::SharedArms()[1]);
  absl::StatusOr<std::unique_ptr<CollisionChecker>> checker = CollisionChecker::Create(
      jaco.model, jaco.chain, jaco.arm, jaco.model.DefaultPositions(), Environment{});
  ASSERT_TRUE(checker.ok()) << checker.status();
  EXPECT_FALSE((*checker)->CheckedPairs().empty());
  Eigen::VectorXd q(6);
  q << 0.0, 2.9, 1.3, 4.2, 1.4, 0.0;  // Kinova's documented "home" posture, roughly.
  std::optional<Contact> contact = (*checker)->FindContact(q);
  EXPECT_FALSE(contact.has_value()) << contact->Describe();
}

}  // namespace
}  // namespace designate::kinematics
