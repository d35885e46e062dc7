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

// The cone culling a depth camera casts its tiles with: any ray inside the cone hits what a cast
// against every shape hits, whatever the shapes, the cone or the ray (property test).
TEST(ShapesTest, ACastAmongTheShapesInAConeHitsWhatACastAmongAllHits) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.02, 0.4);
  const Shape::Kind kinds[] = {Shape::Kind::kBox, Shape::Kind::kSphere, Shape::Kind::kCylinder,
                               Shape::Kind::kCapsule};
  std::vector<Shape> shapes;
  for (int i = 0; i < 60; ++i) {
    Shape s = MakeShape(kinds[i % 4]);
    s.size = Eigen::Vector3d(size(rng), size(rng), size(rng));
    s.radius = size(rng) / 2;
    s.length = size(rng);
    s.X_WS =
        Eigen::Translation3d(3 * unit(rng), 3 * unit(rng), 1 + unit(rng)) *
        Eigen::AngleAxisd(M_PI * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 1).normalized());
    shapes.push_back(s);
  }
  const ShapeSet world(Ground{}, shapes);
  int hits = 0, culled = 0;
  for (int cone = 0; cone < 300; ++cone) {
    const Eigen::Vector3d o(0.5 * unit(rng), 0.5 * unit(rng), 1.2 + 0.3 * unit(rng));
    const Eigen::Vector3d axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const double half_angle = 0.005 + 0.3 * (unit(rng) + 1) / 2;
    const std::vector<int> inside = world.ShapesInCone(o, axis, half_angle);
    culled += static_cast<int>(shapes.size() - inside.size());
    const Eigen::Vector3d across = axis.unitOrthogonal();
    for (int ray = 0; ray < 40; ++ray) {
      // A ray within the cone: the axis turned by up to the half-angle about an axis across it.
      const Eigen::Vector3d turn_axis = Eigen::AngleAxisd(M_PI * unit(rng), axis) * across;
      const Eigen::Vector3d d =
          Eigen::AngleAxisd(half_angle * (unit(rng) + 1) / 2, turn_axis) * axis;
      const std::optional<RayHit> all = world.Cast(o, d, 1e-3, 20);
      const std::optional<RayHit> among = world.CastAmong(o, d, 1e-3, 20, inside);
      ASSERT_EQ(all.has_value(), among.has_value());
      if (!all) continue;
      EXPECT_EQ(all->shape, among->shape);
      EXPECT_EQ(all->distance, among->distance);
      hits += all->shape >= 0;
    }
  }
  EXPECT_GT(hits, 1000);    // the rays do meet shapes,
  EXPECT_GT(culled, 3000);  // and the cones leave most shapes out.
}

}  // namespace
}  // namespace designate::hardware
