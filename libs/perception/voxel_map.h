#pragma once

// The map of SPEC step 7: every inserted point, in one fixed frame M (the arm base frame by
// default), in a voxel grid anchored at multiples of the resolution (a fixed bounding box defined
// before any point arrives, so the grid never shifts). Points outside the box are dropped and
// counted. Scans are kept until Clear() or until they are older than max_scan_age_s behind the
// newest scan (then their points are unlinked; nothing is rebuilt).
//
// Structure (docs/perception.md "Map structure"): a hash table from occupied voxel to a list of
// blocks of 18 points, each block holding one scan's points as 16-bit offsets within the voxel,
// and a small table of the bricks of 8x8x8 voxels that hold any, for rays through empty space.
// It answers what the PCL octree it replaced answered (the leaf voxels a ray crosses, the points
// in a voxel or near a point), at 2-3 times PCL's insertion rate, in about 11 bytes a point.
//
// Ray casting (SPEC step 8, ray_cast.h) reads the map through VisitCrossedVoxels and PointsNear;
// no PCL type is used here.
//
// Thread safety: const methods only read, so several threads may cast rays at once; a non-const
// method (Insert, Clear, IndexAt) needs exclusive access. The service serialises access.
// Lifetimes: the map owns its points and indexes; CrossedVoxel indices are valid until the next
// non-const call.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "libs/geometry/spec_defaults.h"

namespace designate::perception {

struct VoxelMapOptions {
  double resolution_m = kDefaultVoxelResolutionM;  // 3 in, the paper's.
  double half_extent_m = 50.0;       // the box is [-h, h]^3 about M's origin (grid-aligned).
  uint64_t max_points = 20'000'000;  // inserting beyond this: RESOURCE_EXHAUSTED.
  double max_scan_age_s = 0.0;       // 0: keep every scan.
  // A voxel keeps at most this many points, the newest scan's always (its older blocks go first):
  // a scene scanned again and again stays the same size. 0: no limit.
  uint32_t max_points_per_voxel = 256;
  // IndexAt refuses a second index that would take more memory than this (docs/limits.md).
  uint64_t max_index_bytes = uint64_t{256} << 20;
};

struct MapStats {
  double resolution_m = 0.0;
  uint64_t points = 0;
  uint64_t occupied_voxels = 0;
  uint32_t scans = 0;
  int64_t newest_scan_stamp_ns = 0;
  Eigen::Vector3d min_bound = Eigen::Vector3d::Zero();  // of the points, M.
  Eigen::Vector3d max_bound = Eigen::Vector3d::Zero();
  uint64_t memory_bytes = 0;  // the map's own storage: blocks in use, voxel table, second index.
};

enum class CastMode { kPaper, kRefined };

struct CastOptions {
  CastMode mode = CastMode::kRefined;
  int min_points = kDefaultMinPointsPerVoxel;  // voxels with fewer are noise.
  double resolution_m = 0.0;  // 0: the map's; otherwise the points are re-indexed at this one.
};

struct CastResult {
  Eigen::Vector3d p_MPoi_M = Eigen::Vector3d::Zero();
  double distance_m = 0.0;  // along the ray from its origin.
  double confidence = 0.0;  // 0..1, refined mode (ray_cast.h); 1 in paper mode.
  int voxels_crossed = 0;   // occupied voxels the ray passes through before the chosen one, and it.
  int voxels_rejected = 0;  // of those, under min_points.
  int points_in_voxel = 0;
  Eigen::Vector3d voxel_center_M = Eigen::Vector3d::Zero();
  int64_t point_index = -1;  // paper mode: the chosen map point.
  bool refined = false;      // refined mode found a surface (else it fell back to the paper point).
  // How sure the refined answer is (refined mode, when refined).
  double fit_rms_m = 0.0;      // of the fitted points about the plane.
  double incidence_rad = 0.0;  // between the ray and the surface normal (pi/2: grazing).
  int points_fitted = 0;       // map points the plane was fitted to.
  double passed_m = 0.0;       // how far the answer lies beyond the first voxel of min_points.
};

class VoxelMap {
 public:
  /// INVALID_ARGUMENT for a resolution or extent that is not positive and finite, or a box of
  /// more than 2^20 voxels a side.
  static absl::StatusOr<std::unique_ptr<VoxelMap>> Create(const VoxelMapOptions& options);
  ~VoxelMap();

  /// Adds the points of one scan (already in M). Non-finite points: INVALID_ARGUMENT and nothing
  /// is added; beyond max_points: RESOURCE_EXHAUSTED and nothing is added. Points outside the
  /// box are dropped; the count is returned.
  absl::StatusOr<uint64_t> Insert(const std::vector<Eigen::Vector3f>& p_M, int64_t stamp_ns);

  void Clear();
  MapStats Stats() const;
  const VoxelMapOptions& options() const { return options_; }
  /// Scans older than this behind the newest are dropped from the next Insert on (a rolling map);
  /// 0 keeps every scan. Negative or not finite: ignored.
  void SetMaxScanAge(double max_scan_age_s) {
    if (max_scan_age_s >= 0 && std::isfinite(max_scan_age_s))
      options_.max_scan_age_s = max_scan_age_s;
  }

  /// A map point: its index (a handle for point(), not the order of insertion) and where it is.
  struct MapPoint {
    int index = 0;
    Eigen::Vector3f p_M = Eigen::Vector3f::Zero();
  };
  /// The map points in each occupied voxel the ray crosses (by index), front to back (by the
  /// distance along the ray at which it enters the voxel), with that distance and the voxel's
  /// centre. Origin outside the box is fine (PCL's trap: handled by clipping to the box).
  struct CrossedVoxel {
    double t_enter = 0.0;
    Eigen::Vector3d center_M = Eigen::Vector3d::Zero();
    std::vector<MapPoint> points;
  };
  /// At another resolution than the map's, the points are indexed at that one: by the index
  /// IndexAt built when it matches, else by a temporary one built for this call (O(points)).
  std::vector<CrossedVoxel> CrossedVoxels(const Eigen::Vector3d& origin_M,
                                          const Eigen::Vector3d& direction_M,
                                          double resolution_m = 0.0) const;
  /// The same voxels in the same order, handed to `visit` one at a time until it returns false:
  /// a cast that stops at the first surface reads nothing of the ray beyond it. `visit` may move
  /// from the voxel it is given.
  void VisitCrossedVoxels(const Eigen::Vector3d& origin_M, const Eigen::Vector3d& direction_M,
                          double resolution_m,
                          const std::function<bool(CrossedVoxel&)>& visit) const;

  /// Keeps a second index of the points at `resolution_m`, for casts at that resolution (one at a
  /// time: it replaces the previous, whose memory goes first; Insert and Clear drop it).
  /// RESOURCE_EXHAUSTED when it would take over options.max_index_bytes (the previous one is
  /// gone then too). INVALID_ARGUMENT for a resolution
  /// that is not positive and finite, or so fine that the box is more than 2^20 voxels a side.
  absl::Status IndexAt(double resolution_m);

  /// Centres of the occupied voxels (map resolution) holding at least min_points points.
  std::vector<Eigen::Vector3d> OccupiedVoxels(int min_points) const;

  /// Where a gather's caller will look, besides the ball: a tube about a line and a slab about a
  /// plane (either or both). Cells whose box lies wholly outside one of them are not read.
  struct Narrowing {
    struct Tube {
      Eigen::Vector3d origin_M = Eigen::Vector3d::Zero();
      Eigen::Vector3d direction_M = Eigen::Vector3d::UnitZ();  // need not be unit.
      double radius = 0.0;
    };
    struct Slab {
      Eigen::Vector3d point_M = Eigen::Vector3d::Zero();
      Eigen::Vector3d normal_M = Eigen::Vector3d::UnitZ();  // need not be unit.
      double half_width = 0.0;
    };
    std::optional<Tube> tube;
    std::optional<Slab> slab;
  };
  /// The points within `radius` of `center` (for surface fits), in no set order. With a
  /// narrowing, every such point that also lies in its tube and slab, and perhaps others of the
  /// ball (those of the cells read); the points keep the order they have without it. A tube or
  /// slab that is not finite, or has a zero direction or normal, narrows nothing.
  std::vector<MapPoint> PointsNear(const Eigen::Vector3d& center_M, double radius,
                                   const Narrowing& narrowing = {}) const;

  /// Where the point with this index is. A point is kept to within 1/131072 of a voxel's side of
  /// where it was inserted (0.6 um at the default 7.62 cm; docs/perception.md "Map structure").
  Eigen::Vector3f point(int index) const;
  /// The box's lower corner: the grid's anchor (a multiple of the resolution).
  Eigen::Vector3d grid_origin() const;

 private:
  explicit VoxelMap(const VoxelMapOptions& options);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  VoxelMapOptions options_;
};

}  // namespace designate::perception
