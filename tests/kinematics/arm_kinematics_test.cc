#include "libs/kinematics/arm_kinematics.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <string>

#include "libs/robot_model/urdf_parser.h"
#include "tests/kinematics/robots.h"

namespace designate::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ArmKinematicsTest, ToolPoseMatchesTheRobotModelAndJacobianMatchesFiniteDifferences) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  for (const testing::ArmCase& arm_case : testing::SharedArms()) {
    const testing::LoadedArm loaded = testing::LoadArm(arm_case);
    const ArmKinematics& arm = loaded.arm;
    std::mt19937 rng(3);
    for (int sample = 0; sample < 50; ++sample) {
      const Eigen::VectorXd q = testing::RandomArmPositions(arm, rng);
      Eigen::Isometry3d X;
      Jacobian J(6, arm.num_joints());
      arm.CalcToolPoseAndJacobian(q, &X, &J);
      // The model's FK of the tip link agrees (the tool offset is identity here).
      Eigen::VectorXd q_model = loaded.model.DefaultPositions();
      ASSERT_TRUE(loaded.model
                      .SetNamedPositions(arm.joint_names(),
                                         std::vector<double>(q.data(), q.data() + q.size()),
                                         &q_model)
                      .ok());
      const Eigen::Isometry3d X_model =
          loaded.model.CalcRelativePose(loaded.chain.base_link, loaded.chain.tip_link, q_model);
      ASSERT_TRUE(X.isApprox(X_model, 1e-12)) << arm_case.urdf;
      const double h = 1e-7;
      for (int i = 0; i < arm.num_joints(); ++i) {
        Eigen::VectorXd q_plus = q;
        q_plus[i] += h;
        const Eigen::Isometry3d X_plus = arm.CalcToolPose(q_plus);
        const Eigen::Vector3d v = (X_plus.translation() - X.translation()) / h;
        const Eigen::AngleAxisd dR(X_plus.linear() * X.linear().transpose());
        const Eigen::Vector3d w = dR.angle() * dR.axis() / h;
        EXPECT_LT((v - J.col(i).head<3>()).norm(), 1e-5) << arm_case.urdf << " joint " << i;
        EXPECT_LT((w - J.col(i).tail<3>()).norm(), 1e-5) << arm_case.urdf << " joint " << i;
      }
    }
  }
}

TEST(ArmKinematicsTest, DistanceWrapsContinuousJointsOnly) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm jaco = testing::LoadArm(testing::SharedArms()[1]);
  const ArmKinematics& arm = jaco.arm;
  ASSERT_TRUE(arm.is_continuous(0));   // joint 1 is continuous,
  ASSERT_FALSE(arm.is_continuous(1));  // joint 2 is limited.
  Eigen::VectorXd a = Eigen::VectorXd::Constant(6, 1.0), b = a;
  a[0] = 3.0;
  b[0] = -3.0;  // continuous: the short way is 2 pi - 6 = 0.283 rad.
  EXPECT_NEAR(arm.Distance(a, b), 2 * kPi - 6.0, 1e-12);
  a = Eigen::VectorXd::Constant(6, 1.0), b = a;
  a[1] = 1.0;
  b[1] = 5.0;  // limited: 4 rad, not the 2.28 rad the other way round.
  EXPECT_NEAR(arm.Distance(a, b), 4.0, 1e-12);
}

TEST(ArmKinematicsTest, NearestEquivalentPicksTheTurnNearestTheCurrentJoints) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  const testing::LoadedArm ur5 = testing::LoadArm(testing::SharedArms()[0]);  // +-2 pi limits.
  const ArmKinematics& arm = ur5.arm;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6), current = Eigen::VectorXd::Zero(6);
  q[0] = -3.0;
  current[0] = 3.0;
  const Eigen::VectorXd nearest = arm.NearestEquivalent(q, current);
  EXPECT_NEAR(nearest[0], -3.0 + 2 * kPi, 1e-12);  // the same pose one turn up, 0.28 rad away.
  EXPECT_TRUE(arm.SameConfiguration(q, nearest, 1e-9));
  q[2] = 3.0;  // the elbow's limits are +-pi: no other turn fits, so it stays.
  current[2] = -3.0;
  EXPECT_NEAR(arm.NearestEquivalent(q, current)[2], 3.0, 1e-12);
}

}  // namespace
}  // namespace designate::kinematics

namespace designate::kinematics {
namespace {

// A chain with a prismatic joint and a mimic joint inside it: the mimic follows j1 at half speed.
constexpr char kSliderArm[] = R"(<robot name="slider">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0.2 0 0"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.3" velocity="0.2" effort="1"/></joint>
  <joint name="follower" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="1"/>
    <mimic joint="j1" multiplier="0.5" offset="0.1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="c"/><child link="tip"/><origin xyz="0.15 0 0"/></joint>
</robot>)";

TEST(ArmKinematicsTest, PrismaticAndMimicJointsInTheChain) {
  const robot_model::RobotModel model = *robot_model::ParseUrdf(kSliderArm);
  const ArmKinematics arm = *ArmKinematics::Create(
      model, *robot_model::GetChain(model, "base", "tip"), Eigen::Isometry3d::Identity());
  ASSERT_EQ(arm.num_joints(), 2);  // j1 and slide; the mimic follows j1.
  EXPECT_TRUE(arm.is_prismatic(1));
  std::mt19937 rng(11);
  for (int sample = 0; sample < 50; ++sample) {
    const Eigen::VectorXd q = testing::RandomArmPositions(arm, rng);
    Eigen::VectorXd q_model = model.DefaultPositions();
    ASSERT_TRUE(model.SetNamedPositions({"j1", "slide"}, {q[0], q[1]}, &q_model).ok());
    const Eigen::Isometry3d X_model = model.CalcLinkPose(*model.FindLink("tip"), q_model);
    Eigen::Isometry3d X;
    Jacobian J(6, 2);
    arm.CalcToolPoseAndJacobian(q, &X, &J);
    ASSERT_TRUE(X.isApprox(X_model, 1e-12));
    for (int i = 0; i < 2; ++i) {
      Eigen::VectorXd q_plus = q;
      q_plus[i] += 1e-7;
      const Eigen::Isometry3d X_plus = arm.CalcToolPose(q_plus);
      const Eigen::AngleAxisd dR(X_plus.linear() * X.linear().transpose());
      EXPECT_LT(((X_plus.translation() - X.translation()) / 1e-7 - J.col(i).head<3>()).norm(),
                1e-5);
      EXPECT_LT((dR.angle() * dR.axis() / 1e-7 - J.col(i).tail<3>()).norm(), 1e-5);
    }
  }
}

// The FK's fast paths (a joint axis along +-x, y or z turns two columns; an origin without a
// rotation only moves) agree with the model's FK on an arm of every kind of axis and origin.
TEST(ArmKinematicsTest, EveryKindOfAxisAndOriginMatchesTheRobotModel) {
  const std::string axes[] = {"1 0 0", "0 -1 0", "0 0 1", "0 0 -1", "0.6 0 0.8", "-1 0 0"};
  const std::string rpys[] = {"0 0 0",         "0.3 -0.2 0.1", "0 0 0",
                              "1.5707963 0 0", "0 0 0",        "0 0.4 0"};
  std::string urdf = "<robot name='axes'><link name='l0'/>";
  for (int i = 0; i < 6; ++i) {
    urdf += "<link name='l" + std::to_string(i + 1) + "'/><joint name='j" + std::to_string(i) +
            "' type='revolute'><parent link='l" + std::to_string(i) + "'/><child link='l" +
            std::to_string(i + 1) + "'/><origin xyz='0.1 0.02 0.2' rpy='" + rpys[i] +
            "'/><axis xyz='" + axes[i] + "'/><limit lower='-3' upper='3' effort='1' " +
            "velocity='1'/></joint>";
  }
  urdf += "</robot>";
  const robot_model::RobotModel model = *robot_model::ParseUrdf(urdf);
  const ArmKinematics arm = *ArmKinematics::Create(model, *robot_model::GetChain(model, "l0", "l6"),
                                                   Eigen::Isometry3d::Identity());
  std::mt19937 rng(17);
  for (int sample = 0; sample < 100; ++sample) {
    const Eigen::VectorXd q = testing::RandomArmPositions(arm, rng);
    Eigen::VectorXd q_model = model.DefaultPositions();
    ASSERT_TRUE(model
                    .SetNamedPositions(arm.joint_names(),
                                       std::vector<double>(q.data(), q.data() + q.size()), &q_model)
                    .ok());
    const Eigen::Isometry3d X_model = model.CalcLinkPose(*model.FindLink("l6"), q_model);
    Eigen::Isometry3d X_with_jacobian;
    Jacobian J(6, 6);
    arm.CalcToolPoseAndJacobian(q, &X_with_jacobian, &J);
    EXPECT_TRUE(arm.CalcToolPose(q).isApprox(X_model, 1e-12)) << "sample " << sample;
    EXPECT_TRUE(X_with_jacobian.isApprox(X_model, 1e-12)) << "sample " << sample;
  }
}

TEST(ArmKinematicsTest, MimicOfAJointOutsideTheChainIsRefused) {
  const robot_model::RobotModel model = *robot_model::ParseUrdf(kSliderArm);
  // From b down, the mimic's source j1 is above the chain.
  absl::StatusOr<ArmKinematics> arm = ArmKinematics::Create(
      model, *robot_model::GetChain(model, "b", "tip"), Eigen::Isometry3d::Identity());
  EXPECT_EQ(arm.status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace designate::kinematics
