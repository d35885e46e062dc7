#include "libs/perception/ray_cast.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "libs/geometry/guarded.h"

namespace designate::perception {
namespace {

absl::Status CheckInputs(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const CastOptions& options) {
  if (!o.allFinite()) return absl::InvalidArgumentError("the ray's origin is not finite");
  if (!d.allFinite()) return absl::InvalidArgumentError("the ray's direction is not finite");
  if (d.norm() < 1e-12) return absl::InvalidArgumentError("the ray's direction is zero");
  if (options.min_points < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("min_points must be >= 1, got ", options.min_points));
  }
  if (!(options.resolution_m >= 0) || !std::isfinite(options.resolution_m)) {
    return absl::InvalidArgumentError(
        absl::StrCat("resolution_m must be >= 0, got ", options.resolution_m));
  }
  return absl::OkStatus();
}

int ClosestToOrigin(const VoxelMap& map, const std::vector<int>& indices,
                    const Eigen::Vector3d& o) {
  int best = indices.front();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i : indices) {
    const double d2 = (map.point(i).cast<double>() - o).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

// The ray's intersection with a plane fitted to the points near it around the chosen voxel.
bool RefineOnSurface(const VoxelMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     const Eigen::Vector3d& voxel_center, double resolution, int min_points,
                     CastResult* result) {
  const double radius = 1.5 * resolution;
  const double sigma = 0.2 * resolution;  // weight falloff with distance from the ray.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double total = 0;
  std::vector<std::pair<Eigen::Vector3d, double>> weighted;
  for (int i : map.PointsNear(voxel_center, radius)) {
    const Eigen::Vector3d p = map.point(i).cast<double>();
    const Eigen::Vector3d v = p - o;
    const double off_ray = (v - v.dot(d) * d).norm();
    if (off_ray > 0.4 * resolution) continue;
    const double w = std::exp(-0.5 * off_ray * off_ray / (sigma * sigma));
    weighted.emplace_back(p, w);
    mean += w * p;
    total += w;
  }
  if (static_cast<int>(weighted.size()) < std::max(3, min_points)) return false;
  mean /= total;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& [p, w] : weighted) scatter += w * (p - mean) * (p - mean).transpose();
  scatter /= total;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  const Eigen::Vector3d normal = eigen.eigenvectors().col(0);
  const double incidence = std::abs(normal.dot(d));
  if (incidence < 0.05 || eigen.eigenvalues()[1] < 1e-12) return false;
  const double t = normal.dot(mean - o) / normal.dot(d);
  const Eigen::Vector3d p = o + t * d;
  // The ray must meet the surface at this voxel (within half a voxel of its box), or it only
  // grazed points of a surface that lies elsewhere.
  if (t <= 0 || ((p - voxel_center).cwiseAbs().array() > resolution).any()) return false;
  const double rms = std::sqrt(std::max(0.0, eigen.eigenvalues()[0]));
  result->p_MPoi_M = p;
  result->distance_m = t;
  result->refined = true;
  result->confidence = std::clamp(1.0 - rms / (0.5 * resolution), 0.0, 1.0) *
                       std::min(1.0, weighted.size() / (4.0 * min_points)) *
                       std::min(1.0, incidence / 0.5);
  return true;
}

}  // namespace

static absl::StatusOr<CastResult> CastRayUnguarded(const VoxelMap& map,
                                                   const Eigen::Vector3d& origin_M,
                                                   const Eigen::Vector3d& direction_M,
                                                   const CastOptions& options) {
  if (absl::Status s = CheckInputs(origin_M, direction_M, options); !s.ok()) return s;
  if (map.Stats().points == 0)
    return absl::FailedPreconditionError("the map is empty: insert a scan first");
  const Eigen::Vector3d d = direction_M.normalized();
  const double resolution =
      options.resolution_m > 0 ? options.resolution_m : map.options().resolution_m;
  CastResult result;
  std::optional<CastResult> first_accepted;  // the paper answer, refined mode's fallback.
  for (const VoxelMap::CrossedVoxel& voxel : map.CrossedVoxels(origin_M, d, options.resolution_m)) {
    ++result.voxels_crossed;
    if (static_cast<int>(voxel.indices.size()) < options.min_points) {
      ++result.voxels_rejected;
      continue;
    }
    result.points_in_voxel = static_cast<int>(voxel.indices.size());
    result.voxel_center_M = voxel.center_M;
    result.point_index = ClosestToOrigin(map, voxel.indices, origin_M);
    result.p_MPoi_M = map.point(static_cast<int>(result.point_index)).cast<double>();
    result.distance_m = (result.p_MPoi_M - origin_M).dot(d);
    result.confidence = options.mode == CastMode::kPaper ? 1.0 : 0.0;
    if (options.mode == CastMode::kPaper) return result;
    if (!first_accepted) first_accepted = result;
    if (RefineOnSurface(map, origin_M, d, voxel.center_M, resolution, options.min_points, &result))
      return result;
    // The ray passed this voxel's surface by: look further along it.
  }
  if (first_accepted) {
    first_accepted->voxels_crossed = result.voxels_crossed;
    first_accepted->voxels_rejected = result.voxels_rejected;
    return *first_accepted;
  }
  return absl::NotFoundError(absl::StrCat(
      "the ray crossed ", result.voxels_crossed, " occupied voxels, ", result.voxels_rejected,
      " of them under min_points ", options.min_points, ", and hit nothing"));
}

absl::StatusOr<CastResult> CastRay(const VoxelMap& map, const Eigen::Vector3d& origin_M,
                                   const Eigen::Vector3d& direction_M, const CastOptions& options) {
  return geometry::Guarded("PCL",
                           [&] { return CastRayUnguarded(map, origin_M, direction_M, options); });
}

}  // namespace designate::perception
