#include "hardware_gateway/sim/shapes.h"

#include <gtest/gtest.h>

#include <random>

namespace designate::hardware {
namespace {

Shape MakeShape(Shape::Kind kind) {
  Shape s;
  s.kind = kind;
  s.size = Eigen::Vector3d(0.4, 0.2, 0.1);
  s.radius = 0.1;
  s.length = 0.3;
  s.X_WS.translation() = Eigen::Vector3d(2, 0, 0);
  return s;
}

TEST(ShapesTest, AxisRaysEnterAtTheAnalyticDistances) {
  const Eigen::Vector3d o(0, 0, 0), x(1, 0, 0), down(0, 0, -1);
  EXPECT_NEAR(IntersectShape(MakeShape(Shape::Kind::kSphere), o, x, 0, 10)->distance, 1.9, 1e-12);
  EXPECT_NEAR(IntersectShape(MakeShape(Shape::Kind::kBox), o, x, 0, 10)->distance, 1.8, 1e-12);
  EXPECT_NEAR(IntersectShape(MakeShape(Shape::Kind::kCylinder), o, x, 0, 10)->distance, 1.9, 1e-12);
  // Along the axis: the cylinder's cap at z = 0.15, the capsule's at 0.25.
  const Eigen::Vector3d above(2, 0, 1);
  EXPECT_NEAR(IntersectShape(MakeShape(Shape::Kind::kCylinder), above, down, 0, 10)->distance, 0.85,
              1e-12);
  EXPECT_NEAR(IntersectShape(MakeShape(Shape::Kind::kCapsule), above, down, 0, 10)->distance, 0.75,
              1e-12);
  EXPECT_NEAR(IntersectShape(MakeShape(Shape::Kind::kBox), above, down, 0, 10)->distance, 0.95,
              1e-12);
}

TEST(ShapesTest, NormalsPointBackAtTheRay) {
  for (Shape::Kind kind :
       {Shape::Kind::kBox, Shape::Kind::kSphere, Shape::Kind::kCylinder, Shape::Kind::kCapsule}) {
    const auto hit =
        IntersectShape(MakeShape(kind), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0, 10);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->normal_W.x(), -1.0, 1e-12);
  }
}

TEST(ShapesTest, RaysFromInsideAShapeDoNotSeeIt) {
  for (Shape::Kind kind :
       {Shape::Kind::kBox, Shape::Kind::kSphere, Shape::Kind::kCylinder, Shape::Kind::kCapsule}) {
    EXPECT_FALSE(
        IntersectShape(MakeShape(kind), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d::UnitX(), 0, 10));
  }
}

TEST(ShapesTest, MissesAndRangeLimits) {
  const Shape sphere = MakeShape(Shape::Kind::kSphere);
  EXPECT_FALSE(IntersectShape(sphere, Eigen::Vector3d(0, 0.2, 0), Eigen::Vector3d::UnitX(), 0, 10));
  EXPECT_FALSE(IntersectShape(sphere, Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitX(), 0, 10));
  EXPECT_FALSE(IntersectShape(sphere, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0, 1.5));
}

// Property: for random rotated shapes and random rays, a reported hit lies on the surface (the
// point is inside a slightly grown shape and outside a slightly shrunk one) and a ray from far
// away towards the centre always hits.
TEST(ShapesTest, RandomRaysTowardsTheCentreHitTheSurface) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    Shape s = MakeShape(static_cast<Shape::Kind>(trial % 4));
    s.X_WS.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d origin = s.X_WS.translation() - 3.0 * dir;
    const auto hit = IntersectShape(s, origin, dir, 0, 10);
    ASSERT_TRUE(hit) << trial;
    const Eigen::Vector3d p_S = s.X_WS.inverse() * (origin + hit->distance * dir);
    double inside = 0;  // signed distance to the surface, negative inside.
    switch (s.kind) {
      case Shape::Kind::kSphere:
        inside = p_S.norm() - s.radius;
        break;
      case Shape::Kind::kBox:
        inside = (p_S.cwiseAbs() - s.size / 2).maxCoeff();
        break;
      case Shape::Kind::kCylinder:
        inside =
            std::max(std::hypot(p_S.x(), p_S.y()) - s.radius, std::abs(p_S.z()) - s.length / 2);
        break;
      default: {
        const double z = std::clamp(p_S.z(), -s.length / 2, s.length / 2);
        inside = (p_S - Eigen::Vector3d(0, 0, z)).norm() - s.radius;
      }
    }
    EXPECT_NEAR(inside, 0.0, 1e-9) << trial;
  }
}

TEST(ShapesTest, ShapeSetReturnsTheNearestAndTheGround) {
  Shape near = MakeShape(Shape::Kind::kSphere);
  Shape far = near;
  far.X_WS.translation() = Eigen::Vector3d(4, 0, 0);
  Ground ground;
  ground.height = -1.0;
  const ShapeSet set(ground, {far, near});
  const auto hit = set.Cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0, 10);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->shape, 1);
  EXPECT_NEAR(hit->distance, 1.9, 1e-12);
  const auto floor = set.Cast(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ(), 0, 10);
  ASSERT_TRUE(floor);
  EXPECT_EQ(floor->shape, -1);
  EXPECT_NEAR(floor->distance, 1.0, 1e-12);
}

}  // namespace
}  // namespace designate::hardware
