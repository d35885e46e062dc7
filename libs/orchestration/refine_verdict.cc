#include "libs/orchestration/refine_verdict.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace designate::orchestration {
namespace {

/// "; the sensor covered it to 5.2 m" when the covered segment ran on past the sphere.
std::string Covered(const RefineContext& context) {
  if (!(context.segment_far_m > context.sphere_exit_m)) return "";
  return absl::StrCat("; the sensor covered it to ", context.segment_far_m, " m");
}

absl::Status NoHit(const CastOutcome& cast, const RefineContext& context) {
  // The sweep covered the ray inside the arm's reach only; when the ray leaves that reach
  // before it meets the ground, finding nothing means the object is beyond reach.
  if (context.source == EstimateSource::kSphere) {
    return absl::OutOfRangeError(absl::StrCat(
        "nothing along the ray within the arm's reach (it leaves the workspace sphere of radius ",
        context.workspace_radius_m, " m at ", context.sphere_exit_m, " m", Covered(context),
        "): the object is out of reach (perception: ", cast.miss_reason, ")"));
  }
  // Nothing the sensor saw along the ray down to the ground: not a name that does not exist
  // (NOT_FOUND), a click the scan could not answer.
  return absl::FailedPreconditionError(
      absl::StrCat("perception: ", cast.miss_reason,
                   ": the scan saw nothing along the ray; rescan, or click again on the object"));
}

std::string WhyUnsure(const Hit& hit, const RefineLimits& limits) {
  if (!hit.refined) return "no surface fits the points along the ray";
  return absl::StrCat("confidence ", hit.confidence, " < ", limits.min_confidence,
                      ", fit residual ", hit.fit_rms_m, " m, ", hit.points_fitted, " points");
}

}  // namespace

absl::Status JudgeRefinedCast(const CastOutcome& cast, const RefineContext& context,
                              const RefineLimits& limits) {
  if (!cast.hit) return NoHit(cast, context);
  const Hit& hit = *cast.hit;
  // A point it could not be sure of, beyond where the ray leaves the arm's reach: clicking again
  // will not help, driving closer may.
  const bool unsure = !hit.refined || !(hit.confidence >= limits.min_confidence);
  if (unsure && context.source == EstimateSource::kSphere &&
      hit.distance_m > context.segment_far_m) {
    return absl::OutOfRangeError(
        absl::StrCat("the first points along the ray lie ", hit.distance_m,
                     " m along it, past where it leaves the arm's workspace sphere (radius ",
                     context.workspace_radius_m, " m, at ", context.sphere_exit_m, " m",
                     Covered(context), "): the object is out of reach"));
  }
  // A ray that grazes what it found, or found it well past points it could fit no surface to, has
  // often passed an object whose face the sensor did not see, to the ground behind it (seen in
  // perception_accuracy: 0.2 m behind the red box, 2 m behind the bag).
  const double incidence_deg = hit.incidence_rad * 180 / M_PI;
  if (hit.refined && !(incidence_deg <= limits.max_incidence_deg)) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the ray grazes the surface it found (", incidence_deg, " deg from its normal, over ",
        limits.max_incidence_deg,
        "), which may lie behind the clicked object: click again where the object faces the "
        "camera, or rescan"));
  }
  if (hit.refined && !(hit.passed_m <= limits.max_passed_m)) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the surface found lies ", hit.passed_m,
        " m past the first points along the ray, which fit no surface: it may be behind the "
        "clicked object. Click again on a clear part of it, or rescan"));
  }
  if (unsure) {
    return absl::FailedPreconditionError(absl::StrCat(
        "cannot tell the clicked surface from what is around it (", WhyUnsure(hit, limits),
        "): click again on a clear part of the object, or rescan"));
  }
  if (!hit.p_FoPoi_F.allFinite()) {
    return absl::InternalError("perception answered a POI that is not finite");
  }
  return absl::OkStatus();
}

}  // namespace designate::orchestration
