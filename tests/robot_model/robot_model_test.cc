#include "libs/robot_model/robot_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "libs/robot_model/urdf_parser.h"
#include "tests/robot_model/test_chains.h"

namespace designate::robot_model {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

class PlanarArmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<RobotModel> model = ParseUrdf(testing::kPlanarArmUrdf);
    ASSERT_TRUE(model.ok()) << model.status();
    model_ = std::make_unique<RobotModel>(*std::move(model));
  }

  Eigen::VectorXd Positions(double j1, double j2, double slide, double spin) const {
    Eigen::VectorXd q = model_->DefaultPositions();
    EXPECT_TRUE(
        model_->SetNamedPositions({"j1", "j2", "slide", "spin"}, {j1, j2, slide, spin}, &q).ok());
    return q;
  }

  Eigen::Isometry3d Pose(const char* link, const Eigen::VectorXd& q) const {
    return model_->CalcLinkPose(*model_->FindLink(link), q);
  }

  std::unique_ptr<RobotModel> model_;
};

TEST_F(PlanarArmTest, ActuatedJointsRunBaseToTipAndSkipFixedAndMimicJoints) {
  EXPECT_EQ(model_->name(), "test_arm");
  EXPECT_EQ(model_->link(model_->root_link()).name, "base");
  EXPECT_THAT(model_->PositionNames(), ElementsAre("j1", "j2", "slide", "spin"));
  EXPECT_EQ(model_->links().size(), 7u);
  EXPECT_EQ(model_->joints().size(), 6u);
}

TEST_F(PlanarArmTest, ForwardKinematicsMatchesHandComputedPoses) {
  // j1 = 90 deg turns the arm to +y; the slide adds 0.1 m; the tool mount adds 0.1 m and 90 deg.
  const Eigen::Isometry3d X_BaseTool = Pose("tool", Positions(kPi / 2, 0, 0.1, 0));
  EXPECT_TRUE(X_BaseTool.translation().isApprox(Eigen::Vector3d(0, 1.7, 0.5), 1e-12));
  EXPECT_TRUE(X_BaseTool.linear().isApprox(
      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));

  // j2 = -90 deg about y points the forearm straight up.
  const Eigen::Isometry3d X_BaseTool2 = Pose("tool", Positions(0, -kPi / 2, 0.2, 0));
  EXPECT_TRUE(X_BaseTool2.translation().isApprox(Eigen::Vector3d(1, 0, 1.3), 1e-12));
  // Worked by hand: the hand frame is Ry(-90 deg) (x up, z towards -x of the base); the tool
  // mount turns it 90 deg about the hand's z, so the tool's x is the hand's y and its y the
  // hand's -x.
  Eigen::Matrix3d R_expected;
  R_expected.col(0) = Eigen::Vector3d(0, 1, 0);
  R_expected.col(1) = Eigen::Vector3d(0, 0, -1);
  R_expected.col(2) = Eigen::Vector3d(-1, 0, 0);
  EXPECT_TRUE(X_BaseTool2.linear().isApprox(R_expected, 1e-12)) << X_BaseTool2.linear();
}

TEST_F(PlanarArmTest, MimicJointFollowsItsSource) {
  const Eigen::VectorXd q = Positions(0.3, 0, 0, 0);
  const int follower = *model_->FindJoint("follower");
  EXPECT_NEAR(model_->JointPosition(follower, q), 2 * 0.3 + 0.1, 1e-15);
  const Eigen::Isometry3d X = Pose("follower_link", q);
  EXPECT_TRUE(X.linear().isApprox(
      Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
}

TEST_F(PlanarArmTest, LimitsAreRead) {
  const Joint& j1 = model_->joint(*model_->FindJoint("j1"));
  EXPECT_EQ(j1.type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(j1.limits.lower, -2);
  EXPECT_DOUBLE_EQ(j1.limits.upper, 2);
  EXPECT_DOUBLE_EQ(j1.limits.velocity, 1.5);
  const Joint& slide = model_->joint(*model_->FindJoint("slide"));
  EXPECT_EQ(slide.type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(slide.limits.upper, 0.2);
  EXPECT_DOUBLE_EQ(slide.limits.velocity, 0.1);
  const Joint& spin = model_->joint(*model_->FindJoint("spin"));
  EXPECT_EQ(spin.type, JointType::kContinuous);
  EXPECT_TRUE(std::isinf(spin.limits.lower) && std::isinf(spin.limits.upper));
  EXPECT_DOUBLE_EQ(spin.limits.velocity, 3);
}

TEST_F(PlanarArmTest, DefaultPositionsAreZeroClampedIntoLimits) {
  // slide's range is [0, 0.2]; every other joint admits 0.
  EXPECT_TRUE(model_->DefaultPositions().isZero());
  EXPECT_TRUE(model_->ValidatePositions(model_->DefaultPositions()).ok());
}

TEST_F(PlanarArmTest, BadPositionsAreRejectedAndLeaveTheVectorUnchanged) {
  Eigen::VectorXd q = model_->DefaultPositions();
  const Eigen::VectorXd before = q;
  absl::Status unknown = model_->SetNamedPositions({"j1", "elbow"}, {1.0, 2.0}, &q);
  EXPECT_EQ(unknown.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(unknown.message(), HasSubstr("elbow"));
  EXPECT_EQ(model_->SetNamedPositions({"j1"}, {NAN}, &q).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(model_->SetNamedPositions({"follower"}, {1.0}, &q).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(model_->SetNamedPositions({"tool_mount"}, {1.0}, &q).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(model_->SetNamedPositions({"j1", "j2"}, {1.0}, &q).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(q, before);
  EXPECT_EQ(model_->ValidatePositions(Eigen::VectorXd::Zero(3)).code(),
            absl::StatusCode::kInvalidArgument);
  Eigen::VectorXd with_nan = before;
  with_nan[1] = INFINITY;
  absl::Status bad = model_->ValidatePositions(with_nan);
  EXPECT_THAT(bad.message(), HasSubstr("j2"));
}

TEST_F(PlanarArmTest, RelativePoseComposes) {
  const Eigen::VectorXd q = Positions(0.4, -0.3, 0.05, 1.0);
  const int upper = *model_->FindLink("upper"), tool = *model_->FindLink("tool");
  const Eigen::Isometry3d X_UT = model_->CalcRelativePose(upper, tool, q);
  EXPECT_TRUE((Pose("upper", q) * X_UT).isApprox(Pose("tool", q), 1e-12));
}

TEST(RobotModelCreateTest, RejectsStructuralErrorsByName) {
  auto link = [](const char* name) {
    Link l;
    l.name = name;
    return l;
  };
  auto joint = [](const char* name, int parent, int child) {
    Joint j;
    j.name = name;
    j.type = JointType::kFixed;
    j.parent_link = parent;
    j.child_link = child;
    return j;
  };
  auto duplicate = RobotModel::Create("r", {link("a"), link("a")}, {});
  EXPECT_EQ(duplicate.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(duplicate.status().message(), HasSubstr("'a' is declared twice"));

  auto two_roots = RobotModel::Create("r", {link("a"), link("b")}, {});
  EXPECT_THAT(two_roots.status().message(), HasSubstr("more than one root link: a, b"));

  auto cycle = RobotModel::Create("r", {link("a"), link("b"), link("c")},
                                  {joint("ab", 0, 1), joint("bc", 1, 2), joint("cb", 2, 1)});
  EXPECT_THAT(cycle.status().message(), HasSubstr("link 'b' is the child of two joints"));

  auto loop =
      RobotModel::Create("r", {link("a"), link("b")}, {joint("ab", 0, 1), joint("ba", 1, 0)});
  EXPECT_THAT(loop.status().message(), HasSubstr("no root link"));

  auto island = RobotModel::Create("r", {link("root"), link("b"), link("c")},
                                   {joint("bc", 1, 2), joint("cb", 2, 1)});
  EXPECT_EQ(island.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(island.status().message(), HasSubstr("cycle through links b, c"));

  Joint zero_axis = joint("spin", 0, 1);
  zero_axis.type = JointType::kRevolute;
  zero_axis.axis_J = Eigen::Vector3d::Zero();
  auto axis = RobotModel::Create("r", {link("a"), link("b")}, {zero_axis});
  EXPECT_THAT(axis.status().message(), HasSubstr("axis must be finite and non-zero"));

  Joint inverted = joint("j", 0, 1);
  inverted.type = JointType::kRevolute;
  inverted.limits.lower = 1;
  inverted.limits.upper = -1;
  auto limits = RobotModel::Create("r", {link("a"), link("b")}, {inverted});
  EXPECT_THAT(limits.status().message(), HasSubstr("lower limit 1 exceeds upper limit -1"));

  Joint mimic_fixed = joint("m", 0, 2);
  mimic_fixed.type = JointType::kRevolute;
  mimic_fixed.mimic = Mimic{0, 1, 0};
  auto mimic =
      RobotModel::Create("r", {link("a"), link("b"), link("c")}, {joint("f", 0, 1), mimic_fixed});
  EXPECT_THAT(mimic.status().message(), HasSubstr("mimics fixed joint 'f'"));
}

}  // namespace
}  // namespace designate::robot_model
