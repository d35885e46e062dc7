#include "hardware_gateway/sim/lidar_model.h"

#include <cmath>
#include <limits>
#include <random>

namespace designate::hardware {

std::vector<double> TrueRanges(const ShapeSet& world, const Eigen::Isometry3d& X_WS,
                               const LidarOptions& options) {
  std::vector<double> ranges(options.beams, std::numeric_limits<double>::infinity());
  for (int i = 0; i < options.beams; ++i) {
    const double a = options.BeamAngle(i);
    const Eigen::Vector3d d_W = X_WS.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    // Start at 1 mm so the sensor's own housing (which holds the origin) is never seen.
    if (const std::optional<RayHit> hit =
            world.Cast(X_WS.translation(), d_W, 1e-3, options.max_range_m)) {
      ranges[i] = hit->distance;
    }
  }
  return ranges;
}

std::vector<Eigen::Vector3f> SimulateLine(const ShapeSet& world, const Eigen::Isometry3d& X_WS,
                                          const LidarOptions& options, uint64_t seed) {
  const std::vector<double> truth = TrueRanges(world, X_WS, options);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, options.noise_sigma_m);
  std::vector<Eigen::Vector3f> points;
  points.reserve(truth.size());
  for (int i = 0; i < options.beams; ++i) {
    // Draw every variate for every beam so one beam's outcome never shifts another's.
    const double u_drop = uniform(rng), u_mixed = uniform(rng), u_blend = uniform(rng);
    const double u_where = uniform(rng), u_outlier = uniform(rng), u_front = uniform(rng);
    const double n = noise(rng);
    double r = truth[i];
    if (!std::isfinite(r) || u_drop < options.dropout) continue;
    const int neighbour = u_blend < 0.5 ? i - 1 : i + 1;
    if (neighbour >= 0 && neighbour < options.beams && std::isfinite(truth[neighbour]) &&
        std::abs(truth[neighbour] - r) > options.edge_jump_m && u_mixed < options.mixed_pixels) {
      r += u_where * (truth[neighbour] - r);
    } else if (u_outlier < options.outliers) {
      r = options.min_range_m + u_front * (r - options.min_range_m);
    }
    r += n;
    if (r < options.min_range_m || r > options.max_range_m) continue;
    const double a = options.BeamAngle(i);
    points.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                        0.0f);
  }
  return points;
}

}  // namespace designate::hardware
