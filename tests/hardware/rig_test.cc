#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "hardware_gateway/sim/motion_profile.h"
#include "libs/robot_model/look_at.h"
#include "tests/hardware/rig_fixture.h"

namespace designate::hardware {
namespace {

using ::testing::HasSubstr;
using testing::MakeRig;
using testing::RigError;

TEST(RigTest, TheBuiltInRigHasItsDevicesAndChains) {
  std::unique_ptr<Rig> rig = MakeRig();
  ASSERT_NE(rig, nullptr);
  const RigDescription& d = rig->description();
  EXPECT_EQ(d.arm_base_link, "arm_base_link");
  EXPECT_EQ(d.arm_joint_names.size(), 6u);
  EXPECT_THAT(d.ptu_joint_names, ::testing::ElementsAre("ptu_pan", "ptu_tilt"));
  EXPECT_EQ(rig->devices().size(), 7u);  // PTU, arm, base, lidar, three cameras.
  ASSERT_NE(rig->base(), nullptr);
  EXPECT_EQ(d.base.odom_frame, "odom");
  EXPECT_EQ(rig->model().link(rig->model().root_link()).name, "odom");
  EXPECT_EQ(rig->cameras().size(), 3u);
  EXPECT_EQ((*rig->FindCamera(""))->id(), "mast_camera");
  EXPECT_EQ(rig->FindCamera("nose_camera").status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(rig->FindCamera("nose_camera").status().message()),
              HasSubstr("mast_camera"));
  EXPECT_EQ(d.end_effector.pitch_method, 2);
  EXPECT_EQ(d.end_effector.tip_link, "arm_end_effector");
}

// A section given in part is laid over the built-in one: what it leaves out keeps its
// documented default. A device section with another driver, or null, replaces it.
TEST(RigTest, APartlyGivenSectionKeepsTheBuiltInValuesItLeavesOut) {
  std::unique_ptr<Rig> rig = MakeRig(
      "robot: {static_transforms: [{parent: base_link, child: extra_frame, xyz: [0, 0, 1]}]}\n"
      "base: {max_speed: 0.3}\n"
      "end_effector: {pitch_value: 0.5}");
  ASSERT_NE(rig, nullptr);
  const RigDescription& d = rig->description();
  EXPECT_EQ(d.arm_tip_link, "arm_end_effector");
  EXPECT_EQ(d.arm_joint_names.size(), 6u);
  EXPECT_TRUE(rig->model().HasLink("extra_frame"));
  ASSERT_NE(rig->base(), nullptr);
  EXPECT_DOUBLE_EQ(rig->base()->limits().max_speed_mps, 0.3);
  EXPECT_EQ(rig->base()->footprint().size(), 4u);  // the built-in cart's.
  EXPECT_EQ(d.end_effector.pitch_method, 2);
  EXPECT_DOUBLE_EQ(d.end_effector.pitch_value, 0.5);
  EXPECT_EQ(MakeRig("base: null")->base(), nullptr);
}

TEST(RigTest, BadConfigurationsNameTheKeyOrFile) {
  struct Case {
    const char* yaml;
    absl::StatusCode code;
    const char* message;
  } cases[] = {
      {"time_scal: 0", absl::StatusCode::kInvalidArgument, "unknown key 'time_scal'"},
      {"time_scale: 2", absl::StatusCode::kInvalidArgument, "time_scale: must be in [0, 1]"},
      {"scene: /nonexistent/scene.yaml", absl::StatusCode::kNotFound, "/nonexistent/scene.yaml"},
      {"arm: {driver: warp}", absl::StatusCode::kInvalidArgument,
       "unknown arm driver 'warp' (available: sim)"},
      {"cameras: [{id: c, driver: sim, frame_id: no_such_link}]",
       absl::StatusCode::kInvalidArgument, "cameras[0].frame_id: 'no_such_link' is not a link"},
      {"cameras: [{id: c, driver: sim, frame_id: base_link, fx: -3}]",
       absl::StatusCode::kInvalidArgument, "cameras[0].fx: must be > 0"},
      {"cameras: [{id: c, driver: sim, frame_id: base_link}, {id: c, driver: sim, frame_id: "
       "base_link}]",
       absl::StatusCode::kInvalidArgument, "device id 'c' repeats"},
      {"robot: {urdf_file: /nonexistent/robot.urdf, arm_tip_link: x}", absl::StatusCode::kNotFound,
       "/nonexistent/robot.urdf"},
      {"robot: {arm_tip_link: arm_end_effector, initial_joint_state: {arm_joint_2: 9}}",
       absl::StatusCode::kInvalidArgument, "joint 'arm_joint_2' at 9 is outside its limits"},
      {"robot: {arm_tip_link: arm_end_effector, initial_joint_state: {elbow: 1}}",
       absl::StatusCode::kInvalidArgument, "elbow"},
      {"pan_tilt: {driver: sim, pan_joint: arm_joint_1, tilt_joint: nope}",
       absl::StatusCode::kInvalidArgument, "tilt_joint"},
      {"end_effector: {pitch_method: 3}", absl::StatusCode::kInvalidArgument,
       "pitch_method: must be 1 or 2"},
  };
  for (const Case& c : cases) {
    const absl::Status status = RigError(c.yaml);
    EXPECT_EQ(status.code(), c.code) << c.yaml << ": " << status;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message)) << c.yaml;
  }
}

ArmTrajectory MoveJoint(const std::string& joint, double from, double to, double seconds) {
  ArmTrajectory t;
  t.joint_names = {joint};
  for (int i = 1; i <= 4; ++i) {
    t.times_s.push_back(seconds * i / 4);
    t.positions.push_back(Eigen::VectorXd::Constant(1, from + (to - from) * i / 4));
  }
  return t;
}

double Position(Rig& rig, const std::string& joint) {
  return rig.joints().Get().positions[*rig.joints().Index(joint)];
}

TEST(RigTest, ATrajectoryReachesItsGoal) {
  std::unique_ptr<Rig> rig = MakeRig();
  const double start = Position(*rig, "arm_joint_2");
  int ticks = 0;
  double last_fraction = 0;
  const absl::Status status = rig->arm()->Execute(MoveJoint("arm_joint_2", start, start - 0.5, 1.0),
                                                  [&](const ArmProgress& p) {
                                                    ++ticks;
                                                    EXPECT_GE(p.fraction, last_fraction);
                                                    last_fraction = p.fraction;
                                                    return true;
                                                  });
  ASSERT_TRUE(status.ok()) << status;
  EXPECT_NEAR(Position(*rig, "arm_joint_2"), start - 0.5, 1e-12);
  EXPECT_EQ(ticks, 100);  // 1 s at the 10 ms control period.
  EXPECT_DOUBLE_EQ(last_fraction, 1.0);
  EXPECT_FALSE(rig->arm()->moving());
}

TEST(RigTest, TrajectoriesOutsideLimitsOrTooFastAreRefusedAndNothingMoves) {
  std::unique_ptr<Rig> rig = MakeRig();
  const double j2 = Position(*rig, "arm_joint_2");
  struct Case {
    ArmTrajectory trajectory;
    const char* message;
  } cases[] = {
      {MoveJoint("arm_joint_2", j2, 3.0, 10.0), "is outside its limits [-2.35, 2.35]"},
      // A radian toward the middle of the joint's range in half a second: 2 rad/s.
      {MoveJoint("arm_joint_2", j2, j2 + (j2 < 0 ? 1.0 : -1.0), 0.5),
       "joint 'arm_joint_2' moves at 2"},
      {MoveJoint("ptu_pan", 0, 0.1, 1.0), "'ptu_pan' is not a joint of arm"},
      {ArmTrajectory{{"arm_joint_3"}, {0.0}, {Eigen::VectorXd::Constant(1, 0.0)}},
       "away from where the arm is"},
      {ArmTrajectory{{"arm_joint_3"},
                     {1.0, 0.5},
                     {Eigen::VectorXd::Constant(1, 2.6), Eigen::VectorXd::Constant(1, 2.6)}},
       "must be >= 0 and after the previous point's"},
      {ArmTrajectory{{"arm_joint_3"}, {}, {}}, "no points"},
  };
  const JointSnapshot before = rig->joints().Get();
  for (const Case& c : cases) {
    const absl::Status status =
        rig->arm()->Execute(c.trajectory, [](const ArmProgress&) { return true; });
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.message << ": " << status;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.message));
  }
  EXPECT_EQ(rig->joints().Get().positions, before.positions);
}

// Stop, seen by the arm at its next control period: no step follows it.
TEST(RigTest, StopHaltsTheArmWithinOneControlPeriodAndMotionWaitsForResume) {
  std::unique_ptr<Rig> rig = MakeRig();
  const double start = Position(*rig, "arm_joint_2");
  int ticks = 0, ticks_after_stop = 0;
  double stopped_at = 0;
  const absl::Status status = rig->arm()->Execute(MoveJoint("arm_joint_2", start, start - 0.5, 1.0),
                                                  [&](const ArmProgress&) {
                                                    if (rig->gate().stopped()) ++ticks_after_stop;
                                                    if (++ticks == 30) {
                                                      rig->gate().Stop("test");
                                                      stopped_at = Position(*rig, "arm_joint_2");
                                                    }
                                                    return true;
                                                  });
  EXPECT_EQ(status.code(), absl::StatusCode::kAborted) << status;
  EXPECT_EQ(ticks_after_stop, 0);
  EXPECT_EQ(Position(*rig, "arm_joint_2"), stopped_at);
  EXPECT_EQ(rig->joints().Get().velocities.norm(), 0.0);
  const ArmTrajectory again = MoveJoint("arm_joint_2", stopped_at, stopped_at + 0.1, 1.0);
  EXPECT_EQ(rig->arm()->Execute(again, [](const ArmProgress&) { return true; }).code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(rig->pan_tilt()->MoveTo(0.1, 0.1).status().code(),
            absl::StatusCode::kFailedPrecondition);
  rig->gate().Resume();
  EXPECT_TRUE(rig->arm()->Execute(again, [](const ArmProgress&) { return true; }).ok());
}

TEST(RigTest, AClientThatGoesAwayStopsTheArmAtOnce) {
  std::unique_ptr<Rig> rig = MakeRig();
  const double start = Position(*rig, "arm_joint_2");
  int ticks = 0;
  const absl::Status status = rig->arm()->Execute(MoveJoint("arm_joint_2", start, start - 0.5, 1.0),
                                                  [&](const ArmProgress&) { return ++ticks < 10; });
  EXPECT_EQ(status.code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(ticks, 10);
  EXPECT_NEAR(Position(*rig, "arm_joint_2"), start - 0.05, 1e-9);  // 10 of 100 steps.
  EXPECT_FALSE(rig->arm()->moving());
}

TEST(RigTest, ThePanTiltUnitMovesWithinItsLimitsInTrapezoidTime) {
  std::unique_ptr<Rig> rig = MakeRig();
  PanTilt& ptu = *rig->pan_tilt();
  const PanTiltState start = ptu.State();
  const int64_t t0 = rig->clock().NowNs();
  absl::StatusOr<double> seconds = ptu.MoveTo(1.0, 0.6);
  ASSERT_TRUE(seconds.ok()) << seconds.status();
  const double expected = std::max(TrapezoidProfile(start.pan, 1.0, 2.0, 4.0).duration(),
                                   TrapezoidProfile(start.tilt, 0.6, 2.0, 4.0).duration());
  EXPECT_NEAR(*seconds, expected, 1e-9);
  EXPECT_GE((rig->clock().NowNs() - t0) * 1e-9,
            expected - 1e-6);  // device time passed on the clock.
  EXPECT_NEAR(ptu.State().pan, 1.0, 1e-12);
  EXPECT_NEAR(ptu.State().tilt, 0.6, 1e-12);
  const absl::Status too_far = ptu.MoveTo(0.0, 1.2).status();
  EXPECT_EQ(too_far.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(too_far.message()), HasSubstr("tilt 1.2 rad is outside the limits"));
}

// Property: for points around the rig, the solved angles put the lidar's boresight through them.
TEST(RigTest, LookAtPutsTheBoresightThroughThePoint) {
  std::unique_ptr<Rig> rig = MakeRig();
  const robot_model::RobotModel& model = rig->model();
  const int pan = *rig->joints().Index("ptu_pan"), tilt = *rig->joints().Index("ptu_tilt");
  const int lidar = *model.FindLink("lidar_link");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0.8, 4.0), y(-2.0, 2.0), z(-0.2, 1.2);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d p_W(x(rng), y(rng), z(rng));
    absl::StatusOr<robot_model::LookAtAngles> angles =
        robot_model::SolveLookAt(model, rig->joints().Get().positions, pan, tilt, lidar, p_W);
    ASSERT_TRUE(angles.ok()) << angles.status() << " for " << p_W.transpose();
    Eigen::VectorXd q = rig->joints().Get().positions;
    q[pan] = angles->pan;
    q[tilt] = angles->tilt;
    const Eigen::Isometry3d X_WS = model.CalcLinkPose(lidar, q);
    const Eigen::Vector3d p_S = X_WS.inverse() * p_W;
    EXPECT_GT(p_S.x(), 0);
    EXPECT_LT(p_S.tail<2>().norm(), 1e-3 * p_S.x());
  }
}

}  // namespace
}  // namespace designate::hardware
