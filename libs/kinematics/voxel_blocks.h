#pragma once

// Occupied voxels of a map grouped into cubic blocks, for collision queries that touch only the
// voxels near a shape. Built once per environment (one pass, no tree); a query walks the blocks
// overlapping the shape's bounding box, skips a block whose every voxel is provably clear of the
// shape (the shape's signed distance to the centre of the ball around the block's voxels, less
// the ball's radius, exceeds a voxel's reach), then so each eighth of the block, and classifies
// the voxels of the rest by their centre's signed distance d to the shape:
//   d > r_out (the voxel's circumscribed radius, res * sqrt(3) / 2): clear, certainly;
//   d <= r_in (the inscribed radius, res / 2): in contact, certainly;
//   between: undecided, and the caller decides exactly (FCL's box-against-shape test).
// So a query answers what an exact cube-against-shape test answers, and pays for the exact test
// only in the thin shell where a cube's corners make the difference.
//
// Frames: voxel centres and shape poses in one frame B. Thread safety: immutable after
// construction; queries may run concurrently.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "libs/geometry/primitive_shape.h"

namespace designate::kinematics {

using geometry::PrimitiveShape;

class VoxelBlocks {
 public:
  VoxelBlocks() = default;
  /// Voxels are cubes of side `resolution_m` centred on `centers_B` (finite, resolution > 0, and
  /// each centre within MaxReach(resolution_m) of the origin on every axis).
  VoxelBlocks(const std::vector<Eigen::Vector3d>& centers_B, double resolution_m);

  /// How far from the origin, per axis, a voxel centre may lie at this resolution, m.
  static double MaxReach(double resolution_m);

  bool empty() const { return count_ == 0; }
  size_t size() const { return count_; }
  double resolution_m() const { return resolution_m_; }

  /// True when some voxel touches `shape` placed at X_BG. `exact(p_BoV_B)` decides a voxel whose
  /// centre's distance leaves the answer open (true: in contact).
  bool Touches(const PrimitiveShape& shape, const Eigen::Isometry3d& X_BG,
               const std::function<bool(const Eigen::Vector3d&)>& exact) const;

 private:
  static constexpr int kVoxelsPerBlockSide = 8;
  using Key = uint64_t;
  // The smallest box around some voxel centres, as the ball about its middle that holds it.
  struct Ball {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double radius = 0.0;
  };
  // The voxels of one eighth of a block (4 x 4 x 4 cells): the block's voxels[begin, end).
  struct Group {
    Ball bound;
    uint32_t begin = 0, end = 0;
  };
  struct Block {
    Eigen::Vector3i coordinates = Eigen::Vector3i::Zero();
    Ball bound;
    std::vector<Group> groups;
    std::vector<Eigen::Vector3d> voxels;  // by group.
  };
  static Ball BallAround(std::vector<Eigen::Vector3d>::const_iterator begin,
                         std::vector<Eigen::Vector3d>::const_iterator end);
  bool BlockTouches(const Block& block, const PrimitiveShape& shape, const Eigen::Isometry3d& X_GB,
                    const std::function<bool(const Eigen::Vector3d&)>& exact) const;
  Key KeyOf(const Eigen::Vector3i& block) const;
  Eigen::Vector3i BlockOf(const Eigen::Vector3d& p_B) const;

  double resolution_m_ = 0.0;
  double block_m_ = 0.0;
  size_t count_ = 0;
  absl::flat_hash_map<Key, Block> blocks_;
};

}  // namespace designate::kinematics
