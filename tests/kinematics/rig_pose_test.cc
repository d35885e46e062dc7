// The built-in simulated rig's stowed arm pose is collision-free, so plans can start from it.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "hardware_gateway/rig.h"
#include "libs/kinematics/collision_checker.h"
#include "libs/robot_model/kinematic_chain.h"

namespace designate::kinematics {
namespace {

TEST(RigPoseTest, TheBuiltInRigStartsCollisionFree) {
  absl::StatusOr<std::unique_ptr<hardware::Rig>> rig =
      hardware::BuildRig(YAML::Load("{time_scale: 0}"), "");
  ASSERT_TRUE(rig.ok()) << rig.status();
  const robot_model::RobotModel& model = (*rig)->model();
  const robot_model::KinematicChain chain =
      *robot_model::GetChain(model, "arm_base_link", "arm_end_effector");
  const ArmKinematics arm = *ArmKinematics::Create(model, chain, Eigen::Isometry3d::Identity());
  const Eigen::VectorXd q_model = (*rig)->joints().Get().positions;
  std::unique_ptr<CollisionChecker> checker =
      *CollisionChecker::Create(model, chain, arm, q_model, {});
  Eigen::VectorXd q(arm.num_joints());
  for (int i = 0; i < arm.num_joints(); ++i)
    q[i] = q_model[*(*rig)->joints().Index(arm.joint_names()[i])];
  const std::optional<Contact> contact = checker->FindContact(q);
  EXPECT_FALSE(contact.has_value()) << contact->Describe();
  if (getenv("DESIGNATE_SEARCH_STOW")) {
    for (double j1 : {-2.4, -2.0, -1.6})
      for (double j2 : {1.2, 1.5, 1.7, 2.0})
        for (double j3 : {2.0, 2.3, 2.6})
          for (double j5 : {-1.5, -0.8, 0.0, 0.8, 1.5}) {
            Eigen::VectorXd c(6);
            c << j1, j2, j3, 0, j5, 0;
            if (!checker->FindContact(c))
              std::printf("free: %.1f %.1f %.1f 0 %.1f 0\n", j1, j2, j3, j5);
          }
  }
}

}  // namespace
}  // namespace designate::kinematics
