// REFINE's verdict (refine_verdict.h) as a table of hand-made casts: every rule, its code, which
// rule wins when several apply, the edges of each threshold, and values that are not numbers.

#include "libs/orchestration/refine_verdict.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace designate::orchestration {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A clean refined hit 0.8 m along the ray, inside the covered segment (which ends at 1.1 m).
Hit GoodHit() {
  return Hit{.frame_id = "map",
             .p_FoPoi_F = {0.8, 0, 0.5},
             .distance_m = 0.8,
             .confidence = 0.9,
             .refined = true,
             .fit_rms_m = 0.002,
             .incidence_rad = 30 * M_PI / 180,
             .points_fitted = 40,
             .passed_m = 0.0};
}

struct Case {
  std::string name;
  std::optional<Hit> hit;
  EstimateSource source = EstimateSource::kSphere;
  absl::StatusCode code;
  std::string says;  // a part of the message ("" for OK).
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

Hit With(void (*change)(Hit&)) {
  Hit hit = GoodHit();
  change(hit);
  return hit;
}

std::vector<Case> Cases() {
  return {
      {"clean", GoodHit(), EstimateSource::kSphere, absl::StatusCode::kOk, ""},
      {"miss_in_sphere", std::nullopt, EstimateSource::kSphere, absl::StatusCode::kOutOfRange,
       "out of reach"},
      {"miss_on_ground", std::nullopt, EstimateSource::kGround,
       absl::StatusCode::kFailedPrecondition, "perception: nothing here"},
      {"unfitted_past_sphere", With([](Hit& h) { h.refined = false, h.distance_m = 1.5; }),
       EstimateSource::kSphere, absl::StatusCode::kOutOfRange, "past where it leaves"},
      {"unsure_past_sphere", With([](Hit& h) { h.confidence = 0.1, h.distance_m = 1.5; }),
       EstimateSource::kSphere, absl::StatusCode::kOutOfRange, "out of reach"},
      // Past the sphere but confident: the sphere does not refuse it (GOAL and IK judge reach).
      {"sure_past_sphere", With([](Hit& h) { h.distance_m = 1.5; }), EstimateSource::kSphere,
       absl::StatusCode::kOk, ""},
      // Unsure beyond the segment, but the estimate came from the ground: click again.
      {"unsure_past_ground", With([](Hit& h) { h.confidence = 0.1, h.distance_m = 1.5; }),
       EstimateSource::kGround, absl::StatusCode::kFailedPrecondition, "confidence 0.1 < 0.2"},
      {"grazing", With([](Hit& h) { h.incidence_rad = 80 * M_PI / 180; }), EstimateSource::kSphere,
       absl::StatusCode::kFailedPrecondition, "grazes"},
      {"incidence_at_limit", With([](Hit& h) { h.incidence_rad = 75 * M_PI / 180 - 1e-9; }),
       EstimateSource::kSphere, absl::StatusCode::kOk, ""},
      {"passed_far", With([](Hit& h) { h.passed_m = 0.5; }), EstimateSource::kSphere,
       absl::StatusCode::kFailedPrecondition, "past the first points"},
      {"passed_at_limit", With([](Hit& h) { h.passed_m = 0.3; }), EstimateSource::kSphere,
       absl::StatusCode::kOk, ""},
      {"unfitted", With([](Hit& h) { h.refined = false; }), EstimateSource::kSphere,
       absl::StatusCode::kFailedPrecondition, "no surface fits"},
      {"low_confidence", With([](Hit& h) { h.confidence = 0.19; }), EstimateSource::kSphere,
       absl::StatusCode::kFailedPrecondition, "cannot tell"},
      {"confidence_at_limit", With([](Hit& h) { h.confidence = 0.2; }), EstimateSource::kSphere,
       absl::StatusCode::kOk, ""},
      // Grazing is named before low confidence: it says what to do differently.
      {"grazing_and_unsure",
       With([](Hit& h) { h.incidence_rad = 80 * M_PI / 180, h.confidence = 0.1; }),
       EstimateSource::kSphere, absl::StatusCode::kFailedPrecondition, "grazes"},
      // An unfitted point has no normal: its incidence and passed distance are not judged.
      {"unfitted_grazing", With([](Hit& h) { h.refined = false, h.incidence_rad = 1.5; }),
       EstimateSource::kSphere, absl::StatusCode::kFailedPrecondition, "no surface fits"},
      // Values that are not numbers are refused, never taken for a pass.
      {"nan_confidence", With([](Hit& h) { h.confidence = kNaN; }), EstimateSource::kSphere,
       absl::StatusCode::kFailedPrecondition, "cannot tell"},
      {"nan_incidence", With([](Hit& h) { h.incidence_rad = kNaN; }), EstimateSource::kSphere,
       absl::StatusCode::kFailedPrecondition, "grazes"},
      {"nan_passed", With([](Hit& h) { h.passed_m = kNaN; }), EstimateSource::kSphere,
       absl::StatusCode::kFailedPrecondition, "past the first points"},
      {"nan_point", With([](Hit& h) { h.p_FoPoi_F.x() = kNaN; }), EstimateSource::kSphere,
       absl::StatusCode::kInternal, "not finite"},
  };
}

class RefineVerdictTest : public ::testing::TestWithParam<Case> {};

TEST_P(RefineVerdictTest, JudgesAsTheTableSays) {
  const Case& c = GetParam();
  const CastOutcome cast{.hit = c.hit, .miss_reason = "nothing here"};
  const RefineContext context{
      .source = c.source, .segment_far_m = 1.1, .sphere_exit_m = 1.1, .workspace_radius_m = 0.9};
  const absl::Status verdict = JudgeRefinedCast(cast, context, RefineLimits{});
  EXPECT_EQ(verdict.code(), c.code) << verdict;
  EXPECT_THAT(verdict.message(), HasSubstr(c.says));
}

INSTANTIATE_TEST_SUITE_P(Table, RefineVerdictTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& test) {
                           return test.param.name;
                         });

// Tighter limits refuse what the defaults accept, one rule at a time.
TEST(RefineVerdict, EachLimitIsTheOneApplied) {
  const CastOutcome cast{.hit = GoodHit()};
  const RefineContext context{
      .segment_far_m = 1.1, .sphere_exit_m = 1.1, .workspace_radius_m = 0.9};
  ASSERT_TRUE(JudgeRefinedCast(cast, context, RefineLimits{}).ok());
  EXPECT_THAT(JudgeRefinedCast(cast, context, {.min_confidence = 0.95}).message(),
              HasSubstr("confidence 0.9 < 0.95"));
  EXPECT_THAT(JudgeRefinedCast(cast, context, {.max_incidence_deg = 20}).message(),
              HasSubstr("over 20"));
  Hit passed = GoodHit();
  passed.passed_m = 0.05;
  EXPECT_THAT(JudgeRefinedCast({.hit = passed}, context, {.max_passed_m = 0.01}).message(),
              HasSubstr("0.05 m past"));
}

// With a base the covered segment runs on past the sphere towards the ground: a message gives
// where the ray leaves the sphere, and how far the sensor covered it, each its own figure.
TEST(RefineVerdict, TheSphereExitIsNotTheEndOfAnExtendedSegment) {
  const RefineContext context{.source = EstimateSource::kSphere,
                              .segment_far_m = 5.2,
                              .sphere_exit_m = 1.1,
                              .workspace_radius_m = 0.9};
  const absl::Status verdict =
      JudgeRefinedCast({.miss_reason = "nothing here"}, context, RefineLimits{});
  EXPECT_EQ(verdict.code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(verdict.message(), HasSubstr("leaves the workspace sphere of radius 0.9 m at 1.1 m"));
  EXPECT_THAT(verdict.message(), HasSubstr("the sensor covered it to 5.2 m"));
}

}  // namespace
}  // namespace designate::orchestration
