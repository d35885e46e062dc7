#include "hardware_gateway/sim/depth_models.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace designate::hardware {
namespace {

struct DepthPixel {
  double z = std::numeric_limits<double>::infinity();  // true depth; inf: no surface.
  double cos_incidence = 1;  // cosine of the angle between the ray and the surface normal.
};

// The unit ray through pixel (u, v) in the camera frame.
Eigen::Vector3d PixelRay_C(double u, double v, const DepthCameraOptions& o) {
  return Eigen::Vector3d((u - o.cx) / o.fx, (v - o.cy) / o.fy, 1.0).normalized();
}

// The shapes a tile of pixels [u0, u1) x [v0, v1) can see: those meeting the cone around the
// tile's centre ray that holds every pixel's ray (the tile's corners bound the angle).
std::vector<int> TileShapes(const ShapeSet& world, const Eigen::Isometry3d& X_WC,
                            const DepthCameraOptions& o, int u0, int v0, int u1, int v1) {
  const Eigen::Vector3d axis_C = PixelRay_C(0.5 * (u0 + u1 - 1), 0.5 * (v0 + v1 - 1), o);
  double half_angle = 0;
  for (const double u : {u0 - 0.5, u1 - 0.5}) {
    for (const double v : {v0 - 0.5, v1 - 0.5}) {
      const double c = std::clamp(axis_C.dot(PixelRay_C(u, v, o)), -1.0, 1.0);
      half_angle = std::max(half_angle, std::acos(c));
    }
  }
  return world.ShapesInCone(X_WC.translation(), X_WC.linear() * axis_C, half_angle + 1e-6);
}

// The true depth image: z of the first surface along each pixel's ray, and its incidence. The
// image is cast tile by tile, each against the shapes its cone of rays can meet.
std::vector<DepthPixel> TrueDepth(const ShapeSet& world, const Eigen::Isometry3d& X_WC,
                                  const DepthCameraOptions& o) {
  constexpr int kTile = 16;
  std::vector<DepthPixel> depth(static_cast<size_t>(o.width) * o.height);
  const Eigen::Vector3d origin_W = X_WC.translation();
  for (int v0 = 0; v0 < o.height; v0 += kTile) {
    for (int u0 = 0; u0 < o.width; u0 += kTile) {
      const int u1 = std::min(u0 + kTile, o.width), v1 = std::min(v0 + kTile, o.height);
      const std::vector<int> shapes = TileShapes(world, X_WC, o, u0, v0, u1, v1);
      for (int v = v0; v < v1; ++v) {
        for (int u = u0; u < u1; ++u) {
          const Eigen::Vector3d ray_C((u - o.cx) / o.fx, (v - o.cy) / o.fy, 1.0);
          const double scale = ray_C.norm();  // distance along the unit ray per metre of z.
          const Eigen::Vector3d d_W = X_WC.linear() * (ray_C / scale);
          // Start at 1 mm so the sensor's own housing (which holds the origin) is never seen.
          const std::optional<RayHit> hit =
              world.CastAmong(origin_W, d_W, 1e-3, o.max_range_m * scale, shapes);
          if (!hit) continue;
          DepthPixel& p = depth[static_cast<size_t>(v) * o.width + u];
          p.z = hit->distance / scale;
          p.cos_incidence = std::min(1.0, std::abs(hit->normal_W.dot(d_W)));
        }
      }
    }
  }
  return depth;
}

bool AtDepthEdge(const std::vector<DepthPixel>& depth, int u, int v, const DepthCameraOptions& o) {
  const double z = depth[static_cast<size_t>(v) * o.width + u].z;
  constexpr int kDu[4] = {1, -1, 0, 0}, kDv[4] = {0, 0, 1, -1};
  for (int k = 0; k < 4; ++k) {
    const int nu = u + kDu[k], nv = v + kDv[k];
    if (nu < 0 || nv < 0 || nu >= o.width || nv >= o.height) continue;
    const double nz = depth[static_cast<size_t>(nv) * o.width + nu].z;
    if (!std::isfinite(nz) || std::abs(nz - z) > o.edge_jump_ratio * z) return true;
  }
  return false;
}

}  // namespace

std::vector<Eigen::Vector3f> SimulateDepthFrame(const ShapeSet& world,
                                                const Eigen::Isometry3d& X_WC,
                                                const DepthCameraOptions& o, uint64_t seed) {
  const std::vector<DepthPixel> depth = TrueDepth(world, X_WC, o);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> unit_noise(0.0, 1.0);
  const double fb = o.fx * o.baseline_m;  // disparity (px) times depth (m).
  const double min_cos_incidence = std::cos(o.max_incidence_rad);
  std::vector<Eigen::Vector3f> points;
  points.reserve(depth.size());
  for (int v = 0; v < o.height; ++v) {
    for (int u = 0; u < o.width; ++u) {
      // Draw every variate for every pixel so one pixel's outcome never shifts another's.
      const double u_drop = uniform(rng), n = unit_noise(rng);
      const DepthPixel& p = depth[static_cast<size_t>(v) * o.width + u];
      if (!std::isfinite(p.z) || u_drop < o.dropout || p.cos_incidence < min_cos_incidence ||
          AtDepthEdge(depth, u, v, o)) {
        continue;
      }
      double z = p.z + n * o.axial_noise_per_m * p.z * p.z;
      if (o.disparity_step_px > 0 && z > 0) {
        const double disparity = std::round(fb / z / o.disparity_step_px) * o.disparity_step_px;
        if (disparity <= 0) continue;
        z = fb / disparity;
      }
      if (z < o.min_range_m || z > o.max_range_m) continue;
      points.emplace_back(static_cast<float>((u - o.cx) / o.fx * z),
                          static_cast<float>((v - o.cy) / o.fy * z), static_cast<float>(z));
    }
  }
  return points;
}

std::vector<Eigen::Vector3f> SimulateLidarRevolution(const ShapeSet& world,
                                                     const Eigen::Isometry3d& X_WS,
                                                     const SpinningLidarOptions& o, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, o.noise_sigma_m);
  const int columns = std::max(1, static_cast<int>(std::lround(2 * M_PI / o.azimuth_step_rad)));
  std::vector<Eigen::Vector3f> points;
  points.reserve(static_cast<size_t>(columns) * o.beams);
  for (int c = 0; c < columns; ++c) {
    const double azimuth = -M_PI + (c + 0.5) * 2 * M_PI / columns;
    for (int b = 0; b < o.beams; ++b) {
      const double u_drop = uniform(rng), n = noise(rng);
      const double elevation =
          o.beams == 1 ? 0.5 * (o.min_elevation_rad + o.max_elevation_rad)
                       : o.min_elevation_rad +
                             b * (o.max_elevation_rad - o.min_elevation_rad) / (o.beams - 1);
      const Eigen::Vector3d d_S(std::cos(elevation) * std::cos(azimuth),
                                std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const std::optional<RayHit> hit =
          world.Cast(X_WS.translation(), X_WS.linear() * d_S, 1e-3, o.max_range_m);
      if (!hit || u_drop < o.dropout) continue;
      const double r = hit->distance + n;
      if (r < o.min_range_m || r > o.max_range_m) continue;
      points.emplace_back((r * d_S).cast<float>());
    }
  }
  return points;
}

}  // namespace designate::hardware
