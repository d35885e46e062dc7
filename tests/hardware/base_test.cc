// The simulated mobile base on the built-in rig: drives exactly, carries every frame on the robot
// with it, stops on Stop and when its caller goes away, keeps velocity commands to its watchdog,
// and refuses what it cannot do, naming the value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tests/hardware/rig_fixture.h"

namespace designate::hardware {
namespace {

using ::testing::HasSubstr;
using testing::MakeRig;
using testing::RigError;

TEST(SimBaseTest, DrivesToTheGoalAndTheRobotGoesWithIt) {
  std::unique_ptr<Rig> rig = MakeRig();
  ASSERT_NE(rig, nullptr);
  MobileBase* base = rig->base();
  ASSERT_NE(base, nullptr);
  const robot_model::RobotModel& model = rig->model();
  const int camera = *model.FindLink("mast_camera_optical_frame");
  const Eigen::Isometry3d X_OC_before = model.CalcLinkPose(camera, rig->joints().Get().positions);
  int ticks = 0;
  double last_fraction = 0;
  absl::StatusOr<double> took = base->DriveTo({1.0, 0.5, 0.8}, [&](double f, const BaseState& s) {
    EXPECT_GE(f, last_fraction);
    EXPECT_TRUE(s.moving);
    EXPECT_LE(std::abs(s.forward_mps), base->limits().max_speed_mps + 1e-9);
    last_fraction = f;
    ++ticks;
    return true;
  });
  ASSERT_TRUE(took.ok()) << took.status();
  EXPECT_NEAR(*took, ticks * base->control_period_s(), base->control_period_s());
  const BaseState state = base->State();
  EXPECT_NEAR(state.pose.x, 1.0, 1e-9);
  EXPECT_NEAR(state.pose.y, 0.5, 1e-9);
  EXPECT_NEAR(state.pose.yaw, 0.8, 1e-9);
  EXPECT_FALSE(state.moving);
  EXPECT_GT(state.covariance(0, 0), 0.0);
  // The camera moved with the cart: its pose in odom is the cart's motion times its old one.
  const Eigen::Isometry3d X_OC = model.CalcLinkPose(camera, rig->joints().Get().positions);
  const Eigen::Isometry3d X_OBase =
      Eigen::Translation3d(1.0, 0.5, 0) * Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(X_OC.isApprox(X_OBase * X_OC_before, 1e-9));
}

TEST(SimBaseTest, StopAndALostCallerEndTheDriveAtOnce) {
  std::unique_ptr<Rig> rig = MakeRig();
  MobileBase* base = rig->base();
  int ticks = 0;
  absl::StatusOr<double> stopped = base->DriveTo({2, 0, 0}, [&](double, const BaseState&) {
    if (++ticks == 10) rig->gate().Stop("test");
    return true;
  });
  EXPECT_EQ(stopped.status().code(), absl::StatusCode::kAborted);
  EXPECT_EQ(ticks, 10);  // not one period more.
  const double x = base->State().pose.x;
  EXPECT_GT(x, 0.0);
  EXPECT_LT(x, 0.1);
  EXPECT_EQ(base->DriveTo({2, 0, 0}, {}).status().code(), absl::StatusCode::kFailedPrecondition);
  rig->gate().Resume();
  ticks = 0;
  absl::StatusOr<double> gone =
      base->DriveTo({2, 0, 0}, [&](double, const BaseState&) { return ++ticks < 5; });
  EXPECT_EQ(gone.status().code(), absl::StatusCode::kCancelled);
  EXPECT_FALSE(base->State().moving);
  EXPECT_EQ(rig->joints().Get().velocities.norm(), 0.0);  // held still.
}

TEST(SimBaseTest, AVelocityCommandLastsAtMostTheWatchdog) {
  std::unique_ptr<Rig> rig = MakeRig();
  MobileBase* base = rig->base();
  absl::StatusOr<double> took = base->DriveVelocity(0.4, 0.0, 10.0, {});
  ASSERT_TRUE(took.ok()) << took.status();
  // The watchdog (0.5 s) plus the ramps down and up within the acceleration limit.
  const double ramp = 0.4 / base->limits().max_acceleration_mps2;
  EXPECT_NEAR(*took, base->watchdog_s() + ramp, base->control_period_s());
  EXPECT_NEAR(base->State().pose.x, 0.4 * base->watchdog_s(), 0.02);
  EXPECT_NEAR(base->State().pose.y, 0.0, 1e-9);
}

TEST(SimBaseTest, RefusesWhatItCannotDoNamingTheValue) {
  std::unique_ptr<Rig> rig = MakeRig();
  MobileBase* base = rig->base();
  const absl::Status far = base->DriveTo({100, 0, 0}, {}).status();
  EXPECT_EQ(far.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(far.message()), HasSubstr("100 m away"));
  EXPECT_EQ(base->DriveTo({NAN, 0, 0}, {}).status().code(), absl::StatusCode::kInvalidArgument);
  const absl::Status fast = base->DriveVelocity(3.0, 0, 0, {}).status();
  EXPECT_EQ(fast.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(fast.message()), HasSubstr("forward_mps 3"));
  EXPECT_EQ(base->DriveVelocity(0, 5.0, 0, {}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(base->DriveVelocity(0.1, 0, -1, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(base->State().pose.x, 0.0);  // nothing moved.
}

TEST(SimBaseTest, BadBaseConfigurationsNameTheKey) {
  // A sim base given in part is laid over the built-in cart (RigTest: a partly given section).
  std::unique_ptr<Rig> partial = MakeRig("base: {driver: sim}");
  ASSERT_NE(partial, nullptr);
  EXPECT_EQ(partial->base()->footprint().size(), 4u);
  EXPECT_THAT(std::string(RigError("base: {driver: sim, footprint: [[0, 0], [1, 0]]}").message()),
              HasSubstr("at least 3"));
  EXPECT_THAT(std::string(RigError("base: {driver: sim, max_speed: -1, footprint: [[0, 0], [1, "
                                   "0], [0, 1]]}")
                              .message()),
              HasSubstr("max_speed"));
  EXPECT_THAT(std::string(RigError("base: {driver: sim, odom_frame: base_link, footprint: [[0, "
                                   "0], [1, 0], [0, 1]]}")
                              .message()),
              HasSubstr("already a link"));
  EXPECT_THAT(std::string(RigError("base: {driver: warp}").message()), HasSubstr("warp"));
  // base: null is a robot without one.
  std::unique_ptr<Rig> fixed = MakeRig("base: null");
  ASSERT_NE(fixed, nullptr);
  EXPECT_EQ(fixed->base(), nullptr);
  EXPECT_EQ(fixed->model().link(fixed->model().root_link()).name, "base_link");
}

}  // namespace
}  // namespace designate::hardware
