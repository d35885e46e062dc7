// The invariants of what the devices describe (ports.h): every field the orchestrator relies on
// is checked once, when the description arrives, and a bad one is named.

#include "libs/orchestration/ports.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace designate::orchestration {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

MobileBaseInfo GoodBase() {
  return MobileBaseInfo{.id = "base",
                        .odom_frame = "odom",
                        .base_link = "base_link",
                        .joint_names = {"x", "y", "yaw"},
                        .footprint = {{0.3, 0.2}, {-0.3, 0.2}, {-0.3, -0.2}, {0.3, -0.2}},
                        .limits = {.max_speed_mps = 0.5,
                                   .max_yaw_rate_rps = 1.0,
                                   .max_acceleration_mps2 = 0.5,
                                   .max_yaw_acceleration_rps2 = 1.0},
                        .max_drive_m = 5.0};
}

RangeSensorInfo GoodCamera() {
  return RangeSensorInfo{.id = "depth",
                         .kind = geometry::SensorKind::kFixed3d,
                         .frame_id = "depth_optical",
                         .mount_link = "mast",
                         .view = {.horizontal_min_rad = -0.5,
                                  .horizontal_max_rad = 0.5,
                                  .vertical_min_rad = -0.4,
                                  .vertical_max_rad = 0.4,
                                  .min_range_m = 0.3,
                                  .max_range_m = 5.0}};
}

struct BaseCase {
  const char* name;
  std::function<void(MobileBaseInfo&)> spoil;
  const char* message;
};

TEST(MobileBaseInfoTest, AGoodBaseIsValid) { EXPECT_TRUE(GoodBase().Validate().ok()); }

TEST(MobileBaseInfoTest, EveryBadFieldIsNamed) {
  const BaseCase cases[] = {
      {"no odometry frame", [](MobileBaseInfo& b) { b.odom_frame.clear(); }, "odometry frame"},
      {"no base link", [](MobileBaseInfo& b) { b.base_link.clear(); }, "base link"},
      {"two joints", [](MobileBaseInfo& b) { b.joint_names.pop_back(); }, "has 2"},
      {"a two-corner footprint", [](MobileBaseInfo& b) { b.footprint.resize(2); }, "2 corners"},
      {"a NaN corner", [](MobileBaseInfo& b) { b.footprint[1].x() = kNaN; }, "finite corners"},
      {"zero speed", [](MobileBaseInfo& b) { b.limits.max_speed_mps = 0; }, "max_speed_mps"},
      {"NaN yaw rate", [](MobileBaseInfo& b) { b.limits.max_yaw_rate_rps = kNaN; },
       "max_yaw_rate_rps"},
      {"negative acceleration", [](MobileBaseInfo& b) { b.limits.max_acceleration_mps2 = -1; },
       "max_acceleration_mps2"},
      {"infinite yaw acceleration",
       [](MobileBaseInfo& b) { b.limits.max_yaw_acceleration_rps2 = INFINITY; },
       "max_yaw_acceleration_rps2"},
      {"no drive", [](MobileBaseInfo& b) { b.max_drive_m = 0; }, "max_drive_m"},
  };
  for (const BaseCase& c : cases) {
    MobileBaseInfo base = GoodBase();
    c.spoil(base);
    const absl::Status status = base.Validate();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_THAT(status.message(), HasSubstr(c.message)) << c.name;
  }
}

struct SensorCase {
  const char* name;
  std::function<void(RangeSensorInfo&)> spoil;
  const char* message;
};

TEST(RangeSensorInfoTest, AGoodSensorIsValid) {
  EXPECT_TRUE(GoodCamera().Validate().ok());
  RangeSensorInfo swept = GoodCamera();
  swept.kind = geometry::SensorKind::kSwept2d;
  swept.view = {};  // its view is its sweep.
  EXPECT_TRUE(swept.Validate().ok());
}

TEST(RangeSensorInfoTest, EveryBadFieldIsNamed) {
  const SensorCase cases[] = {
      {"no id", [](RangeSensorInfo& s) { s.id.clear(); }, "needs an id"},
      {"no frame", [](RangeSensorInfo& s) { s.frame_id.clear(); }, "a frame"},
      {"no mount link", [](RangeSensorInfo& s) { s.mount_link.clear(); }, "mount link"},
      {"a NaN mount", [](RangeSensorInfo& s) { s.X_LS.translation().x() = kNaN; }, "finite rigid"},
      {"a scaled mount", [](RangeSensorInfo& s) { s.X_LS.linear() *= 2.0; }, "finite rigid"},
      {"a mirrored mount", [](RangeSensorInfo& s) { s.X_LS.linear()(0, 0) = -1; }, "finite rigid"},
      {"no view", [](RangeSensorInfo& s) { s.view = {}; }, "field of view"},
      {"a reversed range",
       [](RangeSensorInfo& s) { std::swap(s.view.min_range_m, s.view.max_range_m); },
       "field of view"},
      {"a pointed sensor with a NaN angle",
       [](RangeSensorInfo& s) {
         s.kind = geometry::SensorKind::kPointed3d;
         s.view.vertical_max_rad = kNaN;
       },
       "field of view"},
  };
  for (const SensorCase& c : cases) {
    RangeSensorInfo sensor = GoodCamera();
    c.spoil(sensor);
    const absl::Status status = sensor.Validate();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_THAT(status.message(), HasSubstr(c.message)) << c.name;
  }
}

}  // namespace
}  // namespace designate::orchestration
