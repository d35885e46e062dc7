// PlanFrameSensor: whether a fixed or pointed 3D sensor sees a ray's segment, on the built-in
// rig's URDF (the mast camera's optical frame as a fixed depth camera, the PTU's RGB-D camera as
// a pointed one).
#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "hardware_gateway/assets.h"
#include "libs/perception/scan_window.h"
#include "libs/robot_model/urdf_parser.h"

namespace designate::perception {
namespace {

class FrameSensorPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = std::make_unique<robot_model::RobotModel>(
        *robot_model::ParseUrdf(hardware::EmbeddedAsset("rigs/eod_rig.urdf")));
    q_ = model_->DefaultPositions();
    view_ = {.axes = geometry::FieldOfView::Axes::kOptical,
             .horizontal_min_rad = -0.5,
             .horizontal_max_rad = 0.5,
             .vertical_min_rad = -0.4,
             .vertical_max_rad = 0.4,
             .min_range_m = 0.5,
             .max_range_m = 4.5};
  }

  FrameSensorRequest Request(const std::string& link, geometry::SensorKind kind) {
    FrameSensorRequest r{.q = q_,
                         .sensor_id = "depth_camera",
                         .kind = kind,
                         .mount_link = *model_->FindLink(link),
                         .view = view_,
                         .map_link = model_->root_link()};
    if (kind == geometry::SensorKind::kPointed3d) {
      r.pan_index = model_->joint(*model_->FindJoint("ptu_pan")).position_index;
      r.tilt_index = model_->joint(*model_->FindJoint("ptu_tilt")).position_index;
    }
    return r;
  }

  // A segment of `length` m through p_W along the sensor's line of sight.
  void Through(FrameSensorRequest* r, const Eigen::Vector3d& p_W, double length) {
    const Eigen::Vector3d o_W = model_->CalcLinkPose(r->mount_link, r->q).translation();
    const Eigen::Vector3d u = (p_W - o_W).normalized();
    r->p_MEstimate_M = p_W;
    r->p_MNear_M = p_W - length / 2 * u;
    r->p_MFar_M = p_W + length / 2 * u;
  }

  // A point `d` m straight along the boresight of `link` (its optical +z).
  Eigen::Vector3d Ahead(const std::string& link, double d) {
    return model_->CalcLinkPose(*model_->FindLink(link), q_) * Eigen::Vector3d(0, 0, d);
  }

  std::unique_ptr<robot_model::RobotModel> model_;
  Eigen::VectorXd q_;
  geometry::FieldOfView view_;
};

TEST_F(FrameSensorPlanTest, AFixedSensorThatSeesTheSegmentNeedsNoAim) {
  FrameSensorRequest r = Request("mast_camera_optical_frame", geometry::SensorKind::kFixed3d);
  Through(&r, Ahead("mast_camera_optical_frame", 2.0), 1.0);
  absl::StatusOr<FramePlan> plan = PlanFrameSensor(*model_, r);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_FALSE(plan->aim);
  EXPECT_TRUE(absl::StrContains(plan->message, "depth_camera already sees the segment"));
}

TEST_F(FrameSensorPlanTest, AFixedSensorRefusesASegmentOutsideItsViewNamingItself) {
  FrameSensorRequest r = Request("mast_camera_optical_frame", geometry::SensorKind::kFixed3d);
  // Behind the camera, and too far: neither is in view.
  for (const Eigen::Vector3d& p :
       {Ahead("mast_camera_optical_frame", -2.0), Ahead("mast_camera_optical_frame", 6.0)}) {
    Through(&r, p, 0.5);
    absl::StatusOr<FramePlan> plan = PlanFrameSensor(*model_, r);
    ASSERT_EQ(plan.status().code(), absl::StatusCode::kFailedPrecondition) << plan.status();
    EXPECT_TRUE(absl::StrContains(plan.status().message(), "outside depth_camera's view"))
        << plan.status();
  }
  // A segment reaching out of view at its far end: refused too.
  Through(&r, Ahead("mast_camera_optical_frame", 4.2), 1.0);
  absl::StatusOr<FramePlan> plan = PlanFrameSensor(*model_, r);
  ASSERT_EQ(plan.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(absl::StrContains(plan.status().message(), "its far end is not in view"))
      << plan.status();
}

TEST_F(FrameSensorPlanTest, OnlyTheStretchNextToTheCameraMayGoUnseen) {
  FrameSensorRequest r = Request("mast_camera_optical_frame", geometry::SensorKind::kFixed3d);
  // From the camera itself out to 2 m: the first 0.5 m are inside the minimum range.
  r.p_MOrigin_M = Ahead("mast_camera_optical_frame", 0.0);
  r.p_MNear_M = Ahead("mast_camera_optical_frame", 0.05);
  r.p_MFar_M = r.p_MEstimate_M = Ahead("mast_camera_optical_frame", 2.0);
  absl::StatusOr<FramePlan> plan = PlanFrameSensor(*model_, r);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_NEAR(plan->unseen_near_m, 0.5, 0.05);
  EXPECT_TRUE(absl::StrContains(plan->message, "beyond 0.5")) << plan->message;
  // With no unseen stretch allowed, the same segment is refused.
  r.max_unseen_near_m = 0;
  EXPECT_EQ(PlanFrameSensor(*model_, r).status().code(), absl::StatusCode::kFailedPrecondition);
  // A camera 1.5 m behind the sensor: the unseen stretch is 1.5 m from it, too far to allow.
  r.max_unseen_near_m = 0.6;
  r.p_MOrigin_M = Ahead("mast_camera_optical_frame", -1.5);
  EXPECT_EQ(PlanFrameSensor(*model_, r).status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(FrameSensorPlanTest, APointedSensorIsAimedAtTheEstimateThenSeesTheSegment) {
  FrameSensorRequest r = Request("ptu_rgbd_optical_frame", geometry::SensorKind::kPointed3d);
  const Eigen::Vector3d p_W(1.6, -1.2, 0.1);  // off to the right, outside the view at pan 0.
  Through(&r, p_W, 0.8);
  absl::StatusOr<FramePlan> plan = PlanFrameSensor(*model_, r);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_TRUE(plan->aim);
  Eigen::VectorXd q = q_;
  q[r.pan_index] = plan->pan;
  q[r.tilt_index] = plan->tilt;
  const Eigen::Vector3d p_C =
      model_->CalcLinkPose(r.mount_link, q).inverse() * p_W;  // on the boresight now.
  EXPECT_NEAR(p_C.x() / p_C.z(), 0.0, 1e-3);
  EXPECT_NEAR(p_C.y() / p_C.z(), 0.0, 1e-3);
  // Asked again from where it now points, it needs no aim.
  r.q = q;
  absl::StatusOr<FramePlan> again = PlanFrameSensor(*model_, r);
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->aim);
  EXPECT_NEAR(again->pan, plan->pan, 1e-12);
}

TEST_F(FrameSensorPlanTest, APointedSensorRefusesWhatThePanTiltLimitsCannotReach) {
  FrameSensorRequest r = Request("ptu_rgbd_optical_frame", geometry::SensorKind::kPointed3d);
  // Straight behind: pan beyond +-159 deg, or tilt past the vertical.
  Through(&r, Eigen::Vector3d(-2.5, 0.0, 0.1), 0.5);
  absl::StatusOr<FramePlan> plan = PlanFrameSensor(*model_, r);
  ASSERT_EQ(plan.status().code(), absl::StatusCode::kFailedPrecondition) << plan.status();
  EXPECT_TRUE(absl::StrContains(plan.status().message(), "beyond its limits")) << plan.status();
}

// An object a little beyond the lowest tilt is still in the sensor's view with the tilt at its
// limit: the sensor points there instead of refusing (rgbd_ptu refused such clicks at AIM).
TEST_F(FrameSensorPlanTest, APointedSensorJustPastATiltLimitPointsAtTheLimitAndSeesTheSegment) {
  FrameSensorRequest r = Request("ptu_rgbd_optical_frame", geometry::SensorKind::kPointed3d);
  const robot_model::Joint& tilt = model_->joint(*model_->FindJoint("ptu_tilt"));
  // Find a point the exact aim would need just past a tilt limit, along the cart's front.
  std::optional<Eigen::Vector3d> just_past;
  for (double x = 2.5; x > 0.3 && !just_past; x -= 0.01) {
    for (double z : {0.0, 0.1}) {
      Through(&r, Eigen::Vector3d(x, 0, z), 0.3);
      absl::StatusOr<FramePlan> plan = PlanFrameSensor(*model_, r);
      if (plan.ok() && absl::StrContains(plan->message, "as near the estimate as its limits")) {
        just_past = Eigen::Vector3d(x, 0, z);
        EXPECT_TRUE(plan->aim);
        EXPECT_TRUE(plan->tilt == tilt.limits.lower || plan->tilt == tilt.limits.upper)
            << plan->tilt;
        EXPECT_TRUE(absl::StrContains(plan->message, "ptu_tilt at")) << plan->message;
        break;
      }
    }
  }
  ASSERT_TRUE(just_past.has_value()) << "no point just past a tilt limit in view";
  // Far past it the segment leaves the view, and the refusal names the limit.
  Through(&r, Eigen::Vector3d(0.05, 0, 0.0), 0.3);
  absl::StatusOr<FramePlan> refused = PlanFrameSensor(*model_, r);
  ASSERT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition) << refused.status();
  EXPECT_TRUE(absl::StrContains(refused.status().message(), "beyond its limits"))
      << refused.status();
}

TEST_F(FrameSensorPlanTest, BadRequestsAreInvalidArguments) {
  FrameSensorRequest r = Request("mast_camera_optical_frame", geometry::SensorKind::kFixed3d);
  Through(&r, Ahead("mast_camera_optical_frame", 2.0), 1.0);
  FrameSensorRequest bad_view = r;
  bad_view.view.min_range_m = 5;  // above max_range_m.
  FrameSensorRequest bad_link = r;
  bad_link.mount_link = 10000;
  FrameSensorRequest nan = r;
  nan.p_MFar_M.x() = std::nan("");
  FrameSensorRequest pointed_without_ptu = r;
  pointed_without_ptu.kind = geometry::SensorKind::kPointed3d;
  for (const FrameSensorRequest& bad : {bad_view, bad_link, nan, pointed_without_ptu}) {
    EXPECT_EQ(PlanFrameSensor(*model_, bad).status().code(), absl::StatusCode::kInvalidArgument);
  }
}

// PlanScanWindow (the swept sensor's window): a segment wholly below the tilt's reach gives a
// window at the limit, never one whose centre lies beyond it.
TEST_F(FrameSensorPlanTest, ASweptWindowBeyondTheTiltLimitShrinksToTheLimit) {
  const int pan = model_->joint(*model_->FindJoint("ptu_pan")).position_index;
  const int tilt = model_->joint(*model_->FindJoint("ptu_tilt")).position_index;
  const double upper = model_->joint(*model_->FindJoint("ptu_tilt")).limits.upper;
  // Just in front of the cart, far below what the lidar can tilt down to.
  const Eigen::Vector3d p_W(0.55, 0.4, 0.0);
  absl::StatusOr<ScanWindow> window =
      PlanScanWindow(*model_, {.q = q_,
                               .pan_index = pan,
                               .tilt_index = tilt,
                               .sensor_link = *model_->FindLink("lidar_link"),
                               .map_link = model_->root_link(),
                               .p_MEstimate_M = p_W,
                               .p_MNear_M = p_W - Eigen::Vector3d(0.05, 0, 0),
                               .p_MFar_M = p_W + Eigen::Vector3d(0.05, 0, 0)});
  ASSERT_TRUE(window.ok()) << window.status();
  EXPECT_TRUE(window->clamped);
  EXPECT_LE(window->tilt_min, window->tilt_max);
  EXPECT_LE(window->tilt_max, upper);
  EXPECT_LE(0.5 * (window->tilt_min + window->tilt_max), upper);
}

}  // namespace
}  // namespace designate::perception
