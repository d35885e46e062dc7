// The frame 3D sensors (sim_rgbd, sim_lidar3d): their models against analytic surfaces, and the
// rig variants that carry them.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "absl/strings/match.h"
#include "hardware_gateway/sim/depth_models.h"
#include "tests/hardware/rig_fixture.h"

namespace designate::hardware {
namespace {

// A camera at the origin looking along +x of W (optical z = W x, x = -W y, y = -W z).
Eigen::Isometry3d LookingAlongX() {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return X_WC;
}

// A wall facing the camera at distance d, turned by `yaw` about W z.
ShapeSet Wall(double d, double yaw = 0) {
  Shape wall;
  wall.kind = Shape::Kind::kBox;
  wall.size = Eigen::Vector3d(0.02, 40, 40);
  wall.X_WS =
      Eigen::Translation3d(d + 0.01, 0, 0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return ShapeSet(Ground{.present = false}, {wall});
}

DepthCameraOptions Exact() {
  DepthCameraOptions o;
  o.axial_noise_per_m = 0;
  o.disparity_step_px = 0;
  o.dropout = 0;
  return o;
}

double RmsDepthError(const std::vector<Eigen::Vector3f>& points, double d) {
  double sum = 0;
  for (const Eigen::Vector3f& p : points) sum += (p.z() - d) * (p.z() - d);
  return std::sqrt(sum / points.size());
}

TEST(DepthCameraTest, WithoutNoiseEveryPixelLiesOnTheWallThroughItsOwnRay) {
  const DepthCameraOptions o = Exact();
  const std::vector<Eigen::Vector3f> points = SimulateDepthFrame(Wall(2.0), LookingAlongX(), o, 1);
  ASSERT_EQ(points.size(), static_cast<size_t>(o.width * o.height));
  for (size_t i = 0; i < points.size(); i += 997) {
    EXPECT_NEAR(points[i].z(), 2.0, 1e-6);
    const double u = points[i].x() / points[i].z() * o.fx + o.cx;
    EXPECT_NEAR(u - std::round(u), 0.0, 1e-3) << "on a pixel centre";
  }
}

TEST(DepthCameraTest, AxialNoiseGrowsWithTheSquareOfDepth) {
  DepthCameraOptions o = Exact();
  o.axial_noise_per_m = 2e-3;
  for (const double d : {1.0, 2.0, 4.0}) {
    const double rms = RmsDepthError(SimulateDepthFrame(Wall(d), LookingAlongX(), o, 7), d);
    EXPECT_NEAR(rms, 2e-3 * d * d, 0.1 * 2e-3 * d * d) << "at " << d << " m";
  }
}

TEST(DepthCameraTest, DepthIsQuantisedInDisparity) {
  DepthCameraOptions o = Exact();
  o.axial_noise_per_m = 1.5e-3;
  o.disparity_step_px = 0.125;
  const double d = 3.0;
  std::set<float> depths;
  for (const Eigen::Vector3f& p : SimulateDepthFrame(Wall(d), LookingAlongX(), o, 3))
    depths.insert(p.z());
  ASSERT_GT(depths.size(), 2u);
  EXPECT_LT(depths.size(), 40u) << "a few disparity levels, not a continuum";
  const double step = d * d * o.disparity_step_px / (o.fx * o.baseline_m);  // dz = z^2 dd / (f b).
  const auto level = depths.lower_bound(static_cast<float>(d - step / 2));
  ASSERT_NE(std::next(level), depths.end());
  EXPECT_NEAR(*std::next(level) - *level, step, 0.15 * step);
}

TEST(DepthCameraTest, GrazedSurfacesAndSurfacesBeyondRangeReturnNothing) {
  DepthCameraOptions o = Exact();
  EXPECT_TRUE(SimulateDepthFrame(Wall(5.0), LookingAlongX(), o, 1).empty()) << "beyond 4.5 m";
  EXPECT_TRUE(SimulateDepthFrame(Wall(0.3), LookingAlongX(), o, 1).empty()) << "inside 0.5 m";
  // A narrow view (+-3.7 deg), so every pixel meets the wall at about its turn: turned 80 degrees
  // (past the 75 degree limit) nothing returns; turned 40 degrees, everything does.
  o.fx = o.fy = 5000;
  EXPECT_TRUE(SimulateDepthFrame(Wall(2.0, 80 * M_PI / 180), LookingAlongX(), o, 1).empty());
  EXPECT_EQ(SimulateDepthFrame(Wall(2.0, 40 * M_PI / 180), LookingAlongX(), o, 1).size(),
            static_cast<size_t>(o.width * o.height));
}

TEST(DepthCameraTest, NoPointFloatsBetweenAnEdgeAndTheWallBehindIt) {
  Shape box;
  box.kind = Shape::Kind::kBox;
  box.size = Eigen::Vector3d(0.2, 0.4, 0.4);
  box.X_WS = Eigen::Translation3d(1.6, 0, 0) * Eigen::Isometry3d::Identity();
  Shape wall;
  wall.kind = Shape::Kind::kBox;
  wall.size = Eigen::Vector3d(0.02, 40, 40);
  wall.X_WS = Eigen::Translation3d(3.01, 0, 0) * Eigen::Isometry3d::Identity();
  const ShapeSet world(Ground{.present = false}, {box, wall});
  const std::vector<Eigen::Vector3f> points =
      SimulateDepthFrame(world, LookingAlongX(), Exact(), 1);
  ASSERT_GT(points.size(), 1000u);
  for (const Eigen::Vector3f& p : points) {
    EXPECT_TRUE(std::abs(p.z() - 1.5) < 1e-6 || std::abs(p.z() - 3.0) < 1e-6) << p.transpose();
  }
}

TEST(SpinningLidarTest, ARevolutionHasBeamsTimesColumnsReturnsOnACylinderAroundIt) {
  SpinningLidarOptions o;
  o.noise_sigma_m = 0;
  o.dropout = 0;
  o.beams = 16;
  o.min_elevation_rad = -15 * M_PI / 180;
  o.max_elevation_rad = 15 * M_PI / 180;
  const ShapeSet ground(Ground{.present = true, .height = -1.0}, {});
  const std::vector<Eigen::Vector3f> points =
      SimulateLidarRevolution(ground, Eigen::Isometry3d::Identity(), o, 1);
  // Only the downward half of the beams meets the ground (the one at 0 deg never does).
  EXPECT_EQ(points.size(), static_cast<size_t>(8 * 1800));
  for (const Eigen::Vector3f& p : points) EXPECT_NEAR(p.z(), -1.0, 1e-6);
}

TEST(FrameSensorRigTest, EveryBuiltInVariantBuildsWithItsSensorKind) {
  struct Case {
    const char* variant;
    const char* id;
    geometry::SensorKind kind;
  };
  for (const Case& c : {Case{"lidar_ptu", "lidar", geometry::SensorKind::kSwept2d},
                        Case{"rgbd_mast", "depth_camera", geometry::SensorKind::kFixed3d},
                        Case{"rgbd_ptu", "ptu_rgbd", geometry::SensorKind::kPointed3d},
                        Case{"lidar3d_mast", "lidar3d", geometry::SensorKind::kFixed3d}}) {
    std::unique_ptr<Rig> rig = testing::MakeRig(std::string("{variant: ") + c.variant + "}");
    ASSERT_NE(rig, nullptr) << c.variant;
    ASSERT_NE(rig->range_sensor(), nullptr);
    EXPECT_EQ(rig->range_sensor()->id(), c.id);
    EXPECT_EQ(rig->range_sensor()->kind(), c.kind) << c.variant;
    EXPECT_TRUE(rig->range_sensor()->view().Valid()) << c.variant;
  }
}

TEST(FrameSensorRigTest, AFixedFrameSeesTheGroundWhereTheGroundIs) {
  std::unique_ptr<Rig> rig = testing::MakeRig("{variant: rgbd_mast, scene: calibration_board}");
  ASSERT_NE(rig, nullptr);
  std::vector<ScanLine> lines;
  absl::StatusOr<double> device_s = rig->range_sensor()->Sweep({}, [&](ScanLine line) {
    lines.push_back(std::move(line));
    return true;
  });
  ASSERT_TRUE(device_s.ok()) << device_s.status();
  EXPECT_NEAR(*device_s, 1.0 / 30, 1e-9) << "one frame period";
  size_t on_ground = 0, total = 0;
  for (const ScanLine& line : lines) {
    EXPECT_EQ(line.stamp_ns, lines[0].stamp_ns) << "one frame, one stamp";
    for (const Eigen::Vector3f& p : line.p_SP_S) {
      const Eigen::Vector3d p_W = line.X_WS * p.cast<double>();
      ++total;
      // sigma_z at 2.5 m is about 1 cm; the ground is z = 0 in W.
      if (std::abs(p_W.z()) < 0.05) ++on_ground;
    }
  }
  ASSERT_GT(total, 100000u);
  EXPECT_GT(on_ground, total / 2) << "most of the view is ground";
}

TEST(FrameSensorRigTest, APointedSensorTurnsThePanTiltUnitFirst) {
  std::unique_ptr<Rig> rig = testing::MakeRig("{variant: rgbd_ptu}");
  ASSERT_NE(rig, nullptr);
  absl::StatusOr<double> device_s = rig->range_sensor()->Sweep(
      {.pan = 0.5, .tilt_min = 0.2, .tilt_max = 0.2}, [](ScanLine) { return true; });
  ASSERT_TRUE(device_s.ok()) << device_s.status();
  EXPECT_GT(*device_s, 1.0 / 30) << "the PTU's move, then a frame";
  EXPECT_NEAR(rig->pan_tilt()->State().pan, 0.5, 1e-6);
  EXPECT_NEAR(rig->pan_tilt()->State().tilt, 0.2, 1e-6);
  // Tilted down 0.67 rad, the frame is mostly ground, posed where the PTU now holds the camera.
  size_t on_ground = 0, total = 0;
  ASSERT_TRUE(rig->range_sensor()
                  ->Sweep({.pan = 0.25, .tilt_min = 0.67, .tilt_max = 0.67},
                          [&](ScanLine line) {
                            for (const Eigen::Vector3f& p : line.p_SP_S) {
                              ++total;
                              on_ground += std::abs((line.X_WS * p.cast<double>()).z()) < 0.05;
                            }
                            return true;
                          })
                  .ok());
  ASSERT_GT(total, 50000u);
  EXPECT_GT(on_ground, total / 2);
}

TEST(FrameSensorRigTest, KindsThatDoNotFitTheMountingAreRefusedNamingTheKey) {
  struct Case {
    const char* yaml;
    const char* expected;
  };
  for (const Case& c : {
           Case{"{range_sensor: {id: d, driver: sim_rgbd, frame_id: mast_camera_optical_frame, "
                "kind: spinning}}",
                "hardware_gateway.range_sensor.kind"},
           Case{"{range_sensor: {id: d, driver: sim_rgbd, frame_id: ptu_rgbd_optical_frame, "
                "kind: fixed_3d}}",
                "use pointed_3d"},
           Case{"{range_sensor: {id: d, driver: sim_rgbd, frame_id: mast_camera_optical_frame, "
                "kind: pointed_3d}}",
                "use fixed_3d"},
           Case{"{range_sensor: {id: d, driver: sim_rgbd, frame_id: no_such_link}}",
                "hardware_gateway.range_sensor.frame_id"},
           Case{"{range_sensor: {id: d, driver: sim_rgbd, frame_id: mast_camera_optical_frame, "
                "min_range_m: 5, max_range_m: 4}}",
                "min_range_m"},
           Case{"{range_sensor: {id: d, driver: sim_lidar3d, frame_id: mast_lidar3d_link, "
                "beams: 0}}",
                "beams"},
           Case{"{variant: rgbd_elsewhere}", "hardware_gateway.variant"},
       }) {
    const absl::Status status = testing::RigError(std::string("{time_scale: 0, ") + (c.yaml + 1));
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.yaml << ": " << status;
    EXPECT_TRUE(absl::StrContains(status.message(), c.expected)) << c.yaml << ": " << status;
  }
}

}  // namespace
}  // namespace designate::hardware
