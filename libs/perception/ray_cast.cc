#include "libs/perception/ray_cast.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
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

const VoxelMap::MapPoint& ClosestToOrigin(const std::vector<VoxelMap::MapPoint>& points,
                                          const Eigen::Vector3d& o) {
  const VoxelMap::MapPoint* best = &points.front();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const VoxelMap::MapPoint& point : points) {
    const double d2 = (point.p_M.cast<double>() - o).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = &point;
    }
  }
  return *best;
}

struct PlaneFit {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // ascending.
  int count = 0;
  double effective_count = 0;  // (sum w)^2 / sum w^2: three heavy points fit any plane exactly.
};

// The map points within 1.5 voxels of the voxel's centre and within `tube` of the ray, each with
// its squared distance from the ray: gathered once for the tubes a fit tries up to that one.
// Points are kept relative to the voxel's centre, so that the fit's moments (of centimetres, not
// of the tens of metres from M's origin) can be summed in one pass without cancelling.
// The squared distance of q from the line through o along the unit d.
double SquaredDistanceFromRay(const Eigen::Vector3d& q, const Eigen::Vector3d& o,
                              const Eigen::Vector3d& d) {
  const Eigen::Vector3d v = q - o;
  return (v - v.dot(d) * d).squaredNorm();
}

struct NearRay {
  Eigen::Vector3d p_CP;  // C: the voxel's centre.
  double off_ray2;
};

struct AroundVoxel {
  Eigen::Vector3d center;
  double tube = 0;  // the widest tube its points serve.
  std::vector<NearRay> points;
};

AroundVoxel PointsAroundVoxel(const VoxelMap& map, const Eigen::Vector3d& o,
                              const Eigen::Vector3d& d, const Eigen::Vector3d& voxel_center,
                              double resolution, double tube) {
  AroundVoxel around{.center = voxel_center, .tube = tube, .points = {}};
  const std::vector<VoxelMap::MapPoint> near =
      map.PointsNear(voxel_center, 1.5 * resolution,
                     {.tube = {{.origin_M = o, .direction_M = d, .radius = tube}}});
  // Every point is written and only those in the tube kept (the next overwrites the others): a
  // test whose outcome the processor cannot guess costs no branch.
  around.points.resize(near.size());
  size_t kept = 0;
  for (const VoxelMap::MapPoint& point : near) {
    const Eigen::Vector3d p = point.p_M.cast<double>();
    const double off_ray2 = SquaredDistanceFromRay(p, o, d);
    around.points[kept] = {p - voxel_center, off_ray2};
    kept += off_ray2 <= tube * tube;
  }
  around.points.resize(kept);
  return around;
}

// A plane fitted (weighted PCA) to the points around the voxel that lie within `tube` of the ray.
PlaneFit FitNearRay(const AroundVoxel& around, double tube) {
  const double sigma = 0.5 * tube;  // weight falloff with distance from the ray.
  const double tube2 = tube * tube, falloff = -0.5 / (sigma * sigma);
  PlaneFit fit;
  double total = 0, total_squares = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // the weighted sums of p_CP, p_CP p_CP^T.
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& [p_CP, off_ray2] : around.points) {
    if (off_ray2 > tube2) continue;
    const double w = std::exp(falloff * off_ray2);
    ++fit.count;
    first += w * p_CP;
    second.noalias() += w * p_CP * p_CP.transpose();
    total += w;
    total_squares += w * w;
  }
  if (fit.count < 3) return fit;
  fit.effective_count = total * total / total_squares;
  const Eigen::Vector3d mean_CP = first / total;
  fit.mean = around.center + mean_CP;
  const Eigen::Matrix3d scatter = second / total - mean_CP * mean_CP.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  fit.normal = eigen.eigenvectors().col(0);
  fit.eigenvalues = eigen.eigenvalues();
  return fit;
}

// Which eighth of the circle, counted from the angle -pi, the direction (x, y) points in:
// floor((atan2(y, x) + pi) / (pi / 4)), without the arctangent, and without a branch (the
// directions of a surface's points about p come in no order the processor could guess).
int Octant(double x, double y) {
  const bool below = y < 0, left = x < 0 || (!below && x == 0);
  const double across = std::abs(x), up = std::abs(y);
  const int quadrant = below ? (left ? 0 : 2) : (left ? 6 : 4);
  const bool second = below == left ? up >= across : up <= across;  // the quadrant's later half.
  return x == 0 && y == 0 ? 4 : quadrant + second;                  // atan2(0, 0) is 0.
}

// Whether the surface's points surround p: seen along the ray, the tube cuts the plane in a disc
// about p; split into eight sectors, no two side by side may be empty (at an edge, half of them
// are: the ray leaves the surface there; sparse sampling leaves single sectors empty). Sectors
// count points, not density, so the sampling's gradient across an oblique surface does not matter.
// The points are gathered afresh within a ball about p (the fit's ball is about the voxel, off p),
// within the tube, and on the plane (within 3 residuals, or a fifth of the tube).
bool Surrounded(const VoxelMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                const PlaneFit& fit, const Eigen::Vector3d& p, double resolution, double tube) {
  constexpr int kSectors = 8;
  constexpr int kMaxEmptyRun = 1;  // two empty sectors side by side (a 90 degree gap): an edge.
  const double rms = std::sqrt(std::max(0.0, fit.eigenvalues[0]));
  const double on_plane = std::max(3 * rms, 0.2 * tube);
  // In-plane axes: e1 along the ray's projection (the disc's long axis on the plane), e2 across.
  Eigen::Vector3d e1 = d - fit.normal.dot(d) * fit.normal;
  if (e1.norm() < 1e-9) e1 = fit.normal.unitOrthogonal();
  e1.normalize();
  const Eigen::Vector3d e2 = fit.normal.cross(e1);
  const double squash = std::abs(fit.normal.dot(d));  // seen along the ray, e1 shrinks by this.
  int filled = 0;
  const VoxelMap::Narrowing narrowing{
      .tube = {{.origin_M = o, .direction_M = d, .radius = tube}},
      .slab = {{.point_M = p, .normal_M = fit.normal, .half_width = on_plane}}};
  for (const VoxelMap::MapPoint& point : map.PointsNear(p, 1.5 * resolution, narrowing)) {
    const Eigen::Vector3d q = point.p_M.cast<double>();
    const Eigen::Vector3d w = q - p;
    const bool counts =  // as a mask, not a branch: the processor cannot guess it.
        (SquaredDistanceFromRay(q, o, d) <= tube * tube) &
        (std::abs(fit.normal.dot(w)) <= on_plane);
    filled |= int{counts} << Octant(squash * w.dot(e1), w.dot(e2));
  }
  int run = 0, longest = 0;
  for (int k = 0; k < 2 * kSectors; ++k) {  // twice round: runs wrap.
    run = (filled >> (k % kSectors)) & 1 ? 0 : run + 1;
    longest = std::max(longest, std::min(run, kSectors));
  }
  return longest <= kMaxEmptyRun;
}

enum class Surface { kFound, kNone, kAmbiguous };

// The ray's intersection with a plane fitted to the points near it around the chosen voxel. The
// points must spread in two directions (one scan line across a surface fits every plane through
// it): the tube around the ray widens, up to 1.2 voxels, until they do. kNone: no surface here
// (look further along the ray); kAmbiguous: at every tube that fits, the ray meets the surface at
// the edge of its points, where it may pass the object by.
Surface RefineOnSurface(const VoxelMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        const Eigen::Vector3d& voxel_center, double resolution, int min_points,
                        CastResult* result) {
  bool ambiguous = false;
  // Most rays are answered at the narrowest tube, whose points are a few cells' worth: the wider
  // ones are gathered only when it fails.
  AroundVoxel around;
  for (const double tube : {0.4 * resolution, 0.8 * resolution, 1.2 * resolution}) {
    if (tube > around.tube) {
      const double gather = around.tube == 0 ? tube : 1.2 * resolution;
      around = PointsAroundVoxel(map, o, d, voxel_center, resolution, gather);
    }
    const PlaneFit fit = FitNearRay(around, tube);
    if (fit.effective_count < std::max(3, min_points)) continue;
    const double spread = 0.15 * tube;  // the middle axis's extent a plane needs.
    if (fit.eigenvalues[1] < spread * spread) continue;
    const double incidence = std::abs(fit.normal.dot(d));
    if (incidence < 0.05) return ambiguous ? Surface::kAmbiguous : Surface::kNone;
    const double t = fit.normal.dot(fit.mean - o) / fit.normal.dot(d);
    const Eigen::Vector3d p = o + t * d;
    // The ray must meet the surface at this voxel (within half a voxel of its box), or it only
    // grazed points of a surface that lies elsewhere.
    if (t <= 0 || ((p - voxel_center).cwiseAbs().array() > resolution).any())
      return ambiguous ? Surface::kAmbiguous : Surface::kNone;
    const double rms = std::sqrt(std::max(0.0, fit.eigenvalues[0]));
    result->p_MPoi_M = p;
    result->distance_m = t;
    result->refined = true;
    result->fit_rms_m = rms;
    result->incidence_rad = std::acos(std::min(1.0, incidence));
    result->points_fitted = fit.count;
    result->confidence = std::clamp(1.0 - rms / (0.5 * resolution), 0.0, 1.0) *
                         std::min(1.0, fit.effective_count / (4.0 * min_points)) *
                         std::min(1.0, incidence / 0.5) * std::sqrt(0.4 * resolution / tube);
    if (Surrounded(map, o, d, fit, p, resolution, tube)) return Surface::kFound;
    ambiguous = true;  // a wider tube may hold the points that fill the gap; an edge stays one.
  }
  return ambiguous ? Surface::kAmbiguous : Surface::kNone;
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
  bool answered = false;
  // A ray in a voxel boundary plane enters the voxels on both sides at once: an edge seen from one
  // of them may be the middle of the surface seen from the other. An ambiguous voxel's verdict
  // waits for the next voxel, to see whether the ray entered it at the same distance.
  std::optional<double> ambiguous_t_enter;
  map.VisitCrossedVoxels(origin_M, d, options.resolution_m, [&](VoxelMap::CrossedVoxel& voxel) {
    if (ambiguous_t_enter) {
      // At the edge of the surface's points the ray may pass the object by to what lies behind
      // it, seen or in the sensor's shadow; a hole in the points (the arm's shadow) looks the
      // same. Neither is safe to answer: the paper point, refined = false.
      if (voxel.t_enter - *ambiguous_t_enter >= 1e-9) return false;
      ambiguous_t_enter.reset();
    }
    ++result.voxels_crossed;
    if (static_cast<int>(voxel.points.size()) < options.min_points) {
      ++result.voxels_rejected;
      return true;
    }
    result.points_in_voxel = static_cast<int>(voxel.points.size());
    result.voxel_center_M = voxel.center_M;
    const VoxelMap::MapPoint& closest = ClosestToOrigin(voxel.points, origin_M);
    result.point_index = closest.index;
    result.p_MPoi_M = closest.p_M.cast<double>();
    result.distance_m = (result.p_MPoi_M - origin_M).dot(d);
    result.confidence = options.mode == CastMode::kPaper ? 1.0 : 0.0;
    if (options.mode == CastMode::kPaper) {
      answered = true;
      return false;
    }
    if (!first_accepted) first_accepted = result;
    const Surface surface =
        RefineOnSurface(map, origin_M, d, voxel.center_M, resolution, options.min_points, &result);
    if (surface == Surface::kFound) {
      result.passed_m = std::max(0.0, result.distance_m - first_accepted->distance_m);
      answered = true;
      return false;
    }
    if (surface == Surface::kAmbiguous) ambiguous_t_enter = voxel.t_enter;
    return true;  // the ray passed this voxel's surface by (or may have): look further along it.
  });
  if (answered) return result;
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
  return geometry::Guarded("the map",
                           [&] { return CastRayUnguarded(map, origin_M, direction_M, options); });
}

}  // namespace designate::perception
