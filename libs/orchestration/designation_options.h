#pragma once

// What a designation is asked (DesignationRequest) and how the pipeline is configured
// (DesignationOptions), with their checks. SI units; stamps in ns on the robot's clock.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "libs/geometry/spec_defaults.h"
#include "libs/orchestration/approach.h"
#include "libs/orchestration/refine_verdict.h"

namespace designate::orchestration {

struct DesignationOptions {
  double standoff_m = kDefaultStandoffM;  // when the request gives none.
  double reuse_age_s = 30.0;              // a sweep this fresh may be reused; 0: always sweep.
  double plan_time_s = 5.0;               // the planner's budget per solution tried.
  bool stop_at_corners = false;           // the arm rests at every corner of its path.
  double allowed_zone_extra_m = 0.12;  // the hand may touch map voxels this far past the standoff.
  int max_solutions_tried = 3;         // IK solutions PLAN tries, nearest first.
  double min_sweep_range_rad = 0.02;   // a window of nearly one line still sweeps several.
  double min_confidence = 0.2;         // REFINE refuses a POI it is less sure of (0..1).
  double max_incidence_deg = 75;       // and one on a surface the ray grazes more (0..90),
  double max_passed_m = 0.3;           // or found this far past the first points on the ray.
  double stream_wait_s =
      3.0;  // how long SCAN waits for a continuous sensor's frame after the click.
  double self_click_padding_m = 0.0;  // RAY refuses a ray meeting the robot grown by this much.
  ApproachOptions approach;           // where a mobile base may stand (approach.h).
  /// REFINE's thresholds (refine_verdict.h).
  RefineLimits refine_limits() const {
    return {.min_confidence = min_confidence,
            .max_incidence_deg = max_incidence_deg,
            .max_passed_m = max_passed_m};
  }
  /// INVALID_ARGUMENT naming the first option out of range.
  absl::Status Validate() const;
};

/// The largest standoff a request may ask for, m: far beyond any arm's reach.
inline constexpr double kMaxStandoffM = 10.0;

struct DesignationRequest {
  std::string camera_id;  // empty: the first camera.
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  int64_t frame_stamp_ns = 0;  // the clicked frame's; 0: now.
  double standoff_m = 0;       // 0: the options' default.
  bool execute = false;
  bool allow_base_motion = false;  // with execute: the base may drive (APPROACH).
};

/// INVALID_ARGUMENT naming the value for a request (standoff, pixel) or options that cannot run;
/// RunDesignation checks it first, and a caller may check it before it sets anything up.
absl::Status ValidateRequest(const DesignationRequest& request, const DesignationOptions& options);

}  // namespace designate::orchestration
