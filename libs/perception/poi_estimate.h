#pragma once

// SPEC step 4 (paper Eqs. 1-8): where along the clicked pixel's ray the point of interest
// probably is, from the arm's workspace sphere and the ground plane, before any scan.
//
// Everything is in one frame (the SPEC works in the camera frame; any frame works as long as the
// ray, the sphere and the ground are all in it). The ray is L(s) = L0 + s * u with ||u|| = 1.
//
//   sphere: b = u.(L0 - c), k = ||L0 - c||^2 - r^2, s_s = -b + sqrt(b^2 - k) (always the + root);
//           a negative discriminant means the ray misses the sphere.
//   ground: w = L0 - V0, s_p = -(n.w)/(n.u); n.u = 0 means the ray is parallel to the ground.
//   choice: s_s > 0 and s_p > 0: the lesser; only s_s > 0: L(s_s); only s_p > 0 and the ground
//           point within ||L0 - c|| + r of L0: L(s_p), farther: L(r); neither: L(r).
//
// Beyond the paper: when the ray crosses the sphere in front of L0, the estimate is clamped onto
// that segment [s_near, s_far] (a POI the arm cannot reach is no use to scan), and the segment is
// returned so the scan can cover exactly it.

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace designate::perception {

struct PoiEstimateInput {
  Eigen::Vector3d L0 = Eigen::Vector3d::Zero();              // ray origin (the camera centre), m.
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ();              // ray direction; normalised here.
  Eigen::Vector3d sphere_center = Eigen::Vector3d::Zero();   // c: the arm's lowest joint, m.
  double sphere_radius = 1.0;                                // r: the arm's reach, m.
  Eigen::Vector3d ground_point = Eigen::Vector3d::Zero();    // V0, m.
  Eigen::Vector3d ground_normal = Eigen::Vector3d::UnitZ();  // n; normalised here.
};

struct PoiEstimate {
  enum class Source { kSphere, kGround, kReachFallback };
  Source source = Source::kReachFallback;
  double s = 0.0;                                   // distance along the ray, m.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // L(s).
  bool clamped = false;                             // moved onto the in-sphere segment.
  bool segment_valid = false;                       // the ray crosses the sphere in front of L0.
  double segment_near = 0.0;  // m along the ray (0 when L0 is inside the sphere).
  double segment_far = 0.0;   // m along the ray.
};

const char* PoiSourceName(PoiEstimate::Source source);

/// INVALID_ARGUMENT naming the value: anything not finite, a zero direction or normal, a radius
/// that is not positive.
absl::StatusOr<PoiEstimate> EstimatePoi(const PoiEstimateInput& input);

}  // namespace designate::perception
