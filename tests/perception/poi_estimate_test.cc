// The SPEC's POI estimate against a table of hand-worked cases, one per branch.
#include "libs/perception/poi_estimate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace designate::perception {
namespace {

using Source = PoiEstimate::Source;

struct Case {
  const char* name;
  Eigen::Vector3d L0, direction, center;
  double radius;
  Eigen::Vector3d ground_point;
  Source source;
  double s;  // worked by hand.
  Eigen::Vector3d point;
  bool segment_valid;
  double near, far;
  bool clamped;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// The ground is z = 0.0 (or the given point's height), normal +z, in every case.
const Case kCases[] = {
    // Camera 1 m up inside a 2 m sphere, looking 45 deg down: the floor (1.414 m) comes before
    // the sphere's far side (2.322 m).
    {"InsideTowardGround",
     {0, 0, 1},
     {1, 0, -1},
     {0, 0, 0.5},
     2.0,
     {0, 0, 0},
     Source::kGround,
     1.414214,
     {1, 0, 0},
     true,
     0.0,
     2.322060,
     false},
    // Inside, looking straight up: no ground ahead; the sphere's top at 0.5 m.
    {"InsideAwayFromGround",
     {0, 0, 1},
     {0, 0, 1},
     {0, 0, 0.5},
     1.0,
     {0, 0, 0},
     Source::kSphere,
     0.5,
     {0, 0, 1.5},
     true,
     0.0,
     0.5,
     false},
    // Outside, level, through the sphere's middle: the ground is parallel; the far (+) root.
    {"OutsideThroughSphereParallelToGround",
     {-3, 0, 1},
     {1, 0, 0},
     {0, 0, 1},
     1.0,
     {0, 0, 0},
     Source::kSphere,
     4.0,
     {1, 0, 1},
     true,
     2.0,
     4.0,
     false},
    // Outside, level, beside the sphere: neither hits, so L(r).
    {"NoHitAtAll",
     {-3, 0, 1},
     {0, 1, 0},
     {0, 0, 1},
     1.0,
     {0, 0, 0},
     Source::kReachFallback,
     1.0,
     {-3, 1, 1},
     false,
     0,
     0,
     false},
    // Outside, grazing the ground 20 m away (beyond ||L0 - c|| + r = 4 m): L(r).
    {"DistantGroundHit",
     {-3, 0, 1},
     {0, 1, -0.05},
     {0, 0, 1},
     1.0,
     {0, 0, 0},
     Source::kReachFallback,
     1.0,
     {-3, 0.998752, 0.950062},
     false,
     0,
     0,
     false},
    // Outside, missing the sphere, the ground 1.414 m ahead (within 4 m): L(s_p).
    {"NearGroundHitOnly",
     {-3, 0, 1},
     {0, 1, -1},
     {0, 0, 1},
     1.0,
     {0, 0, 0},
     Source::kGround,
     1.414214,
     {-3, 1, 0},
     false,
     0,
     0,
     false},
    // Outside, looking down into the sphere, a raised ground (1.2 m) hit at 1.789 m, before the
    // ray enters the sphere at 2.683 m: clamped onto the in-sphere segment.
    {"GroundBeforeSphereIsClamped",
     {-3, 0, 2},
     {3, 0, -1.5},
     {0, 0, 0},
     1.0,
     {0, 0, 1.2},
     Source::kGround,
     2.683282,
     {-0.6, 0, 0.8},
     true,
     2.683282,
     4.472136,
     true},
};

class PoiEstimateTest : public ::testing::TestWithParam<Case> {};

TEST_P(PoiEstimateTest, MatchesTheHandWorkedCase) {
  const Case& c = GetParam();
  PoiEstimateInput input;
  input.L0 = c.L0;
  input.u = c.direction;
  input.sphere_center = c.center;
  input.sphere_radius = c.radius;
  input.ground_point = c.ground_point;
  absl::StatusOr<PoiEstimate> estimate = EstimatePoi(input);
  ASSERT_TRUE(estimate.ok()) << estimate.status();
  EXPECT_EQ(estimate->source, c.source) << PoiSourceName(estimate->source);
  EXPECT_NEAR(estimate->s, c.s, 1e-5);
  EXPECT_TRUE(estimate->point.isApprox(c.point, 1e-5)) << estimate->point.transpose();
  EXPECT_EQ(estimate->segment_valid, c.segment_valid);
  if (c.segment_valid) {
    EXPECT_NEAR(estimate->segment_near, c.near, 1e-5);
    EXPECT_NEAR(estimate->segment_far, c.far, 1e-5);
  }
  EXPECT_EQ(estimate->clamped, c.clamped);
}

INSTANTIATE_TEST_SUITE_P(Branches, PoiEstimateTest, ::testing::ValuesIn(kCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(PoiEstimateTest, BadInputIsInvalidArgumentNamingTheValue) {
  PoiEstimateInput input;
  input.u = Eigen::Vector3d::Zero();
  EXPECT_THAT(std::string(EstimatePoi(input).status().message()),
              ::testing::HasSubstr("direction"));
  input = {};
  input.L0.x() = NAN;
  EXPECT_THAT(std::string(EstimatePoi(input).status().message()),
              ::testing::HasSubstr("ray origin"));
  input = {};
  input.sphere_radius = 0;
  EXPECT_EQ(EstimatePoi(input).status().code(), absl::StatusCode::kInvalidArgument);
  input = {};
  input.ground_normal = Eigen::Vector3d::Zero();
  EXPECT_THAT(std::string(EstimatePoi(input).status().message()), ::testing::HasSubstr("normal"));
}

}  // namespace
}  // namespace designate::perception
