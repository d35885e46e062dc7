#pragma once

// Models of the 3D sensors that take a whole frame at once (SPEC "3D sensor" kinds fixed_3d and
// pointed_3d), measured against the same ShapeSet the cameras render:
//
// - A structured-light RGB-D camera (Kinect / Xtion class): one ray per pixel of a pinhole depth
//   image in the optical frame (+z forward). Depth z has Gaussian noise growing with its square
//   (sigma = axial_noise_per_m * z^2; about 1.5 mm/m^2 for a Kinect, 4 cm at 5 m) and is
//   quantised in disparity (d = f b / z, in steps of disparity_step_px), as a projector-camera
//   pair measures it. No return where the surface is grazed (incidence beyond max_incidence_rad),
//   at depth edges (a 4-neighbour more than edge_jump_ratio * z nearer or farther: the projector's
//   shadow), outside [min_range_m, max_range_m] in z, and for a small random share (dropout).
// - A spinning multi-beam 3D lidar (Velodyne / Ouster class): `beams` lasers evenly spread over
//   [min_elevation_rad, max_elevation_rad] in the sensor's body frame (+x forward, +z up, the
//   spin axis), one column every azimuth_step_rad over the full turn; Gaussian range noise and
//   dropouts. A frame is one revolution.
//
// Seeded: the same seed gives the same frame.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "hardware_gateway/sim/shapes.h"

namespace designate::hardware {

struct DepthCameraOptions {
  int width = 640, height = 480;  // pixels.
  double fx = 525, fy = 525, cx = 319.5,
         cy = 239.5;                             // pixels, pinhole (depth images are rectified).
  double min_range_m = 0.5, max_range_m = 4.5;   // in z.
  double axial_noise_per_m = 1.5e-3;             // sigma_z = this * z^2 (m per m^2).
  double baseline_m = 0.075;                     // projector to IR camera.
  double disparity_step_px = 0.125;              // 0: no quantisation.
  double max_incidence_rad = 75.0 * M_PI / 180;  // beyond: no return.
  double edge_jump_ratio = 0.05;                 // of z.
  double dropout = 0.002;
  double rate_hz = 30;
};

struct SpinningLidarOptions {
  int beams = 32;
  double min_elevation_rad = -22.5 * M_PI / 180, max_elevation_rad = 22.5 * M_PI / 180;
  double azimuth_step_rad = 0.2 * M_PI / 180;
  double min_range_m = 0.3, max_range_m = 100;
  double noise_sigma_m = 0.01;
  double dropout = 0.01;
  double rate_hz = 10;  // revolutions per second.
};

/// One depth frame seen from the optical frame at X_WC: points in C, row by row.
std::vector<Eigen::Vector3f> SimulateDepthFrame(const ShapeSet& world,
                                                const Eigen::Isometry3d& X_WC,
                                                const DepthCameraOptions& options, uint64_t seed);

/// One revolution seen from the lidar frame at X_WS: points in S.
std::vector<Eigen::Vector3f> SimulateLidarRevolution(const ShapeSet& world,
                                                     const Eigen::Isometry3d& X_WS,
                                                     const SpinningLidarOptions& options,
                                                     uint64_t seed);

}  // namespace designate::hardware
