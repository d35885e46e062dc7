// The fast collision geometry against FCL's exact tests: PrimitiveShape's signed distance against
// FCL's distance, and VoxelBlocks' answer against testing every voxel cube with FCL, for random
// shapes, poses and voxel sets (including voxels in the thin shell where a cube's corners decide).
#include "libs/kinematics/voxel_blocks.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "libs/geometry/primitive_shape.h"

namespace designate::kinematics {
namespace {

using geometry::PrimitiveShape;

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

struct RandomShape {
  PrimitiveShape primitive;
  Geometry geometry;
};

RandomShape MakeRandomShape(std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.02, 0.4);
  switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
    case 0: {
      const Eigen::Vector3d box(size(rng), size(rng), size(rng));
      return {PrimitiveShape::Box(box), std::make_shared<fcl::Boxd>(box)};
    }
    case 1: {
      const double r = size(rng) / 2, l = size(rng);
      return {PrimitiveShape::Cylinder(r, l), std::make_shared<fcl::Cylinderd>(r, l)};
    }
    case 2: {
      const double r = size(rng) / 2;
      return {PrimitiveShape::Sphere(r), std::make_shared<fcl::Sphered>(r)};
    }
    default: {
      const double r = size(rng) / 2, l = size(rng);
      return {PrimitiveShape::Capsule(r, l), std::make_shared<fcl::Capsuled>(r, l)};
    }
  }
}

Eigen::Isometry3d RandomPose(std::mt19937& rng, double spread_m) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> normal;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                   .normalized()
                   .toRotationMatrix();
  X.translation() = spread_m * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  return X;
}

bool FclCollide(const Geometry& a, const Eigen::Isometry3d& X_a, const Geometry& b,
                const Eigen::Isometry3d& X_b) {
  fcl::CollisionObjectd object_a(a, X_a.linear(), X_a.translation());
  fcl::CollisionObjectd object_b(b, X_b.linear(), X_b.translation());
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&object_a, &object_b, request, result) > 0;
}

TEST(PrimitiveShapeTest, SignedDistanceMatchesFclOutsideAndIsNegativeInside) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-0.25, 0.25);
  const auto probe = std::make_shared<fcl::Sphered>(1e-9);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomShape shape = MakeRandomShape(rng);
    const Eigen::Vector3d p(unit(rng), unit(rng), unit(rng));
    const double d = shape.primitive.SignedDistance(p);
    Eigen::Isometry3d X_p = Eigen::Isometry3d::Identity();
    X_p.translation() = p;
    fcl::CollisionObjectd object_shape(shape.geometry), object_probe(probe, X_p.linear(), p);
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&object_shape, &object_probe, request, result);
    if (d > 1e-4) {
      ++outside;
      EXPECT_NEAR(d, result.min_distance, 1e-4) << "trial " << trial << " at " << p.transpose();
    } else if (d < -1e-4) {
      ++inside;
      EXPECT_TRUE(FclCollide(shape.geometry, Eigen::Isometry3d::Identity(), probe, X_p))
          << "trial " << trial << " at " << p.transpose();
    }
    EXPECT_LE(p.norm() - shape.primitive.BoundingRadius(), std::max(d, 0.0) + 1e-12);
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
}

// VoxelBlocks' answer for the voxels at `centers` against FCL testing every voxel's cube, with FCL
// also deciding the voxels VoxelBlocks leaves open; returns FCL's answer.
bool ExpectTouchesAsFclSays(const RandomShape& shape, const Eigen::Isometry3d& X_BG,
                            const std::vector<Eigen::Vector3d>& centers, double resolution,
                            int trial) {
  const auto cube = std::make_shared<fcl::Boxd>(resolution, resolution, resolution);
  auto cube_touches = [&](const Eigen::Vector3d& p_BoV_B) {
    Eigen::Isometry3d X_BV = Eigen::Isometry3d::Identity();
    X_BV.translation() = p_BoV_B;
    return FclCollide(shape.geometry, X_BG, cube, X_BV);
  };
  bool expected = false;
  for (const Eigen::Vector3d& center : centers) expected = expected || cube_touches(center);
  const VoxelBlocks blocks(centers, resolution);
  EXPECT_EQ(blocks.Touches(shape.primitive, X_BG, cube_touches), expected)
      << "trial " << trial << ", " << centers.size() << " voxels at resolution " << resolution;
  return expected;
}

TEST(VoxelBlocksTest, AgreesWithFclOnEveryVoxelCube) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int touching = 0, clear = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double resolution = std::uniform_real_distribution<double>(0.01, 0.08)(rng);
    const RandomShape shape = MakeRandomShape(rng);
    const Eigen::Isometry3d X_BG = RandomPose(rng, 0.5);
    // Voxels scattered near the shape, so that many land in the shell around its surface.
    std::vector<Eigen::Vector3d> centers;
    const int count = std::uniform_int_distribution<int>(1, 40)(rng);
    for (int i = 0; i < count; ++i) {
      centers.push_back(X_BG.translation() + (shape.primitive.BoundingRadius() + resolution) *
                                                 Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    }
    const bool expected = ExpectTouchesAsFclSays(shape, X_BG, centers, resolution, trial);
    (expected ? touching : clear)++;
  }
  EXPECT_GT(touching, 200);
  EXPECT_GT(clear, 200);
}

// Boxes of voxels on the grid, as a map's clutter is, near the shape: blocks full enough that their
// eighths are skipped or walked by their own balls, with the same answers as every cube tested.
TEST(VoxelBlocksTest, AgreesWithFclOnBoxesOfVoxels) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> side(1, 6);
  int touching = 0, clear = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const double resolution = std::uniform_real_distribution<double>(0.01, 0.05)(rng);
    const RandomShape shape = MakeRandomShape(rng);
    const Eigen::Isometry3d X_BG = RandomPose(rng, 0.5);
    std::vector<Eigen::Vector3d> centers;
    for (int box = 0; box < 3; ++box) {
      const Eigen::Vector3d corner =
          X_BG.translation() + (shape.primitive.BoundingRadius() + 2 * resolution) *
                                   Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      const Eigen::Vector3d snapped = ((corner / resolution).array().floor() + 0.5) * resolution;
      const int nx = side(rng), ny = side(rng), nz = side(rng);
      for (int x = 0; x < nx; ++x) {
        for (int y = 0; y < ny; ++y) {
          for (int z = 0; z < nz; ++z) {
            centers.push_back(snapped + resolution * Eigen::Vector3d(x, y, z));
          }
        }
      }
    }
    const bool expected = ExpectTouchesAsFclSays(shape, X_BG, centers, resolution, trial);
    (expected ? touching : clear)++;
  }
  EXPECT_GT(touching, 100);
  EXPECT_GT(clear, 100);
}

TEST(VoxelBlocksTest, AShapeFarLargerThanTheBlocksIsCheckedAgainstEveryBlock) {
  // 1 mm voxels (8 mm blocks) against a 2 m box: the query walks the occupied blocks instead of
  // the ~10^7 blocks its bounding box covers.
  const std::vector<Eigen::Vector3d> centers = {{0.9, 0.0, 0.0}, {5.0, 5.0, 5.0}};
  const VoxelBlocks blocks(centers, 0.001);
  const PrimitiveShape box = PrimitiveShape::Box(Eigen::Vector3d(2.0, 2.0, 2.0));
  auto never = [](const Eigen::Vector3d&) { return false; };
  EXPECT_TRUE(blocks.Touches(box, Eigen::Isometry3d::Identity(), never));
  Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();
  X_BG.translation() = Eigen::Vector3d(-2.0, 0.0, 0.0);
  EXPECT_FALSE(blocks.Touches(box, X_BG, never));
  EXPECT_FALSE(VoxelBlocks().Touches(box, X_BG, never));
}

}  // namespace
}  // namespace designate::kinematics
