// FirstSelfHit: the first of the robot's links a ray meets, at the joints given; the camera's
// own housing is looked out of.
#include "libs/robot_model/self_ray.h"

#include <gtest/gtest.h>

#include <cmath>

#include "libs/robot_model/urdf_parser.h"

namespace designate::robot_model {
namespace {

// A base box (1 x 1 x 0.2 m, top at z = 0.1); an arm turning about z at the base's centre, a
// 0.1 m box reaching from 0.5 to 0.7 m along its x at height 0.5; a camera housing (a 10 cm box)
// at (0, 0, 1.5) on a fixed mast.
constexpr char kRobot[] = R"(<robot name="r">
  <link name="base"><collision><geometry><box size="1 1 0.2"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0.6 0 0.5"/><geometry><box size="0.2 0.1 0.1"/></geometry></collision></link>
  <link name="camera"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="turn" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="mast" type="fixed"><parent link="base"/><child link="camera"/>
    <origin xyz="0 0 1.5"/></joint>
</robot>)";

class SelfRayTest : public ::testing::Test {
 protected:
  const RobotModel model_ = *ParseUrdf(kRobot);
  const Eigen::Vector3d camera_{0, 0, 1.5};
  // From the camera down at the arm's box when the arm points along +x.
  const Eigen::Vector3d at_arm_ = (Eigen::Vector3d(0.6, 0, 0.55) - camera_).normalized();
};

TEST_F(SelfRayTest, TheArmBetweenTheCameraAndTheBaseIsMetFirst) {
  std::optional<SelfRayHit> hit = FirstSelfHit(model_, Eigen::VectorXd::Zero(1), camera_, at_arm_);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->link_name, "arm");
  EXPECT_NEAR(hit->distance_m, (Eigen::Vector3d(0.6, 0, 0.55) - camera_).norm(), 1e-4);
}

TEST_F(SelfRayTest, TheJointsDecideWhereTheArmIs) {
  Eigen::VectorXd turned(1);
  turned << M_PI / 2;  // the arm now points along +y; the ray passes where it was.
  std::optional<SelfRayHit> hit = FirstSelfHit(model_, turned, camera_, at_arm_);
  // It goes on to the ground plane z = -0.1 at x = 0.6 * 1.6 / 0.95 > 0.5: past the base too.
  EXPECT_FALSE(hit) << hit->link_name;
  const Eigen::Vector3d at_base = (Eigen::Vector3d(0.3, 0, 0.1) - camera_).normalized();
  hit = FirstSelfHit(model_, turned, camera_, at_base);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->link_name, "base");
}

TEST_F(SelfRayTest, TheCameraSeesOutOfItsOwnHousingAndPaddingGrowsTheShapes) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(FirstSelfHit(model_, Eigen::VectorXd::Zero(1), camera_, up));
  // A ray passing 2 cm above the arm's box misses it, and meets it padded by 3 cm.
  const Eigen::Vector3d from(0.6, -1, 0.57), along = Eigen::Vector3d::UnitY();
  EXPECT_FALSE(FirstSelfHit(model_, Eigen::VectorXd::Zero(1), from, along));
  std::optional<SelfRayHit> padded =
      FirstSelfHit(model_, Eigen::VectorXd::Zero(1), from, along, {.padding_m = 0.03});
  ASSERT_TRUE(padded);
  EXPECT_EQ(padded->link_name, "arm");
  EXPECT_NEAR(padded->distance_m, 1 - 0.05 - 0.03, 1e-4);
}

}  // namespace
}  // namespace designate::robot_model
