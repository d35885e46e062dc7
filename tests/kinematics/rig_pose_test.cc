// The built-in simulated rig's stowed arm pose is collision-free, so plans can start from it.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "hardware_gateway/rig.h"
#include "libs/camera/camera_model.h"
#include "libs/kinematics/collision_checker.h"
#include "libs/robot_model/kinematic_chain.h"

namespace designate::kinematics {
namespace {

// Points of the arm past its elbow at `q` (every link's origin from the third movable one on,
// and the segments between them, thickened by 6 cm each way), in the model's root frame. The
// base and the shoulder stand where they are mounted whatever the pose; the upper arm leaves
// from there.
std::vector<Eigen::Vector3d> ArmPoints(const robot_model::RobotModel& model,
                                       const robot_model::KinematicChain& chain,
                                       const Eigen::VectorXd& q_model) {
  const std::vector<Eigen::Isometry3d> X_WL = model.CalcLinkPoses(q_model);
  std::vector<Eigen::Vector3d> origins;
  for (size_t k = 2; k < chain.movable_joints.size(); ++k) {
    origins.push_back(X_WL[model.joint(chain.movable_joints[k]).child_link].translation());
  }
  const int tip = model.joint(chain.joints.back()).child_link;
  origins.push_back(X_WL[tip].translation());
  std::vector<Eigen::Vector3d> points;
  for (size_t i = 0; i + 1 < origins.size(); ++i) {
    for (int k = 0; k <= 10; ++k) {
      const Eigen::Vector3d p = origins[i] + (origins[i + 1] - origins[i]) * (k / 10.0);
      for (const Eigen::Vector3d& d :
           {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.06, 0, 0), Eigen::Vector3d(-0.06, 0, 0),
            Eigen::Vector3d(0, 0.06, 0), Eigen::Vector3d(0, -0.06, 0), Eigen::Vector3d(0, 0, 0.06),
            Eigen::Vector3d(0, 0, -0.06)})
        points.push_back(p + d);
    }
  }
  return points;
}

// How many of the arm's points `camera` sees at `q_model`.
int SeenBy(const hardware::Rig& rig, const std::string& camera_id,
           const robot_model::KinematicChain& chain, const Eigen::VectorXd& q_model) {
  const hardware::Camera& camera = **rig.FindCamera(camera_id);
  const camera::CameraModel lens = *camera::CameraModel::Create(camera.calibration());
  const robot_model::RobotModel& model = rig.model();
  const Eigen::Isometry3d X_CW =
      model.CalcLinkPose(*model.FindLink(camera.frame_id()), q_model).inverse();
  int seen = 0;
  for (const Eigen::Vector3d& p_W : ArmPoints(model, chain, q_model)) {
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (p_C.z() <= 0.05) continue;
    const absl::StatusOr<Eigen::Vector2d> px = lens.Project(p_C);
    if (px.ok() && px->x() >= 0 && px->y() >= 0 && px->x() < camera.calibration().width &&
        px->y() < camera.calibration().height) {
      ++seen;
    }
  }
  return seen;
}

// The view ahead: the stowed arm hides nothing of what the mast and chassis cameras see, so an
// operator drives and designates through them.
TEST(RigPoseTest, TheStowedArmIsOutOfTheMastAndChassisCamerasViews) {
  absl::StatusOr<std::unique_ptr<hardware::Rig>> rig =
      hardware::BuildRig(YAML::Load("{time_scale: 0}"), "");
  ASSERT_TRUE(rig.ok()) << rig.status();
  const robot_model::KinematicChain chain =
      *robot_model::GetChain((*rig)->model(), "arm_base_link", "arm_end_effector");
  const Eigen::VectorXd q = (*rig)->joints().Get().positions;
  EXPECT_EQ(SeenBy(**rig, "mast_camera", chain, q), 0);
  EXPECT_EQ(SeenBy(**rig, "chassis_camera", chain, q), 0);
}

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
  // DESIGNATE_SEARCH_STOW=1: list collision-free poses no camera of the mast or chassis sees.
  if (getenv("DESIGNATE_SEARCH_STOW")) {
    for (double j1 = -3.1; j1 <= 3.1; j1 += 0.3)
      for (double j2 = -2.0; j2 <= 2.0; j2 += 0.2)
        for (double j3 = -2.6; j3 <= 2.6; j3 += 0.2)
          for (double j5 : {-1.5, 0.0, 1.5}) {
            Eigen::VectorXd c(6);
            c << j1, j2, j3, 0, j5, 0;
            if (checker->FindContact(c)) continue;
            Eigen::VectorXd full = q_model;
            for (int i = 0; i < arm.num_joints(); ++i)
              full[*(*rig)->joints().Index(arm.joint_names()[i])] = c[i];
            const int mast = SeenBy(**rig, "mast_camera", chain, full);
            const int chassis = SeenBy(**rig, "chassis_camera", chain, full);
            if (mast + chassis <= 10)
              std::printf("free, seen %d + %d: %.1f %.1f %.1f 0 %.1f 0\n", mast, chassis, j1, j2,
                          j3, j5);
          }
  }
}

}  // namespace
}  // namespace designate::kinematics
