// The reach view's classes over fakes of the ports: a surface the arm has IK for is reachable
// now; one it has not is beyond, or within an approach when there is a base; rays that meet
// neither map nor ground have no surface; bad grids, lost ports and cancellation are errors.

#include "libs/orchestration/reach_view.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "libs/robot_model/urdf_parser.h"
#include "tests/orchestration/fake_ports.h"

namespace designate::orchestration {
namespace {

using ::testing::Each;
using ::testing::HasSubstr;

// The fakes' two-link arm: its camera 0.5 m above the arm base, looking up along the base's +z
// (its optical frame's +z).
class ReachViewTest : public testing::FakePortsTest {
 protected:
  ReachViewTest() {
    options_ = {.columns = 8, .rows = 6};
    perception_.refined_distance_m = 0.3;  // every ray meets the map at z = 0.5 + 0.3ish.
  }

  absl::StatusOr<ReachView> View() {
    return ComputeReachView("mast", robot_, options_, designation_, Ports(),
                            [this] { return cancelled_; });
  }

  ReachViewOptions options_;
  DesignationOptions designation_;
  bool cancelled_ = false;
};

TEST_F(ReachViewTest, SurfacesTheArmHasIkForAreReachableNow) {
  absl::StatusOr<ReachView> view = View();
  ASSERT_TRUE(view.ok()) << view.status();
  EXPECT_EQ(view->cells.size(), 48u);
  EXPECT_EQ(view->width, 640);
  EXPECT_EQ(view->cells_on_map, 48);
  EXPECT_EQ(view->ik_checks, 48);
  EXPECT_EQ(view->reachable_now, 48);
  EXPECT_THAT(view->cells, Each(Reach::kNow));
  EXPECT_EQ(log_.Count("CastPaper"), 48);
  EXPECT_EQ(kinematics_.goal_standoff_m, designation_.standoff_m);  // the default standoff.
  EXPECT_EQ(log_.Count("Scan") + log_.Count("Aim") + log_.Count("Execute"), 0) << "moves nothing";
}

TEST_F(ReachViewTest, WithoutIkItIsBeyondOrWithinAnApproachWithABase) {
  kinematics_.solution_count = 0;
  absl::StatusOr<ReachView> view = View();
  ASSERT_TRUE(view.ok()) << view.status();
  EXPECT_THAT(view->cells, Each(Reach::kBeyond));
  failures_.Set("SolveIk", absl::OutOfRangeError("no solution"));
  robot_.base = MobileBaseInfo{.max_drive_m = 20};
  view = View();
  ASSERT_TRUE(view.ok()) << view.status();
  EXPECT_THAT(view->cells, Each(Reach::kAfterApproach));
  EXPECT_EQ(view->after_approach, 48);
  // Too high for the sphere wherever the base drives: beyond.
  perception_.refined_distance_m = 5.0;
  const int ik_before = log_.Count("SolveIk");
  view = View();
  ASSERT_TRUE(view.ok()) << view.status();
  EXPECT_THAT(view->cells, Each(Reach::kBeyond));
  EXPECT_EQ(log_.Count("SolveIk"), ik_before) << "no IK outside the sphere";
}

TEST_F(ReachViewTest, WithoutTheMapTheGroundDecidesAndRaysThatMeetNeitherHaveNoSurface) {
  perception_.paper_hits = false;
  absl::StatusOr<ReachView> view = View();
  ASSERT_TRUE(view.ok()) << view.status();
  EXPECT_THAT(view->cells, Each(Reach::kNoSurface)) << "the camera looks away from the ground";
  robot_.bounds.ground_point_B = {0, 0, 0.9};  // a plane the rays meet just above the camera.
  view = View();
  ASSERT_TRUE(view.ok()) << view.status();
  EXPECT_EQ(view->cells_on_map, 0);
  EXPECT_EQ(view->at(4, 3), Reach::kNow);
}

TEST_F(ReachViewTest, BadGridsLostPortsAndCancellationAreErrors) {
  options_.columns = 0;
  EXPECT_EQ(View().status().code(), absl::StatusCode::kInvalidArgument);
  options_ = {.columns = kMaxReachColumns + 1, .rows = 6};
  EXPECT_THAT(View().status().message(), HasSubstr("161 x 6"));
  options_ = {.columns = 8, .rows = 6, .standoff_m = -1};
  EXPECT_THAT(View().status().message(), HasSubstr("standoff_m"));
  options_ = {.columns = 8, .rows = 6};
  failures_.Set("GetCamera", absl::NotFoundError("no camera 'mast'"));
  EXPECT_EQ(View().status().code(), absl::StatusCode::kNotFound);
  failures_.Set("GetCamera", absl::OkStatus());
  failures_.Set("ComputeGoalPose", absl::UnavailableError("kinematics: down"));
  EXPECT_EQ(View().status().code(), absl::StatusCode::kUnavailable);
  failures_.Set("ComputeGoalPose", absl::OkStatus());
  cancelled_ = true;
  EXPECT_EQ(View().status().code(), absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace designate::orchestration
