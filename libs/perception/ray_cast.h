#pragma once

// SPEC step 8 on a VoxelMap. The occupied leaf voxels the ray crosses are taken front to back;
// voxels holding fewer than min_points points are noise and skipped; the first voxel left wins.
//
// - Paper mode: in that voxel, the point closest to the ray's origin (the camera). It can sit up
//   to a voxel diagonal off the ray.
// - Refined mode: the same voxel, then a plane fitted (weighted PCA) to the map points near the
//   ray around it, its neighbours included; the answer is the ray's intersection with that plane.
//   The points must spread across the ray in two directions (a single scan line across a surface
//   fits every plane through it): the tube around the ray widens from 0.4 to 1.2 voxels until
//   they do, and hold at least min_points points by effective count ((sum w)^2 / sum w^2, so a
//   few heavy points near the ray do not pass for many). Confidence (0..1) is the product of how
//   planar the points are against the voxel size, how many there are against min_points, how
//   squarely the ray meets the plane, and how narrow the tube stayed; the fit's residual, incidence
//   and point count are reported too. When the ray meets the fitted surface away from the voxel (it
//   grazed points of a surface that lies elsewhere, such as the ground in front of an object), the
//   next voxel along the ray is tried. When the ray meets the fitted surface at the edge of its
//   points (seen along the ray, the surface's points near the intersection leave a gap of 90
//   degrees or more around it), the ray may as well pass the object by to what lies behind it, seen
//   or in the sensor's shadow: the search stops there. (A hole in the points, such as the arm's
//   shadow, looks the same.) When no voxel yields a surface, or the search stopped at an edge, the
//   paper point is returned with refined = false and confidence 0 (the designation refuses it:
//   "click again").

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
