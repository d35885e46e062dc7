#include "libs/kinematics/voxel_blocks.h"

#include <cmath>

#include "libs/geometry/grid_key.h"

namespace designate::kinematics {

VoxelBlocks::VoxelBlocks(const std::vector<Eigen::Vector3d>& centers_B, double resolution_m)
    : resolution_m_(resolution_m), block_m_(kVoxelsPerBlockSide * resolution_m) {
  for (const Eigen::Vector3d& center : centers_B) {
    blocks_[KeyOf(BlockOf(center))].push_back(center);
    ++count_;
  }
}

double VoxelBlocks::MaxReach(double resolution_m) {
  return static_cast<double>(geometry::kGridKeyReach - 2) * kVoxelsPerBlockSide * resolution_m;
}

Eigen::Vector3i VoxelBlocks::BlockOf(const Eigen::Vector3d& p_B) const {
  const Eigen::Vector3d cell = (p_B / block_m_).array().floor();
  const Eigen::Vector3d limit = Eigen::Vector3d::Constant(geometry::kGridKeyReach - 1);
  return cell.cwiseMax(-limit).cwiseMin(limit).cast<int>();
}

VoxelBlocks::Key VoxelBlocks::KeyOf(const Eigen::Vector3i& block) const {
  return geometry::GridKey(block.cast<int64_t>());
}

bool VoxelBlocks::Touches(const PrimitiveShape& shape, const Eigen::Isometry3d& X_BG,
                          const std::function<bool(const Eigen::Vector3d&)>& exact) const {
  if (count_ == 0) return false;
  const double r_in = 0.5 * resolution_m_;
  const double r_out = r_in * std::sqrt(3.0);
  // A voxel centre in a block lies within this distance of the block's centre.
  const double block_radius = 0.5 * block_m_ * std::sqrt(3.0);
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(shape.BoundingRadius() + r_out);
  const Eigen::Vector3i low = BlockOf(X_BG.translation() - reach);
  const Eigen::Vector3i high = BlockOf(X_BG.translation() + reach);
  const Eigen::Isometry3d X_GB = X_BG.inverse();
  // A block is worth walking when its centre is near enough that one of its voxels may touch.
  auto block_touches = [&](const Eigen::Vector3i& block,
                           const std::vector<Eigen::Vector3d>& voxels) {
    const Eigen::Vector3d p_BoC_B = (block.cast<double>().array() + 0.5) * block_m_;
    if (shape.SignedDistance(X_GB * p_BoC_B) > block_radius + r_out) return false;
    for (const Eigen::Vector3d& p_BoV_B : voxels) {
      const double d = shape.SignedDistance(X_GB * p_BoV_B);
      if (d > r_out) continue;
      if (d <= r_in || exact(p_BoV_B)) return true;
    }
    return false;
  };
  const Eigen::Vector3i extent = high - low + Eigen::Vector3i::Ones();
  const double box_blocks = static_cast<double>(extent.x()) * extent.y() * extent.z();
  if (box_blocks > static_cast<double>(blocks_.size())) {
    // A shape large against the blocks: fewer lookups walking the occupied blocks themselves.
    for (const auto& [key, voxels] : blocks_) {
      const Eigen::Vector3i block = BlockOf(voxels.front());
      if ((block.array() < low.array()).any() || (block.array() > high.array()).any()) continue;
      if (block_touches(block, voxels)) return true;
    }
    return false;
  }
  for (int x = low.x(); x <= high.x(); ++x) {
    for (int y = low.y(); y <= high.y(); ++y) {
      for (int z = low.z(); z <= high.z(); ++z) {
        const auto found = blocks_.find(KeyOf({x, y, z}));
        if (found != blocks_.end() && block_touches({x, y, z}, found->second)) return true;
      }
    }
  }
  return false;
}

}  // namespace designate::kinematics
