#include "libs/orchestration/designation_options.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace designate::orchestration {

absl::Status DesignationOptions::Validate() const {
  struct Check {
    const char* name;
    double value;
    bool ok;
  };
  for (const Check& c :
       {Check{"standoff_m", standoff_m, standoff_m >= 0},
        Check{"reuse_age_s", reuse_age_s, reuse_age_s >= 0},
        Check{"plan_time_s", plan_time_s, plan_time_s > 0},
        Check{"allowed_zone_extra_m", allowed_zone_extra_m, allowed_zone_extra_m >= 0},
        Check{"max_solutions_tried", static_cast<double>(max_solutions_tried),
              max_solutions_tried >= 1},
        Check{"min_sweep_range_rad", min_sweep_range_rad, min_sweep_range_rad >= 0},
        Check{"min_confidence", min_confidence, min_confidence >= 0 && min_confidence <= 1},
        Check{"max_incidence_deg", max_incidence_deg,
              max_incidence_deg >= 0 && max_incidence_deg <= 90},
        Check{"max_passed_m", max_passed_m, max_passed_m >= 0},
        Check{"stream_wait_s", stream_wait_s, stream_wait_s > 0},
        Check{"self_click_padding_m", self_click_padding_m,
              self_click_padding_m >= 0 && self_click_padding_m <= 0.2}}) {
    if (!std::isfinite(c.value) || !c.ok) {
      return absl::InvalidArgumentError(
          absl::StrCat("designation option ", c.name, " is out of range: ", c.value));
    }
  }
  return approach.Validate();
}

absl::Status ValidateRequest(const DesignationRequest& request, const DesignationOptions& options) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  if (!std::isfinite(request.standoff_m) || request.standoff_m < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("standoff_m must be >= 0, got ", request.standoff_m));
  }
  if (request.frame_stamp_ns < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "frame_stamp_ns must be >= 0 (0: the latest frame), got ", request.frame_stamp_ns));
  }
  if (request.standoff_m > kMaxStandoffM) {
    return absl::InvalidArgumentError(absl::StrCat("standoff_m ", request.standoff_m,
                                                   " is over the limit of ", kMaxStandoffM, " m"));
  }
  if (!request.pixel.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat("pixel must be finite, got (", request.pixel.x(),
                                                   ", ", request.pixel.y(), ")"));
  }
  return absl::OkStatus();
}

}  // namespace designate::orchestration
