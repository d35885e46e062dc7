// PadShape: every URDF shape grown by the padding on every side, a mesh as a capsule along its
// link to the farthest child joint (a sphere without children).
#include "libs/robot_model/padded_shape.h"

#include <gtest/gtest.h>

#include "libs/robot_model/urdf_parser.h"

namespace designate::robot_model {
namespace {

using geometry::PrimitiveShape;

constexpr char kRobot[] = R"(<robot name="r">
  <link name="base">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.2 0.4 0.6"/></geometry></collision>
    <collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
    <collision><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <link name="arm"><collision><geometry><mesh filename="arm.stl"/></geometry></collision></link>
  <link name="hand"><collision><geometry><mesh filename="hand.stl"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="hand"/>
    <origin xyz="0.3 0 0.4"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";

TEST(PaddedShapeTest, EveryShapeGrowsByThePaddingAndAMeshIsACapsuleAlongItsLink) {
  const RobotModel model = *ParseUrdf(kRobot);
  const Link& base = model.link(*model.FindLink("base"));
  const double pad = 0.01, mesh_radius = 0.04;
  const PaddedShape box = PadShape(model, base, base.collisions[0], pad, mesh_radius);
  EXPECT_EQ(box.shape.kind, PrimitiveShape::Kind::kBox);
  EXPECT_TRUE(box.shape.half_size.isApprox(Eigen::Vector3d(0.11, 0.21, 0.31)));
  EXPECT_TRUE(box.X_LG.translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
  const PaddedShape cylinder = PadShape(model, base, base.collisions[1], pad, mesh_radius);
  EXPECT_EQ(cylinder.shape.kind, PrimitiveShape::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(cylinder.shape.radius, 0.06);
  EXPECT_DOUBLE_EQ(cylinder.shape.half_length, 0.16);
  const PaddedShape sphere = PadShape(model, base, base.collisions[2], pad, mesh_radius);
  EXPECT_DOUBLE_EQ(sphere.shape.radius, 0.08);

  // The arm's mesh: a capsule from its origin to j2's origin (0.3, 0, 0.4), 0.5 m long.
  const Link& arm = model.link(*model.FindLink("arm"));
  const PaddedShape capsule = PadShape(model, arm, arm.collisions[0], pad, mesh_radius);
  EXPECT_EQ(capsule.shape.kind, PrimitiveShape::Kind::kCapsule);
  EXPECT_DOUBLE_EQ(capsule.shape.radius, 0.05);
  EXPECT_NEAR(capsule.shape.half_length, 0.25, 1e-12);
  EXPECT_TRUE(capsule.X_LG.translation().isApprox(Eigen::Vector3d(0.15, 0, 0.2)));
  EXPECT_TRUE(
      (capsule.X_LG.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d(0.6, 0, 0.8)));
  // Both ends of the segment lie on the capsule's axis, inside it by its radius.
  EXPECT_NEAR(capsule.shape.SignedDistance(capsule.X_LG.inverse() * Eigen::Vector3d(0.3, 0, 0.4)),
              -0.05, 1e-12);
  EXPECT_NEAR(capsule.shape.SignedDistance(capsule.X_LG.inverse() * Eigen::Vector3d::Zero()), -0.05,
              1e-12);

  // The hand's mesh has no child joint: a sphere about its origin.
  const Link& hand = model.link(*model.FindLink("hand"));
  const PaddedShape ball = PadShape(model, hand, hand.collisions[0], pad, mesh_radius);
  EXPECT_EQ(ball.shape.kind, PrimitiveShape::Kind::kSphere);
  EXPECT_DOUBLE_EQ(ball.shape.radius, 0.05);
}

}  // namespace
}  // namespace designate::robot_model
