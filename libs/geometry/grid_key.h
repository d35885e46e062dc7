#pragma once

// Integer grid cells packed into one 64-bit key, 21 bits an axis, for hash tables of voxels: a
// cell's coordinates must lie in [-kGridKeyReach, kGridKeyReach) on every axis. The voxel map
// (perception) and the collision checker's voxel blocks (kinematics) key their cells by it.

#include <Eigen/Core>
#include <cstdint>

namespace designate::geometry {

inline constexpr int kGridKeyBits = 21;
inline constexpr int64_t kGridKeyReach = int64_t{1} << (kGridKeyBits - 1);

using GridCell = Eigen::Matrix<int64_t, 3, 1>;

inline uint64_t GridKey(const GridCell& cell) {
  uint64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    key = (key << kGridKeyBits) | static_cast<uint64_t>(cell[axis] + kGridKeyReach);
  }
  return key;
}

inline GridCell CellOfGridKey(uint64_t key) {
  GridCell cell;
  for (int axis = 2; axis >= 0; --axis) {
    cell[axis] = static_cast<int64_t>(key & ((uint64_t{1} << kGridKeyBits) - 1)) - kGridKeyReach;
    key >>= kGridKeyBits;
  }
  return cell;
}

}  // namespace designate::geometry
