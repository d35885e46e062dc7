#pragma once

// SPEC step 8 on a VoxelMap. The occupied leaf voxels the ray crosses are taken front to back;
// voxels holding fewer than min_points points are noise and skipped; the first voxel left wins.
//
// - Paper mode: in that voxel, the point closest to the ray's origin (the camera). It can sit up
//   to a voxel diagonal off the ray.
// - Refined mode: the same voxel, then a plane fitted (weighted PCA) to the map points near the
//   ray around it, its neighbours included; the answer is the ray's intersection with that plane.
//   Confidence (0..1) is the product of how planar the points are against the voxel size, how
//   many there are against min_points, and how squarely the ray meets the plane. When the ray
//   meets the fitted surface away from the voxel (it grazed points of a surface that lies
//   elsewhere, such as the ground in front of an object), the next voxel along the ray is tried.
//   When no voxel yields a surface, the paper point is returned with refined = false and
//   confidence 0.

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "libs/perception/voxel_map.h"

namespace designate::perception {

/// INVALID_ARGUMENT for an origin or direction that is not finite, a zero direction, min_points
/// < 1 or a negative resolution; FAILED_PRECONDITION for an empty map; NOT_FOUND when no voxel
/// along the ray holds min_points points (the message says how many were crossed and rejected).
absl::StatusOr<CastResult> CastRay(const VoxelMap& map, const Eigen::Vector3d& origin_M,
                                   const Eigen::Vector3d& direction_M, const CastOptions& options);

}  // namespace designate::perception
