#pragma once

// A 2D scanning lidar like the Hokuyo UTM-30LX-EW (SPEC "Reference rig"): beams fanned over
// `fov_rad` in the sensor frame's x-y plane, beam i at angle -fov/2 + i * fov/beams about +z
// from +x. Each return has Gaussian range noise; some beams drop out, a few return a spurious
// range in front of the surface (dust, rain), and at depth edges some return a "mixed pixel"
// between the two surfaces, as real time-of-flight lidars do. Seeded: the same seed gives the
// same line.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "hardware_gateway/sim/shapes.h"

namespace designate::hardware {

struct LidarOptions {
  int beams = 1080;
  double fov_rad = 270.0 * M_PI / 180.0;
  double min_range_m = 0.1;
  double max_range_m = 30.0;
  double rate_hz = 40.0;        // lines per second.
  double noise_sigma_m = 0.01;  // range noise, 1 sigma.
  double dropout = 0.01;        // share of beams with no return.
  double outliers = 0.002;      // share of returns at a uniform random range in front.
  double mixed_pixels = 0.3;    // chance that a beam at a depth edge returns a blend.
  double edge_jump_m = 0.05;    // range step between neighbouring beams that makes an edge.

  double BeamAngle(int i) const { return -fov_rad / 2 + i * fov_rad / beams; }
};

/// The true range of every beam from a sensor at X_WS (infinity: nothing within max range).
std::vector<double> TrueRanges(const ShapeSet& world, const Eigen::Isometry3d& X_WS,
                               const LidarOptions& options);

/// One measured line: the points (in the sensor frame S) of the beams that returned.
std::vector<Eigen::Vector3f> SimulateLine(const ShapeSet& world, const Eigen::Isometry3d& X_WS,
                                          const LidarOptions& options, uint64_t seed);

}  // namespace designate::hardware
