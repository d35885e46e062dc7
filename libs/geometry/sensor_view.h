#pragma once

// How a 3D sensor acquires (its kind) and what it can see from its own frame S: a frustum of
// horizontal and vertical angles about its boresight, between a near and a far range. Two axis
// conventions cover the sensors we know: a camera's optical frame (+z forward, +x right, +y down;
// the angles are atan(x/z) and atan(y/z)) and a lidar's body frame (+x forward, +z up; azimuth
// atan2(y, x) and elevation above the x-y plane, so a spinning lidar has a horizontal field of 2
// pi). Pure Eigen.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace designate::geometry {

/// How a 3D sensor is used to cover a ray (docs/perception.md "Acquisition by sensor kind"):
/// kSwept2d: a 2D scanner swept by a pan-tilt unit; kFixed3d: a depth camera or 3D lidar fixed to
/// a link, one frame on request; kPointed3d: a 3D sensor on a pan-tilt unit, aimed, then one
/// frame; kContinuous3d: a 3D sensor that streams all the time (a spinning lidar, a depth camera
/// on a moving head) into perception's rolling map, never scanned on request.
enum class SensorKind { kSwept2d, kFixed3d, kPointed3d, kContinuous3d };
/// "swept_2d", "fixed_3d", "pointed_3d", "continuous_3d".
const char* SensorKindName(SensorKind kind);
/// The kind named `name`; false when there is none.
bool ParseSensorKind(const std::string& name, SensorKind* kind);

struct FieldOfView {
  enum class Axes { kOptical, kForwardX };
  Axes axes = Axes::kOptical;
  // Horizontal angle (kOptical: atan(x/z), +x right; kForwardX: azimuth about +z from +x) and
  // vertical angle (kOptical: atan(y/z), +y down; kForwardX: elevation, +z up), rad.
  double horizontal_min_rad = 0, horizontal_max_rad = 0;
  double vertical_min_rad = 0, vertical_max_rad = 0;
  double min_range_m = 0;  // distance from S's origin.
  double max_range_m = 0;

  /// True when every field is finite and ordered, within (-pi, pi] horizontally and [-pi/2,
  /// pi/2] vertically, with 0 <= min_range_m < max_range_m.
  bool Valid() const;
  /// True when the point p_SoP_S (in S) is inside the view.
  bool Contains(const Eigen::Vector3d& p_SoP_S) const;
  /// The view's central direction (unit, in S).
  Eigen::Vector3d Boresight() const;
  /// "58.0 x 45.0 deg, 0.50-4.50 m" for messages.
  std::string Describe() const;
};

/// True when the whole segment from p_SoA_S to p_SoB_S lies in view, checked at `samples`
/// evenly spaced points (ends included; a frustum is convex only within a half space, so a
/// spinning lidar's view is sampled rather than clipped).
bool SegmentInView(const FieldOfView& view, const Eigen::Vector3d& p_SoA_S,
                   const Eigen::Vector3d& p_SoB_S, int samples = 16);

/// The smallest view that holds every point of a recorded frame (in its sensor frame S): optical
/// axes when every point lies in front (z > 0) within 80 degrees of +z, else a body-frame view.
/// Empty input: an invalid (all zero) view.
FieldOfView EnclosingView(const std::vector<Eigen::Vector3f>& p_SoP_S);

}  // namespace designate::geometry
