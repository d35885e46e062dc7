// Property tests of forward kinematics over many random joint states of every shared robot.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/urdf_parser.h"
#include "tests/robot_model/test_chains.h"
#include "tests/support/shared_data.h"

namespace designate::robot_model {
namespace {

constexpr int kSamples = 300;

Eigen::VectorXd RandomPositions(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.num_positions());
  for (int i = 0; i < q.size(); ++i) {
    const JointLimits& lim = model.joint(model.position_joint_indices()[i]).limits;
    const double lo = std::isfinite(lim.lower) ? lim.lower : -std::numbers::pi;
    const double hi = std::isfinite(lim.upper) ? lim.upper : std::numbers::pi;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// Written independently of RobotModel::CalcJointTransform: Rodrigues' formula for revolute
// joints, a plain offset for prismatic ones, the mimic rule applied by hand.
Eigen::Isometry3d ReferenceJointTransform(const RobotModel& model, int j,
                                          const Eigen::VectorXd& q) {
  const Joint& joint = model.joint(j);
  double value = 0.0;
  if (joint.mimic) {
    const Joint& source = model.joint(joint.mimic->source_joint);
    value = joint.mimic->multiplier * q[source.position_index] + joint.mimic->offset;
  } else if (joint.position_index >= 0) {
    value = q[joint.position_index];
  }
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const Eigen::Vector3d k = joint.axis_J;
  if (joint.type == JointType::kRevolute || joint.type == JointType::kContinuous) {
    Eigen::Matrix3d K;
    K << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
    T.topLeftCorner<3, 3>() =
        Eigen::Matrix3d::Identity() + std::sin(value) * K + (1 - std::cos(value)) * K * K;
  } else if (joint.type == JointType::kPrismatic) {
    T.topRightCorner<3, 1>() = value * k;
  }
  return Eigen::Isometry3d(joint.X_PJ.matrix() * T);
}

class FkPropertyTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() != "planar_arm") DESIGNATE_SKIP_WITHOUT_SHARED("robots/" + GetParam());
  }
  RobotModel Load() const {
    if (GetParam() == "planar_arm") return *ParseUrdf(testing::kPlanarArmUrdf);
    absl::StatusOr<RobotModel> model = LoadUrdfFile(testing::SharedRobot(GetParam()));
    EXPECT_TRUE(model.ok()) << model.status();
    return *std::move(model);
  }
};

TEST_P(FkPropertyTest, EveryLinkPoseIsRigidAndInvertible) {
  const RobotModel model = Load();
  std::mt19937 rng(20261213);
  for (int sample = 0; sample < kSamples; ++sample) {
    const Eigen::VectorXd q = RandomPositions(model, rng);
    for (const Eigen::Isometry3d& X : model.CalcLinkPoses(q)) {
      EXPECT_TRUE((X * X.inverse()).matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12));
      EXPECT_TRUE(
          (X.linear().transpose() * X.linear()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
      EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
    }
  }
}

TEST_P(FkPropertyTest, ChainPoseIsTheProductOfItsJointTransforms) {
  const RobotModel model = Load();
  std::vector<std::vector<int>> chains;  // joints from the root to each link.
  for (const Link& link : model.links()) {
    absl::StatusOr<KinematicChain> chain =
        GetChain(model, model.link(model.root_link()).name, link.name);
    ASSERT_TRUE(chain.ok()) << chain.status();
    chains.push_back(chain->joints);
  }
  std::mt19937 rng(7);
  for (int sample = 0; sample < kSamples; ++sample) {
    const Eigen::VectorXd q = RandomPositions(model, rng);
    const std::vector<Eigen::Isometry3d> X_RL = model.CalcLinkPoses(q);
    for (int link = 0; link < static_cast<int>(model.links().size()); ++link) {
      Eigen::Isometry3d product = Eigen::Isometry3d::Identity();
      for (int j : chains[link]) product = product * ReferenceJointTransform(model, j, q);
      ASSERT_TRUE(X_RL[link].isApprox(product, 1e-10)) << model.link(link).name;
      ASSERT_TRUE(model.CalcLinkPose(link, q).isApprox(product, 1e-10)) << model.link(link).name;
    }
  }
}

TEST_P(FkPropertyTest, RelativePosesCancel) {
  const RobotModel model = Load();
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(model.links().size()) - 1);
  for (int sample = 0; sample < kSamples; ++sample) {
    const Eigen::VectorXd q = RandomPositions(model, rng);
    const int a = pick(rng), b = pick(rng), c = pick(rng);
    const Eigen::Isometry3d X_AC =
        model.CalcRelativePose(a, b, q) * model.CalcRelativePose(b, c, q);
    ASSERT_TRUE(X_AC.isApprox(model.CalcRelativePose(a, c, q), 1e-10));
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, FkPropertyTest,
                         ::testing::Values("planar_arm", "ur5.urdf", "kinova_jaco_j2n6s300.urdf",
                                           "franka_panda_franka_description.urdf",
                                           "kuka_iiwa14_drake_primitive_collision.urdf"),
                         [](const auto& param_info) {
                           std::string name =
                               param_info.param.substr(0, param_info.param.find('.'));
                           for (char& c : name) c = std::isalnum(c) ? c : '_';
                           return name;
                         });

}  // namespace
}  // namespace designate::robot_model
