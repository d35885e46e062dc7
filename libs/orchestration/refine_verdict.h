#pragma once

// REFINE's verdict on a refined ray cast (SPEC step 7 and what we add): whether the point it
// found may be designated. A pure function of the cast, the estimate and the options, so every
// rule is tested on hand-made hits (tests/orchestration/refine_verdict_test.cc).
//
// The rules, in order:
//   no hit                          OUT_OF_RANGE when the ray leaves the arm's workspace sphere
//                                   before it meets the ground (the object is out of reach),
//                                   NOT_FOUND otherwise
//   unsure, past the sphere         OUT_OF_RANGE: an unrefined or low-confidence point beyond
//                                   where the ray leaves the sphere (driving closer may help)
//   grazing                         FAILED_PRECONDITION: a fitted surface the ray meets more than
//                                   max_incidence_deg from its normal (often the ground behind an
//                                   object whose face the sensor did not see)
//   found past the first points     FAILED_PRECONDITION: a surface more than max_passed_m past
//                                   points along the ray that fit none
//   unsure                          FAILED_PRECONDITION: no surface fitted, or confidence below
//                                   min_confidence
// Never a confident wrong answer: each refusal says what to do (click again, rescan).

#include "absl/status/status.h"
#include "libs/orchestration/ports.h"

namespace designate::orchestration {

/// The thresholds REFINE applies (DesignationOptions holds the configured ones).
struct RefineLimits {
  double min_confidence = 0.2;    // 0..1.
  double max_incidence_deg = 75;  // 0..90.
  double max_passed_m = 0.3;
};

/// What REFINE knows besides the cast: where the ray leaves the workspace sphere and why the
/// estimate ended there.
struct RefineContext {
  EstimateSource source = EstimateSource::kSphere;
  double segment_far_m = 0;       // along the ray: where the covered segment ends,
  double sphere_exit_m = 0;       // and where it leaves the workspace sphere (the same without a
                                  // base; with one the segment runs on towards the ground).
  double workspace_radius_m = 0;  // for the messages.
};

/// OK when `cast`'s hit may be designated; otherwise the code and message above (without the
/// "REFINE: " prefix, which the stage adds).
absl::Status JudgeRefinedCast(const CastOutcome& cast, const RefineContext& context,
                              const RefineLimits& limits);

}  // namespace designate::orchestration
