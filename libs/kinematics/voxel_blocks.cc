#include "libs/kinematics/voxel_blocks.h"

#include <algorithm>
#include <cmath>

#include "libs/geometry/grid_key.h"

namespace designate::kinematics {

VoxelBlocks::VoxelBlocks(const std::vector<Eigen::Vector3d>& centers_B, double resolution_m)
    : resolution_m_(resolution_m), block_m_(kVoxelsPerBlockSide * resolution_m) {
  for (const Eigen::Vector3d& center : centers_B) {
    const Eigen::Vector3i coordinates = BlockOf(center);
    Block& block = blocks_[KeyOf(coordinates)];
    block.coordinates = coordinates;
    block.voxels.push_back(center);
    ++count_;
  }
  // Each block's voxels by the eighth of the block they lie in, and the balls around each.
  for (auto& [key, block] : blocks_) {
    const Eigen::Vector3d origin = block.coordinates.cast<double>() * block_m_;
    auto eighth = [&](const Eigen::Vector3d& p_B) {
      const Eigen::Vector3i half = ((p_B - origin) / (0.5 * block_m_)).array().floor().cast<int>();
      const Eigen::Vector3i clamped = half.cwiseMax(0).cwiseMin(1);
      return clamped.x() * 4 + clamped.y() * 2 + clamped.z();
    };
    std::stable_sort(
        block.voxels.begin(), block.voxels.end(),
        [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return eighth(a) < eighth(b); });
    block.bound = BallAround(block.voxels.begin(), block.voxels.end());
    for (uint32_t begin = 0; begin < block.voxels.size();) {
      uint32_t end = begin + 1;
      while (end < block.voxels.size() && eighth(block.voxels[end]) == eighth(block.voxels[begin]))
        ++end;
      block.groups.push_back(
          {BallAround(block.voxels.begin() + begin, block.voxels.begin() + end), begin, end});
      begin = end;
    }
  }
}

VoxelBlocks::Ball VoxelBlocks::BallAround(std::vector<Eigen::Vector3d>::const_iterator begin,
                                          std::vector<Eigen::Vector3d>::const_iterator end) {
  Eigen::AlignedBox3d box;
  for (auto it = begin; it != end; ++it) box.extend(*it);
  return {box.center(), 0.5 * box.diagonal().norm()};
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
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(shape.BoundingRadius() + r_out);
  const Eigen::Vector3i low = BlockOf(X_BG.translation() - reach);
  const Eigen::Vector3i high = BlockOf(X_BG.translation() + reach);
  const Eigen::Isometry3d X_GB = X_BG.inverse();
  const Eigen::Vector3i extent = high - low + Eigen::Vector3i::Ones();
  const double box_blocks = static_cast<double>(extent.x()) * extent.y() * extent.z();
  if (box_blocks > static_cast<double>(blocks_.size())) {
    // A shape large against the blocks: fewer lookups walking the occupied blocks themselves.
    for (const auto& [key, block] : blocks_) {
      const Eigen::Vector3i& c = block.coordinates;
      if ((c.array() < low.array()).any() || (c.array() > high.array()).any()) continue;
      if (BlockTouches(block, shape, X_GB, exact)) return true;
    }
    return false;
  }
  for (int x = low.x(); x <= high.x(); ++x) {
    for (int y = low.y(); y <= high.y(); ++y) {
      for (int z = low.z(); z <= high.z(); ++z) {
        const auto found = blocks_.find(KeyOf({x, y, z}));
        if (found != blocks_.end() && BlockTouches(found->second, shape, X_GB, exact)) return true;
      }
    }
  }
  return false;
}

// A ball of voxel centres is worth walking when its centre is near enough to the shape that one of
// them may touch: the signed distance changes by at most the distance moved.
bool VoxelBlocks::BlockTouches(const Block& block, const PrimitiveShape& shape,
                               const Eigen::Isometry3d& X_GB,
                               const std::function<bool(const Eigen::Vector3d&)>& exact) const {
  const double r_in = 0.5 * resolution_m_;
  const double r_out = r_in * std::sqrt(3.0);
  auto may_touch = [&](const Ball& ball) {
    return shape.SignedDistance(X_GB * ball.center) <= ball.radius + r_out;
  };
  if (!may_touch(block.bound)) return false;
  for (const Group& group : block.groups) {
    if (group.end - group.begin > 1 && block.groups.size() > 1 && !may_touch(group.bound)) continue;
    for (uint32_t i = group.begin; i < group.end; ++i) {
      const Eigen::Vector3d& p_BoV_B = block.voxels[i];
      const double d = shape.SignedDistance(X_GB * p_BoV_B);
      if (d > r_out) continue;
      if (d <= r_in || exact(p_BoV_B)) return true;
    }
  }
  return false;
}

}  // namespace designate::kinematics
