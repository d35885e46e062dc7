#include "libs/perception/self_filter.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "hardware_gateway/rig.h"
#include "hardware_gateway/sim/lidar_model.h"
#include "hardware_gateway/sim/sim_world.h"

namespace designate::perception {
namespace {

// A noise-free sweep of the simulated rig with the arm reaching out in front of the lidar: every
// return is labelled by what it hit, and the filter must remove the robot's returns and keep
// the scene's.
TEST(SelfFilterTest, RemovesTheSimulatedArmsReturnsAndNothingElse) {
  absl::StatusOr<std::unique_ptr<hardware::Rig>> rig =
      hardware::BuildRig(YAML::Load("{time_scale: 0}"), "");
  ASSERT_TRUE(rig.ok()) << rig.status();
  const robot_model::RobotModel& model = (*rig)->model();
  Eigen::VectorXd q = (*rig)->joints().Get().positions;
  const auto set = [&](const char* joint, double value) {
    q[*(*rig)->joints().Index(joint)] = value;
  };
  set("arm_joint_1", 0.0);
  set("arm_joint_2", 1.0);  // reaching forward and down into the lidar's view.
  set("arm_joint_3", 0.9);
  set("arm_joint_5", 0.5);
  const int map_link = *model.FindLink("arm_base_link");
  const int lidar = *model.FindLink("lidar_link");
  const hardware::SimWorld world(*hardware::LoadScene("objects_on_ground"), &model,
                                 &(*rig)->joints());
  hardware::LidarOptions lidar_options;
  absl::StatusOr<SelfFilter> filter = SelfFilter::Create(&model, map_link, {.padding_m = 0.02});
  ASSERT_TRUE(filter.ok()) << filter.status();

  std::vector<Eigen::Vector3f> robot_points, scene_points;
  for (double tilt = 0.0; tilt <= 0.8; tilt += 0.01) {
    set("ptu_tilt", tilt);
    const hardware::ShapeSet shapes = world.At(q);
    const Eigen::Isometry3d X_WS = model.CalcLinkPose(lidar, q);
    const Eigen::Isometry3d X_MW = model.CalcLinkPose(map_link, q).inverse();
    for (int i = 0; i < lidar_options.beams; ++i) {
      const double a = lidar_options.BeamAngle(i);
      const Eigen::Vector3d d_W = X_WS.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
      const auto hit = shapes.Cast(X_WS.translation(), d_W, 1e-3, 30.0);
      if (!hit) continue;
      const Eigen::Vector3f p_M = (X_MW * (X_WS.translation() + hit->distance * d_W)).cast<float>();
      const bool robot = hit->shape >= 0 && shapes.shapes()[hit->shape].link >= 0;
      (robot ? robot_points : scene_points).push_back(p_M);
    }
  }
  ASSERT_GT(robot_points.size(), 500u);  // the arm and cart show up in the returns.
  ASSERT_GT(scene_points.size(), 20000u);
  std::vector<Eigen::Vector3f> robot_copy = robot_points, scene_copy = scene_points;
  EXPECT_EQ(filter->Filter(q, &robot_copy), robot_points.size());
  const size_t scene_removed = filter->Filter(q, &scene_copy);
  // Only ground points within the padding of the wheels and cart may go.
  EXPECT_LT(scene_removed, scene_points.size() / 500);
  std::printf("robot returns %zu, all removed; scene returns %zu, %zu removed\n",
              robot_points.size(), scene_points.size(), scene_removed);
}

TEST(SelfFilterTest, PaddingGrowsEachShape) {
  robot_model::Link base{.name = "base"};
  robot_model::CollisionShape sphere{.kind = robot_model::CollisionShape::Kind::kSphere,
                                     .radius = 0.1};
  base.collisions.push_back(sphere);
  absl::StatusOr<robot_model::RobotModel> model =
      robot_model::RobotModel::Create("ball", {base}, {});
  ASSERT_TRUE(model.ok());
  absl::StatusOr<SelfFilter> filter = SelfFilter::Create(&*model, 0, {.padding_m = 0.05});
  ASSERT_TRUE(filter.ok());
  const Eigen::VectorXd q(0);
  EXPECT_TRUE(filter->Inside(q, Eigen::Vector3d(0.149, 0, 0)));
  EXPECT_FALSE(filter->Inside(q, Eigen::Vector3d(0.151, 0, 0)));
  EXPECT_EQ(SelfFilter::Create(&*model, 0, {.padding_m = -1}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace designate::perception
