#pragma once

// Occupied voxels of a map grouped into cubic blocks, for collision queries that touch only the
// voxels near a shape. Built once per environment (one pass, no tree); a query walks the blocks
// overlapping the shape's bounding box, skips a block whose every voxel is provably clear of the
// shape, and classifies the voxels of the rest by their centre's signed distance d to the shape:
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
  Key KeyOf(const Eigen::Vector3i& block) const;
  Eigen::Vector3i BlockOf(const Eigen::Vector3d& p_B) const;

  double resolution_m_ = 0.0;
  double block_m_ = 0.0;
  size_t count_ = 0;
  absl::flat_hash_map<Key, std::vector<Eigen::Vector3d>> blocks_;
};

}  // namespace designate::kinematics
