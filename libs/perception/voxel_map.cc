#include "libs/perception/voxel_map.h"

#include <pcl/octree/octree_search.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "absl/strings/str_cat.h"
#include "libs/geometry/guarded.h"

namespace designate::perception {
namespace {

using Octree = pcl::octree::OctreePointCloudSearch<pcl::PointXYZ>;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

struct Scan {
  int64_t stamp_ns = 0;
  size_t begin = 0, end = 0;  // point index range.
};

// Entry and exit distances of a ray through an axis-aligned box; empty when it misses.
bool ClipToBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi, double* t_enter, double* t_exit) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  *t_enter = t0;
  *t_exit = t1;
  return t0 <= t1;
}

}  // namespace

struct VoxelMap::Impl {
  Cloud::Ptr cloud = std::make_shared<Cloud>();
  std::unique_ptr<Octree> octree;
  double other_resolution = 0;    // of `other`, when it is set.
  std::unique_ptr<Octree> other;  // IndexAt's second index.
  std::vector<Scan> scans;
  Eigen::Vector3d lo, hi;  // the box.
  Eigen::Vector3f min_point, max_point;

  std::unique_ptr<Octree> MakeOctree(double resolution) const {
    auto tree = std::make_unique<Octree>(resolution);
    tree->defineBoundingBox(lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    return tree;
  }
  std::unique_ptr<Octree> IndexedAt(double resolution) const {
    std::unique_ptr<Octree> tree = MakeOctree(resolution);
    tree->setInputCloud(cloud);
    tree->addPointsFromInputCloud();
    return tree;
  }
  void ResetBounds() {
    min_point = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
    max_point = -min_point;
  }
};

VoxelMap::VoxelMap(const VoxelMapOptions& options)
    : impl_(std::make_unique<Impl>()), options_(options) {}
VoxelMap::~VoxelMap() = default;

absl::StatusOr<std::unique_ptr<VoxelMap>> VoxelMap::Create(const VoxelMapOptions& options) {
  if (!std::isfinite(options.resolution_m) || options.resolution_m <= 0 ||
      !std::isfinite(options.half_extent_m) || options.half_extent_m <= 0 ||
      !(options.max_scan_age_s >= 0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the map needs a resolution and half extent > 0 and an age >= 0, got ",
        options.resolution_m, ", ", options.half_extent_m, " and ", options.max_scan_age_s));
  }
  const double cells = std::ceil(options.half_extent_m / options.resolution_m);
  if (2 * cells > (1 << 20)) {
    return absl::InvalidArgumentError(absl::StrCat("a ", 2 * options.half_extent_m, " m box at ",
                                                   options.resolution_m,
                                                   " m is more than 2^20 voxels a side"));
  }
  std::unique_ptr<VoxelMap> map(new VoxelMap(options));
  // The box's corners are multiples of the resolution, so voxel boundaries are too.
  map->impl_->lo = Eigen::Vector3d::Constant(-cells * options.resolution_m);
  map->impl_->hi = Eigen::Vector3d::Constant(cells * options.resolution_m);
  map->Clear();
  return map;
}

void VoxelMap::Clear() {
  impl_->cloud = std::make_shared<Cloud>();
  impl_->octree = impl_->MakeOctree(options_.resolution_m);
  impl_->octree->setInputCloud(impl_->cloud);
  impl_->other.reset();
  impl_->scans.clear();
  impl_->ResetBounds();
}

absl::StatusOr<uint64_t> VoxelMap::Insert(const std::vector<Eigen::Vector3f>& p_M,
                                          int64_t stamp_ns) {
  for (size_t i = 0; i < p_M.size(); ++i) {
    if (!p_M[i].allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("point ", i, " is not finite"));
    }
  }
  if (impl_->cloud->size() + p_M.size() > options_.max_points) {
    return absl::ResourceExhaustedError(
        absl::StrCat("the map holds ", impl_->cloud->size(), " points; ", p_M.size(),
                     " more would pass its limit of ", options_.max_points));
  }
  const Eigen::Vector3f lo = impl_->lo.cast<float>(), hi = impl_->hi.cast<float>();
  Scan scan{stamp_ns, impl_->cloud->size(), impl_->cloud->size()};
  uint64_t outside = 0;
  const absl::Status added = geometry::Guarded("PCL", [&] {
    for (const Eigen::Vector3f& p : p_M) {
      if ((p.array() <= lo.array()).any() || (p.array() >= hi.array()).any()) {
        ++outside;
        continue;
      }
      impl_->octree->addPointToCloud(pcl::PointXYZ(p.x(), p.y(), p.z()), impl_->cloud);
      impl_->min_point = impl_->min_point.cwiseMin(p);
      impl_->max_point = impl_->max_point.cwiseMax(p);
    }
    return absl::OkStatus();
  });
  // A failure inside PCL (out of memory, say) keeps the points added before it, unrecorded as a
  // scan: ClearMap empties them.
  if (!added.ok()) return added;
  scan.end = impl_->cloud->size();
  impl_->scans.push_back(scan);
  impl_->other.reset();
  if (options_.max_scan_age_s > 0) {
    int64_t newest = 0;
    for (const Scan& s : impl_->scans) newest = std::max(newest, s.stamp_ns);
    const int64_t cutoff = newest - static_cast<int64_t>(options_.max_scan_age_s * 1e9);
    if (std::any_of(impl_->scans.begin(), impl_->scans.end(),
                    [&](const Scan& s) { return s.stamp_ns < cutoff; })) {
      std::vector<Scan> kept;
      for (const Scan& s : impl_->scans) {
        if (s.stamp_ns >= cutoff) kept.push_back(s);
      }
      Cloud::Ptr old = impl_->cloud;
      std::vector<Scan> old_scans = kept;
      Clear();
      for (const Scan& s : old_scans) {
        Scan moved{s.stamp_ns, impl_->cloud->size(), 0};
        for (size_t i = s.begin; i < s.end; ++i) {
          impl_->octree->addPointToCloud((*old)[i], impl_->cloud);
          impl_->min_point = impl_->min_point.cwiseMin((*old)[i].getVector3fMap());
          impl_->max_point = impl_->max_point.cwiseMax((*old)[i].getVector3fMap());
        }
        moved.end = impl_->cloud->size();
        impl_->scans.push_back(moved);
      }
    }
  }
  return outside;
}

MapStats VoxelMap::Stats() const {
  MapStats stats;
  stats.resolution_m = options_.resolution_m;
  stats.points = impl_->cloud->size();
  stats.occupied_voxels = impl_->octree->getLeafCount();
  stats.scans = static_cast<uint32_t>(impl_->scans.size());
  for (const Scan& s : impl_->scans)
    stats.newest_scan_stamp_ns = std::max(stats.newest_scan_stamp_ns, s.stamp_ns);
  if (stats.points > 0) {
    stats.min_bound = impl_->min_point.cast<double>();
    stats.max_bound = impl_->max_point.cast<double>();
  }
  return stats;
}

absl::Status VoxelMap::IndexAt(double resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("resolution_m must be > 0, got ", resolution_m));
  }
  if (impl_->hi.x() / resolution_m > (1 << 19)) {
    return absl::InvalidArgumentError(absl::StrCat("resolution_m ", resolution_m,
                                                   " makes the map's ", 2 * impl_->hi.x(),
                                                   " m box more than 2^20 voxels a side"));
  }
  if (resolution_m == options_.resolution_m) return absl::OkStatus();
  if (impl_->other && impl_->other_resolution == resolution_m) return absl::OkStatus();
  return geometry::Guarded("PCL", [&] {
    impl_->other = impl_->IndexedAt(resolution_m);
    impl_->other_resolution = resolution_m;
    return absl::OkStatus();
  });
}

std::vector<VoxelMap::CrossedVoxel> VoxelMap::CrossedVoxels(const Eigen::Vector3d& origin_M,
                                                            const Eigen::Vector3d& direction_M,
                                                            double resolution_m) const {
  std::vector<CrossedVoxel> crossed;
  const Octree* tree = impl_->octree.get();
  std::unique_ptr<Octree> temporary;
  double resolution = options_.resolution_m;
  if (resolution_m > 0 && resolution_m != options_.resolution_m) {
    resolution = resolution_m;
    if (impl_->other && impl_->other_resolution == resolution_m) {
      tree = impl_->other.get();
    } else {
      temporary = impl_->IndexedAt(resolution_m);
      tree = temporary.get();
    }
  }
  if (impl_->cloud->empty()) return crossed;
  const Eigen::Vector3d d = direction_M.normalized();
  // PCL's traversal misbehaves for rays that start outside the octree: start inside the box.
  double t0 = 0, t1 = 0;
  if (!ClipToBox(origin_M, d, impl_->lo, impl_->hi, &t0, &t1)) return crossed;
  const Eigen::Vector3d start = origin_M + (t0 + 1e-9) * d;
  pcl::octree::OctreePointCloudSearch<pcl::PointXYZ>::AlignedPointTVector centers;
  tree->getIntersectedVoxelCenters(start.cast<float>(), d.cast<float>(), centers);
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(resolution / 2);
  for (const pcl::PointXYZ& c : centers) {
    CrossedVoxel voxel;
    voxel.center_M = c.getVector3fMap().cast<double>();
    double enter = 0, exit = 0;
    if (!ClipToBox(origin_M, d, voxel.center_M - half, voxel.center_M + half, &enter, &exit))
      continue;
    voxel.t_enter = enter;
    const_cast<Octree*>(tree)->voxelSearch(
        c, voxel.indices);  // PCL declares it non-const; it reads only.
    if (voxel.indices.empty()) continue;
    std::sort(voxel.indices.begin(), voxel.indices.end());  // PCL leaves them unsorted.
    crossed.push_back(std::move(voxel));
  }
  std::stable_sort(
      crossed.begin(), crossed.end(),
      [](const CrossedVoxel& a, const CrossedVoxel& b) { return a.t_enter < b.t_enter; });
  return crossed;
}

std::vector<Eigen::Vector3d> VoxelMap::OccupiedVoxels(int min_points) const {
  std::vector<Eigen::Vector3d> centers;
  for (auto it = impl_->octree->leaf_depth_begin(); it != impl_->octree->leaf_depth_end(); ++it) {
    const auto& leaf = it.getLeafContainer();
    if (static_cast<int>(leaf.getSize()) < min_points) continue;
    Eigen::Vector3f lo, hi;
    impl_->octree->getVoxelBounds(it, lo, hi);
    centers.push_back(((lo + hi) / 2).cast<double>());
  }
  return centers;
}

std::vector<int> VoxelMap::PointsNear(const Eigen::Vector3d& center_M, double radius) const {
  std::vector<int> indices;
  std::vector<float> distances;
  if (impl_->cloud->empty()) return indices;
  const pcl::PointXYZ c(static_cast<float>(center_M.x()), static_cast<float>(center_M.y()),
                        static_cast<float>(center_M.z()));
  impl_->octree->radiusSearch(c, radius, indices, distances);
  return indices;
}

const Eigen::Vector3f& VoxelMap::point(int index) const {
  return reinterpret_cast<const Eigen::Vector3f&>((*impl_->cloud)[index].data[0]);
}

Eigen::Vector3d VoxelMap::grid_origin() const { return impl_->lo; }

}  // namespace designate::perception
