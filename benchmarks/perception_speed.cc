// Speed of the map (the perception issue's benchmark): insertion and ray casts on clouds of 1e5,
// 1e6 and 5e6 points, side by side with a plain PCL OctreePointCloudSearch (setInputCloud +
// addPointsFromInputCloud, then getIntersectedVoxelIndices and the nearest point among them)
// and with a brute-force scan of every point. Prints a markdown table; asserts nothing.
// Usage: perception_speed [max_points]
#include <pcl/octree/octree_search.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "benchmarks/stats.h"
#include "hardware_gateway/assets.h"
#include "libs/perception/cloud_batch.h"
#include "libs/perception/ray_cast.h"
#include "libs/robot_model/urdf_parser.h"

namespace {

using namespace designate::perception;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double RssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4096.0 / (1 << 20);
}

// A scene-like cloud: a ground plane and boxes' faces in a 20 m square, 1 cm noise.
std::vector<Eigen::Vector3f> SceneCloud(size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-10, 10), h(0, 1.5f), unit(0, 1);
  std::normal_distribution<float> noise(0, 0.01f);
  std::vector<Eigen::Vector3f> points;
  points.reserve(n);
  while (points.size() < n) {
    if (unit(rng) < 0.6f) {
      points.emplace_back(u(rng), u(rng), noise(rng));
    } else {  // walls of boxes on a 2 m grid.
      const float x = std::round(u(rng) / 2) * 2 + noise(rng);
      points.emplace_back(x, u(rng), h(rng));
    }
  }
  return points;
}

struct Ray {
  Eigen::Vector3d o, d;
};

// A 640x480 depth frame in the camera frame S (z forward): a camera 1.5 m up, pitched 40 degrees
// down, over the scene's ground and a wall 3 m ahead; pixels that see neither give no point.
struct DepthFrame {
  Eigen::Isometry3d X_MS;
  std::vector<std::vector<Eigen::Vector3f>> rows;  // one line per image row, as a sensor sends.
};

DepthFrame MakeDepthFrame() {
  DepthFrame frame;
  const double pitch = 40.0 * M_PI / 180.0;
  // Camera axes in M: z forward and down, x right, y down the image.
  const Eigen::Vector3d forward(std::cos(pitch), 0, -std::sin(pitch)), right(0, -1, 0);
  const Eigen::Vector3d down = forward.cross(right);
  frame.X_MS = Eigen::Isometry3d::Identity();
  frame.X_MS.linear().col(0) = right;
  frame.X_MS.linear().col(1) = down;
  frame.X_MS.linear().col(2) = forward;
  frame.X_MS.translation() = Eigen::Vector3d(0.2, 0, 1.5);
  const double f = 525.0, cx = 319.5, cy = 239.5;
  for (int v = 0; v < 480; ++v) {
    std::vector<Eigen::Vector3f> row;
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d ray_S((u - cx) / f, (v - cy) / f, 1.0);
      const Eigen::Vector3d ray_M = frame.X_MS.linear() * ray_S;
      const Eigen::Vector3d o = frame.X_MS.translation();
      double t = ray_M.z() < 0 ? -o.z() / ray_M.z() : 1e9;            // ground z = 0.
      if (ray_M.x() > 0) t = std::min(t, (3.0 - o.x()) / ray_M.x());  // wall x = 3.
      if (t > 10.0) continue;
      row.push_back((t * ray_S).cast<float>());
    }
    frame.rows.push_back(std::move(row));
  }
  return frame;
}

// Through the whole path a scan takes into the map (CloudBatch: transform, self-filter, insert),
// on the default rig's robot, lines of 1081 points for the scene cloud, rows for the depth frame.
void BenchmarkInsertPath(const std::vector<Eigen::Vector3f>& cloud) {
  auto model = *designate::robot_model::ParseUrdf(
      std::string(designate::hardware::EmbeddedAsset("rigs/eod_rig.urdf")));
  const int base = *model.FindLink("base_link");
  const SelfFilter filter = *SelfFilter::Create(&model, base, {});
  const Eigen::VectorXd q = model.DefaultPositions();
  std::printf(
      "\nThe whole insert path (CloudBatch: transform to M, self-filter on the default rig's "
      "%zu links, insert), one core\n\n",
      model.links().size());
  std::printf("| cloud | points | seconds | million points/s |\n|---|---|---|---|\n");
  {
    std::vector<std::vector<Eigen::Vector3f>> lines;
    for (size_t i = 0; i < cloud.size(); i += 1081) {
      lines.emplace_back(cloud.begin() + i, cloud.begin() + std::min(cloud.size(), i + 1081));
    }
    auto map = *VoxelMap::Create({.resolution_m = 0.0762});
    const auto start = Clock::now();
    CloudBatch batch({.max_points = cloud.size()}, &filter);
    for (auto& line : lines)
      (void)batch.AddLine(Eigen::Isometry3d::Identity(), q, line, line.size(), 0);
    (void)batch.Commit(*map, 1);
    const double seconds = Seconds(start);
    std::printf("| scene, random order | %zu | %.3f | %.2f |\n", cloud.size(), seconds,
                cloud.size() / seconds / 1e6);
  }
  const DepthFrame frame = MakeDepthFrame();
  size_t points = 0;
  for (const auto& row : frame.rows) points += row.size();
  std::vector<double> seconds;
  auto map = *VoxelMap::Create({.resolution_m = 0.0762});
  for (int repeat = 0; repeat < 20; ++repeat) {
    const auto start = Clock::now();
    CloudBatch batch({}, &filter);
    for (const auto& row : frame.rows) (void)batch.AddLine(frame.X_MS, q, row, row.size(), 0);
    (void)batch.Commit(*map, repeat);
    seconds.push_back(Seconds(start));
  }
  const double median = designate::bench::Median(seconds);
  std::printf(
      "| 640x480 depth frame (median of 20, into a map holding the earlier ones) | %zu | %.4f | "
      "%.2f |\n",
      points, median, points / median / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  const size_t max_points = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 5'000'000;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-8, 8);
  std::vector<Ray> rays;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d o(u(rng), u(rng), 2.0 + 0.5 * std::abs(u(rng)));
    const Eigen::Vector3d target(u(rng), u(rng), 0.0);
    rays.push_back({o, (target - o).normalized()});
  }
  std::printf(
      "\nMap speed at resolution 0.0762 m: a ground plane and box walls in a 20 m square (1 cm "
      "noise);\n"
      "200 rays from 2-6 m up towards the ground (brute force: 5 rays); one run, 2-core "
      "machine\n\n");
  std::printf("| points | method | build s | memory MB | cast median ms | casts found |\n");
  std::printf("|--------|--------|---------|-----------|----------------|-------------|\n");
  for (const size_t n : {size_t{100'000}, size_t{1'000'000}, size_t{5'000'000}}) {
    if (n > max_points) break;
    const std::vector<Eigen::Vector3f> cloud = SceneCloud(n, rng);
    {  // Ours: VoxelMap + CastRay (both modes).
      const double before = RssMb();
      const auto start = Clock::now();
      auto map = *VoxelMap::Create({.resolution_m = 0.0762});
      (void)map->Insert(cloud, 1);
      const double build = Seconds(start);
      const double memory = RssMb() - before;
      const MapStats stats = map->Stats();
      std::printf(
          "| %7zu | ours: %.1f bytes a point by the map's own count (%llu voxels) | | | | |\n", n,
          static_cast<double>(stats.memory_bytes) / n,
          static_cast<unsigned long long>(stats.occupied_voxels));
      for (const CastMode mode : {CastMode::kPaper, CastMode::kRefined}) {
        std::vector<double> ms;
        int found = 0;
        for (const Ray& ray : rays) {
          const auto t0 = Clock::now();
          found += CastRay(*map, ray.o, ray.d, {.mode = mode}).ok();
          ms.push_back(1e3 * Seconds(t0));
        }
        std::printf("| %7zu | ours, %s | %7.2f | %9.0f | %14.3f | %5d/%zu |\n", n,
                    mode == CastMode::kPaper ? "paper" : "refined", build, memory,
                    designate::bench::Median(ms), found, rays.size());
      }
    }
    {  // Plain PCL: build, then every point of every intersected voxel; the nearest wins (no noise
       // rejection).
      const double before = RssMb();
      const auto start = Clock::now();
      auto pcl_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      pcl_cloud->reserve(n);
      for (const auto& p : cloud) pcl_cloud->emplace_back(p.x(), p.y(), p.z());
      pcl::octree::OctreePointCloudSearch<pcl::PointXYZ> octree(0.0762);
      octree.setInputCloud(pcl_cloud);
      octree.addPointsFromInputCloud();
      const double build = Seconds(start);
      const double memory = RssMb() - before;
      std::vector<double> ms;
      int found = 0;
      for (const Ray& ray : rays) {
        const auto t0 = Clock::now();
        pcl::Indices indices;
        octree.getIntersectedVoxelIndices(ray.o.cast<float>(), ray.d.cast<float>(), indices);
        double best = 1e18;
        for (int i : indices)
          best = std::min(best,
                          ((*pcl_cloud)[i].getVector3fMap().cast<double>() - ray.o).squaredNorm());
        found += !indices.empty();
        ms.push_back(1e3 * Seconds(t0));
      }
      std::printf("| %7zu | PCL getIntersectedVoxelIndices | %7.2f | %9.0f | %14.3f | %5d/%zu |\n",
                  n, build, memory, designate::bench::Median(ms), found, rays.size());
    }
    {  // Brute force: every point against the voxel boxes along the ray, no index.
      std::vector<double> ms;
      int found = 0;
      const double res = 0.0762;
      for (int r = 0; r < 5; ++r) {
        const Ray& ray = rays[r];
        const auto t0 = Clock::now();
        double best_t = 1e18;
        for (const auto& pf : cloud) {
          const Eigen::Vector3d p = pf.cast<double>();
          const Eigen::Vector3d lo = (p / res).array().floor() * res, hi = lo.array() + res;
          double a = 0, b = 1e18;
          bool hit = true;
          for (int k = 0; k < 3 && hit; ++k) {
            double ta = (lo[k] - ray.o[k]) / ray.d[k], tb = (hi[k] - ray.o[k]) / ray.d[k];
            if (ta > tb) std::swap(ta, tb);
            a = std::max(a, ta);
            b = std::min(b, tb);
            hit = a <= b;
          }
          if (hit) best_t = std::min(best_t, a);
        }
        found += best_t < 1e17;
        ms.push_back(1e3 * Seconds(t0));
      }
      std::printf("| %7zu | brute force (no min_points) | %7s | %9s | %14.1f | %5d/5 |\n", n, "-",
                  "-", designate::bench::Median(ms), found);
    }
  }
  BenchmarkInsertPath(SceneCloud(std::min<size_t>(max_points, 5'000'000), rng));
  return 0;
}
