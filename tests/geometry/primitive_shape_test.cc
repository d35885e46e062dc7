// PrimitiveShape::RayEntry against its own signed distance walked in 0.5 mm steps, over random
// shapes and rays, and on cases whose answer is known exactly.

#include "libs/geometry/primitive_shape.h"

#include <gtest/gtest.h>

#include <random>

namespace designate::geometry {
namespace {

TEST(RayEntryTest, KnownAnswers) {
  const PrimitiveShape sphere = PrimitiveShape::Sphere(1.0);
  EXPECT_NEAR(*sphere.RayEntry({0, 0, -3}, {0, 0, 1}, 10), 2.0, 1e-5);
  EXPECT_FALSE(sphere.RayEntry({0, 0, -3}, {0, 0, -1}, 10));  // pointing away.
  EXPECT_FALSE(sphere.RayEntry({0, 0, -3}, {0, 0, 1}, 1.5));  // beyond the range.
  EXPECT_FALSE(sphere.RayEntry({0, 0, 0}, {0, 0, 1}, 10));    // from inside.
  EXPECT_FALSE(sphere.RayEntry({0, 1.01, -3}, {0, 0, 1}, 10));
  const PrimitiveShape box = PrimitiveShape::Box({0.2, 0.4, 0.6});
  EXPECT_NEAR(*box.RayEntry({2, 0.1, 0.2}, {-1, 0, 0}, 10), 1.9, 1e-5);
  const PrimitiveShape cylinder = PrimitiveShape::Cylinder(0.1, 1.0);
  EXPECT_NEAR(*cylinder.RayEntry({0, 0, 2}, {0, 0, -1}, 10), 1.5, 1e-5);  // onto the cap.
  EXPECT_NEAR(*cylinder.RayEntry({1, 0, 0.4}, {-1, 0, 0}, 10), 0.9, 1e-5);
  const PrimitiveShape capsule = PrimitiveShape::Capsule(0.1, 1.0);
  EXPECT_NEAR(*capsule.RayEntry({0, 0, 2}, {0, 0, -1}, 10), 1.4, 1e-5);  // onto the cap.
}

// The first t at which the signed distance is <= 0, walking in `step`; -1 when none.
double WalkedEntry(const PrimitiveShape& shape, const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                   double max_t, double step, double* closest) {
  *closest = 1e9;
  for (double t = 0; t <= max_t; t += step) {
    const double d = shape.SignedDistance(p + t * u);
    *closest = std::min(*closest, d);
    if (d <= 0) return t;
  }
  return -1;
}

TEST(RayEntryTest, AgreesWithTheSignedDistanceWalkedAlongTheRay) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> size(0.02, 0.5), coord(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int i = 0; i < 2000; ++i) {
    PrimitiveShape shape;
    switch (i % 4) {
      case 0:
        shape = PrimitiveShape::Box({size(rng), size(rng), size(rng)});
        break;
      case 1:
        shape = PrimitiveShape::Cylinder(size(rng), size(rng));
        break;
      case 2:
        shape = PrimitiveShape::Sphere(size(rng));
        break;
      default:
        shape = PrimitiveShape::Capsule(size(rng), size(rng));
    }
    const Eigen::Vector3d origin = 1.5 * Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    // Aim near the shape most of the time, so that there are hits and near misses.
    const Eigen::Vector3d target = 0.4 * Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    if ((target - origin).norm() < 1e-3) continue;
    const Eigen::Vector3d u = (target - origin).normalized();
    if (shape.SignedDistance(origin) <= 0) {
      EXPECT_FALSE(shape.RayEntry(origin, u, 5.0)) << "from inside, case " << i;
      continue;
    }
    double closest = 0;
    const double walked = WalkedEntry(shape, origin, u, 5.0, 5e-4, &closest);
    const std::optional<double> entry = shape.RayEntry(origin, u, 5.0);
    if (walked >= 0) {
      // A ray that only grazes the surface may be missed by the trace; one that goes in may not.
      const bool goes_in = shape.SignedDistance(origin + (walked + 2e-3) * u) < -1e-4;
      if (goes_in) {
        EXPECT_TRUE(entry) << "case " << i;
      }
      if (entry) {
        // Within 1e-5 m of the surface, and not after the walk's first point inside.
        ++hits;
        EXPECT_LT(shape.SignedDistance(origin + *entry * u), 1.1e-5) << "case " << i;
        EXPECT_LE(*entry, walked + 1e-9) << "case " << i;
      }
    } else if (closest > 1e-3) {
      ++misses;
      EXPECT_FALSE(entry) << "case " << i << ": the ray stays " << closest << " m away";
    }
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 300);
}

}  // namespace
}  // namespace designate::geometry
