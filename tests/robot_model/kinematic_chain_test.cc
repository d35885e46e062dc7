#include "libs/robot_model/kinematic_chain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "libs/robot_model/urdf_parser.h"
#include "tests/robot_model/test_chains.h"
#include "tests/support/shared_data.h"

namespace designate::robot_model {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> JointNames(const RobotModel& model, const std::vector<int>& joints) {
  std::vector<std::string> names;
  for (int j : joints) names.push_back(model.joint(j).name);
  return names;
}

TEST(KinematicChainTest, ChainRunsBaseToTipWithFixedJoints) {
  RobotModel model = *ParseUrdf(testing::kPlanarArmUrdf);
  absl::StatusOr<KinematicChain> chain = GetChain(model, "base", "tool");
  ASSERT_TRUE(chain.ok()) << chain.status();
  EXPECT_THAT(JointNames(model, chain->joints),
              ::testing::ElementsAre("j1", "j2", "slide", "tool_mount"));
  EXPECT_THAT(JointNames(model, chain->movable_joints),
              ::testing::ElementsAre("j1", "j2", "slide"));
}

TEST(KinematicChainTest, TipNotBelowBaseAndUnknownLinksAreInvalidArguments) {
  RobotModel model = *ParseUrdf(testing::kPlanarArmUrdf);
  absl::StatusOr<KinematicChain> sideways = GetChain(model, "tool", "follower_link");
  EXPECT_EQ(sideways.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(sideways.status().message(), HasSubstr("is not below base link 'tool'"));
  absl::StatusOr<KinematicChain> upside_down = GetChain(model, "hand", "base");
  EXPECT_EQ(upside_down.status().code(), absl::StatusCode::kInvalidArgument);
  absl::StatusOr<KinematicChain> unknown = GetChain(model, "base", "gripper");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.status().message(), HasSubstr("tip link 'gripper'"));
}

TEST(KinematicChainTest, ChainWithoutMovableJointsHasNoWorkspace) {
  RobotModel model = *ParseUrdf(testing::kPlanarArmUrdf);
  KinematicChain chain = *GetChain(model, "hand", "tool");
  EXPECT_EQ(CalcWorkspaceSphere(model, chain).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

TEST(WorkspaceSphereTest, PlanarArmReachIncludesThePrismaticStroke) {
  RobotModel model = *ParseUrdf(testing::kPlanarArmUrdf);
  WorkspaceSphere sphere = *CalcWorkspaceSphere(model, *GetChain(model, "base", "tool"));
  // Centre: j1's origin. Reach: 1 (j2) + 0.5 (slide) + 0.2 (slide stroke) + 0.1 (tool mount).
  EXPECT_TRUE(sphere.p_BoC_B.isApprox(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_NEAR(sphere.radius, 1.8, 1e-12);
  EXPECT_EQ(model.joint(sphere.lowest_joint).name, "j1");
}

TEST(WorkspaceSphereTest, JacoRadiusMatchesAHandSumOfItsJointOrigins) {
  DESIGNATE_SKIP_WITHOUT_SHARED("robots");
  RobotModel model = *LoadUrdfFile(testing::SharedRobot("kinova_jaco_j2n6s300.urdf"));
  WorkspaceSphere sphere =
      *CalcWorkspaceSphere(model, *GetChain(model, "j2n6s300_link_base", "j2n6s300_end_effector"));
  // Origins of joints 2..6 and the end-effector joint, from the URDF's <origin xyz>:
  const double hand_sum = std::hypot(0.0016, 0.11875) + 0.410 + std::hypot(0.2073, 0.0114) +
                          std::hypot(0.03703, 0.06414) + std::hypot(0.03703, 0.06414) + 0.1600;
  EXPECT_NEAR(sphere.radius, hand_sum, 1e-12);
  EXPECT_NEAR(sphere.radius, 1.0445, 1e-4);
  // Centre: joint 1's origin, 0.15675 m above the base.
  EXPECT_TRUE(sphere.p_BoC_B.isApprox(Eigen::Vector3d(0, 0, 0.15675)));
  EXPECT_EQ(model.joint(sphere.lowest_joint).name, "j2n6s300_joint_1");
}

}  // namespace
}  // namespace designate::robot_model
