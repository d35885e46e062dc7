#include "libs/robot_model/transform_buffer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "libs/geometry/rigid_transform.h"
#include "libs/robot_model/urdf_parser.h"
#include "tests/robot_model/test_chains.h"

namespace designate::robot_model {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;
constexpr int64_t kSecond = 1'000'000'000;
constexpr int64_t kT0 = 1'700'000'000 * kSecond;

class TransformBufferTest : public ::testing::Test {
 protected:
  void SetUp() override { buffer_ = *TransformBuffer::Create(*ParseUrdf(testing::kPlanarArmUrdf)); }
  Eigen::Vector3d ToolPosition(int64_t t) {
    absl::StatusOr<Eigen::Isometry3d> X = buffer_->LookupTransform("base", "tool", t);
    EXPECT_TRUE(X.ok()) << X.status();
    return X.ok() ? Eigen::Vector3d(X->translation()) : Eigen::Vector3d::Constant(NAN);
  }
  int PositionIndex(const char* joint) const {
    return buffer_->model().joint(*buffer_->model().FindJoint(joint)).position_index;
  }
  std::unique_ptr<TransformBuffer> buffer_;
};

TEST_F(TransformBufferTest, InterpolatesJointsBetweenStates) {
  ASSERT_TRUE(buffer_->AddJointState(kT0, {"j1"}, {0.0}).ok());
  ASSERT_TRUE(buffer_->AddJointState(kT0 + kSecond, {"j1"}, {kPi / 2}).ok());
  // Halfway, j1 = 45 deg: the tool (1.6 m out at slide 0) sits at 45 deg in the base's xy plane.
  const Eigen::Vector3d p = ToolPosition(kT0 + kSecond / 2);
  EXPECT_TRUE(
      p.isApprox(Eigen::Vector3d(1.6 * std::cos(kPi / 4), 1.6 * std::sin(kPi / 4), 0.5), 1e-9))
      << p.transpose();
  EXPECT_TRUE(ToolPosition(kT0).isApprox(Eigen::Vector3d(1.6, 0, 0.5), 1e-12));
  EXPECT_TRUE(ToolPosition(0).isApprox(Eigen::Vector3d(0, 1.6, 0.5), 1e-12));  // 0 = newest.
}

TEST_F(TransformBufferTest, ContinuousJointsInterpolateTheShortWayRound) {
  ASSERT_TRUE(buffer_->AddJointState(kT0, {"spin"}, {kPi - 0.1}).ok());
  ASSERT_TRUE(buffer_->AddJointState(kT0 + kSecond, {"spin"}, {-kPi + 0.1}).ok());
  const Eigen::VectorXd q = *buffer_->PositionsAt(kT0 + kSecond / 2);
  const int spin = PositionIndex("spin");
  EXPECT_NEAR(std::abs(q[spin]), kPi, 1e-9);  // through +-pi, not through 0.
}

TEST_F(TransformBufferTest, PartialStatesKeepTheOtherJoints) {
  ASSERT_TRUE(buffer_->AddJointState(kT0, {"j1", "j2"}, {0.5, 0.25}).ok());
  ASSERT_TRUE(buffer_->AddJointState(kT0 + 10, {"slide"}, {0.1}).ok());
  const Eigen::VectorXd q = *buffer_->PositionsAt(0);
  EXPECT_DOUBLE_EQ(q[PositionIndex("j1")], 0.5);
  EXPECT_DOUBLE_EQ(q[PositionIndex("j2")], 0.25);
  EXPECT_DOUBLE_EQ(q[PositionIndex("slide")], 0.1);
}

TEST_F(TransformBufferTest, TimesOutsideTheHistoryAreOutOfRange) {
  EXPECT_EQ(buffer_->LookupTransform("base", "tool", kT0).status().code(),
            absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(buffer_->AddJointState(kT0, {"j1"}, {0.0}).ok());
  ASSERT_TRUE(buffer_->AddJointState(kT0 + kSecond, {"j1"}, {0.1}).ok());
  absl::Status before = buffer_->LookupTransform("base", "tool", kT0 - 1).status();
  EXPECT_EQ(before.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(before.message(), HasSubstr("outside the kept joint-state history"));
  // Within hold_latest_s (0.1 s) past the newest state: the newest state.
  EXPECT_TRUE(buffer_->LookupTransform("base", "tool", kT0 + kSecond + kSecond / 20).ok());
  EXPECT_EQ(buffer_->LookupTransform("base", "tool", kT0 + 2 * kSecond).status().code(),
            absl::StatusCode::kOutOfRange);
}

TEST_F(TransformBufferTest, OldStatesAgeOut) {
  ASSERT_TRUE(buffer_->AddJointState(kT0, {"j1"}, {0.0}).ok());
  ASSERT_TRUE(buffer_->AddJointState(kT0 + 11 * kSecond, {"j1"}, {0.1}).ok());
  EXPECT_EQ(buffer_->HistoryRange()->first, kT0 + 11 * kSecond);
  EXPECT_EQ(buffer_->PositionsAt(kT0).status().code(), absl::StatusCode::kOutOfRange);
}

// A restarted device layer stamps from a clock behind the old one (the simulator's runs ahead of
// the wall clock by the device time it skipped). A state older than the whole kept window starts
// the history again; one within the window is an ordinary late state.
TEST_F(TransformBufferTest, AClockThatWentBackStartsTheHistoryAgain) {
  ASSERT_TRUE(buffer_->AddJointState(kT0 + 100 * kSecond, {"j1"}, {0.3}).ok());
  ASSERT_TRUE(buffer_->AddJointState(kT0 + 95 * kSecond, {"j1"}, {0.2}).ok());  // late, kept.
  EXPECT_EQ(buffer_->HistoryRange()->first, kT0 + 95 * kSecond);
  EXPECT_TRUE(buffer_->WouldKeep(kT0 + 90 * kSecond));  // the 10 s window's edge.
  EXPECT_FALSE(buffer_->WouldKeep(kT0));
  ASSERT_TRUE(buffer_->AddJointState(kT0, {"j1"}, {0.1}).ok());  // 100 s back: a new clock.
  EXPECT_EQ(*buffer_->HistoryRange(), std::make_pair(kT0, kT0));
  const absl::StatusOr<Eigen::VectorXd> q = buffer_->PositionsAt(kT0);
  ASSERT_TRUE(q.ok()) << q.status();
  EXPECT_DOUBLE_EQ((*q)[PositionIndex("j1")], 0.1);
}

TEST_F(TransformBufferTest, StaticFramesNeedNoJointState) {
  const Eigen::Isometry3d X_WorldBase =
      geometry::MakeTransform(Eigen::Vector3d(1, 2, 0), Eigen::Vector3d(0, 0, kPi / 2));
  ASSERT_TRUE(buffer_->AddStaticTransform("world", "base", X_WorldBase).ok());
  const Eigen::Isometry3d X_HandCam =
      geometry::MakeTransform(Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(-kPi / 2, 0, -kPi / 2));
  ASSERT_TRUE(buffer_->AddStaticTransform("hand", "camera_optical", X_HandCam).ok());

  absl::StatusOr<Eigen::Isometry3d> X = buffer_->LookupTransform("world", "base", kT0);
  ASSERT_TRUE(X.ok()) << X.status();
  EXPECT_TRUE(X->isApprox(X_WorldBase));
  // hand -> tool crosses only a fixed joint, so no joint state is needed either.
  EXPECT_TRUE(buffer_->LookupTransform("tool", "camera_optical", kT0).ok());
  // world -> camera crosses movable joints: needs a state.
  EXPECT_EQ(buffer_->LookupTransform("world", "camera_optical", kT0).status().code(),
            absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(buffer_->AddJointState(kT0, {"j1"}, {kPi / 2}).ok());
  const Eigen::Isometry3d X_WorldCam = *buffer_->LookupTransform("world", "camera_optical", kT0);
  const Eigen::Isometry3d X_expected =
      X_WorldBase * *buffer_->LookupTransform("base", "hand", kT0) * X_HandCam;
  EXPECT_TRUE(X_WorldCam.isApprox(X_expected, 1e-12));
  // And the inverse lookup is the inverse.
  EXPECT_TRUE(buffer_->LookupTransform("camera_optical", "world", kT0)
                  ->isApprox(X_WorldCam.inverse(), 1e-12));
}

TEST_F(TransformBufferTest, BadFramesAndTransformsAreRejected) {
  EXPECT_EQ(buffer_->LookupTransform("base", "nowhere", kT0).status().code(),
            absl::StatusCode::kNotFound);
  ASSERT_TRUE(buffer_->AddStaticTransform("map", "marker", Eigen::Isometry3d::Identity()).ok());
  absl::Status apart = buffer_->LookupTransform("base", "marker", kT0).status();
  EXPECT_EQ(apart.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(apart.message(), HasSubstr("not connected"));

  EXPECT_EQ(buffer_->AddStaticTransform("base", "hand", Eigen::Isometry3d::Identity()).code(),
            absl::StatusCode::kInvalidArgument);  // hand hangs below a URDF joint already.
  EXPECT_EQ(buffer_->AddStaticTransform("marker", "map", Eigen::Isometry3d::Identity()).code(),
            absl::StatusCode::kInvalidArgument);  // would close a cycle.
  EXPECT_EQ(buffer_->AddStaticTransform("other", "marker", Eigen::Isometry3d::Identity()).code(),
            absl::StatusCode::kInvalidArgument);  // marker already has parent map.
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = NAN;
  EXPECT_EQ(buffer_->AddStaticTransform("base", "bad", nan).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(buffer_->HasFrame("bad"));

  EXPECT_EQ(buffer_->AddJointState(0, {"j1"}, {0.0}).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(buffer_->AddJointState(kT0, {"elbow"}, {0.0}).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(buffer_->AddJointState(kT0, {"j1"}, {NAN}).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(buffer_->HistoryRange().has_value());  // nothing was recorded.
}

TEST(TransformBufferOptionsTest, ValidateNamesTheOption) {
  TransformBufferOptions options;
  options.history_s = 0;
  EXPECT_THAT(options.Validate().message(), HasSubstr("history_s"));
  options = {};
  options.hold_latest_s = -1;
  EXPECT_THAT(options.Validate().message(), HasSubstr("hold_latest_s"));
  EXPECT_FALSE(TransformBuffer::Create(*ParseUrdf(testing::kPlanarArmUrdf), options).ok());
}

}  // namespace
}  // namespace designate::robot_model
