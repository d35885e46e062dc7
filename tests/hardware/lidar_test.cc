#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>

#include "hardware_gateway/sim/lidar_model.h"
#include "tests/hardware/rig_fixture.h"

namespace designate::hardware {
namespace {

LidarOptions NoiseOnly(double sigma) {
  LidarOptions o;
  o.noise_sigma_m = sigma;
  o.dropout = 0;
  o.outliers = 0;
  o.mixed_pixels = 0;
  return o;
}

struct Stats {
  double mean = 0, rms = 0, max_abs = 0;
  int n = 0;
};

template <typename Truth>
Stats RangeErrors(const std::vector<Eigen::Vector3f>& points, Truth truth) {
  Stats s;
  for (const Eigen::Vector3f& p : points) {
    const double a = std::atan2(p.y(), p.x());
    const double error = p.cast<double>().norm() - truth(a);
    s.mean += error;
    s.rms += error * error;
    s.max_abs = std::max(s.max_abs, std::abs(error));
    ++s.n;
  }
  s.mean /= s.n;
  s.rms = std::sqrt(s.rms / s.n);
  return s;
}

// A vertical scan plane 1 m above the ground: beam a (about the sensor's z, here world -y)
// points at (cos a, 0, sin a) and meets the ground at 1 / -sin a.
TEST(LidarTest, GroundRangesMatchTheAnalyticDistanceWithinTheNoise) {
  const LidarOptions o = NoiseOnly(0.01);
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0, 0, 1);
  X_WS.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const ShapeSet world(Ground{}, {});
  const std::vector<Eigen::Vector3f> points = SimulateLine(world, X_WS, o, 1);
  // Beams map: sensor y -> world z, so the ground is hit where sin(a) < 0 and within range.
  const Stats s = RangeErrors(points, [](double a) { return 1.0 / -std::sin(a); });
  ASSERT_GT(s.n, 300);
  EXPECT_LT(std::abs(s.mean), 3 * 0.01 / std::sqrt(s.n) + 1e-4);
  EXPECT_NEAR(s.rms, 0.01, 0.002);
  EXPECT_LT(s.max_abs, 5 * 0.01);
}

TEST(LidarTest, SphereRangesMatchTheAnalyticDistanceWithinTheNoise) {
  const LidarOptions o = NoiseOnly(0.01);
  Shape ball;
  ball.kind = Shape::Kind::kSphere;
  ball.radius = 0.5;
  ball.X_WS.translation() = Eigen::Vector3d(3, 0, 0);
  Ground none;
  none.present = false;
  const ShapeSet world(none, {ball});
  const std::vector<Eigen::Vector3f> points =
      SimulateLine(world, Eigen::Isometry3d::Identity(), o, 2);
  const Stats s = RangeErrors(points, [](double a) {
    const double b = -3 * std::cos(a);  // ray/sphere with |o - c| = 3, r = 0.5.
    return -b - std::sqrt(b * b - (9 - 0.25));
  });
  // The sphere subtends 2 asin(0.5 / 3) = 19.2 deg: about 76 beams at 0.25 deg.
  EXPECT_NEAR(s.n, 76, 2);
  EXPECT_NEAR(s.rms, 0.01, 0.004);
  EXPECT_LT(s.max_abs, 5 * 0.01);
}

TEST(LidarTest, SameSeedSameLineAndDropoutsOutliersAndMixedPixelsAppear) {
  LidarOptions o;  // the defaults: 1% dropouts, 0.2% outliers, mixed pixels at edges.
  Shape ball;
  ball.kind = Shape::Kind::kSphere;
  ball.radius = 0.5;
  ball.X_WS.translation() = Eigen::Vector3d(3, 0, 0);
  Shape wall;
  wall.size = Eigen::Vector3d(0.1, 20, 20);
  wall.X_WS.translation() = Eigen::Vector3d(6, 0, 0);
  Ground none;
  none.present = false;
  const ShapeSet world(none, {ball, wall});
  EXPECT_EQ(SimulateLine(world, Eigen::Isometry3d::Identity(), o, 5),
            SimulateLine(world, Eigen::Isometry3d::Identity(), o, 5));
  EXPECT_NE(SimulateLine(world, Eigen::Isometry3d::Identity(), o, 5),
            SimulateLine(world, Eigen::Isometry3d::Identity(), o, 6));
  const std::vector<double> truth = TrueRanges(world, Eigen::Isometry3d::Identity(), o);
  int hits = 0, returns = 0, between = 0;
  for (double r : truth) hits += std::isfinite(r);
  for (uint64_t seed = 0; seed < 200; ++seed) {
    for (const Eigen::Vector3f& p : SimulateLine(world, Eigen::Isometry3d::Identity(), o, seed)) {
      ++returns;
      const double r = p.cast<double>().norm();
      between +=
          r > 2.7 && r < 5.7 && std::abs(std::atan2(p.y(), p.x())) > 0.1;  // off both surfaces.
    }
  }
  const double share = static_cast<double>(returns) / (200.0 * hits);
  EXPECT_NEAR(share, 0.99, 0.005);  // 1% dropouts.
  EXPECT_GT(between, 100);          // mixed pixels at the ball's two edges, and outliers.
}

// A sweep over empty ground with the rig's tilting lidar: every line has its own pose, and the
// points put into the world frame with those poses lie on the floor within the noise.
TEST(LidarTest, ATiltSweepOverTheFloorReconstructsThePlane) {
  const std::string scene = ::testing::TempDir() + "/empty_floor_scene.yaml";
  std::ofstream(scene) << "name: floor\nground: {height: 0.0}\nobjects: []\n";
  std::unique_ptr<Rig> rig = testing::MakeRig(
      "scene: " + scene +
      "\nrange_sensor: {id: lidar, driver: sim, frame_id: lidar_link, outliers: 0, mixed_pixels: 0,"
      " default_tilt_center: 0.5, default_tilt_range: 0.4}");
  ASSERT_NE(rig, nullptr);
  std::vector<Eigen::Vector3d> floor;
  std::vector<int64_t> stamps;
  std::vector<double> tilts;
  absl::StatusOr<double> device_time =
      rig->range_sensor()->Sweep(rig->range_sensor()->DefaultWindow(), [&](ScanLine line) {
        stamps.push_back(line.stamp_ns);
        tilts.push_back(line.joints.positions[*rig->joints().Index("ptu_tilt")]);
        for (const Eigen::Vector3f& p : line.p_SP_S) {
          const Eigen::Vector3d p_W = line.X_WS * p.cast<double>();
          if (p_W.head<2>().norm() > 1.5) floor.push_back(p_W);  // clear of the robot's own body.
        }
        return true;
      });
  ASSERT_TRUE(device_time.ok()) << device_time.status();
  // 0.4 rad at 0.35 rad/s: about 1.1 s (plus acceleration) of lines at 40 Hz, stamped at least
  // a lidar period apart (at time_scale 0 the stamps also carry the wall time spent computing),
  // except the last, taken when the tilt reaches the window's end.
  EXPECT_GT(stamps.size(), 40u);
  for (size_t i = 1; i + 1 < stamps.size(); ++i)
    EXPECT_GE(stamps[i] - stamps[i - 1], 25'000'000 - 1000) << i;
  EXPECT_GT(tilts.back() - tilts.front(), 0.35);
  ASSERT_GT(floor.size(), 10000u);
  // Least-squares plane through the points.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : floor) mean += p;
  mean /= floor.size();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : floor) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  const Eigen::Vector3d normal = eigen.eigenvectors().col(0);
  EXPECT_GT(std::abs(normal.z()), std::cos(0.2 * M_PI / 180));
  EXPECT_NEAR(mean.z(), 0.0, 0.002);
  const double rms = std::sqrt(eigen.eigenvalues()[0] / floor.size());
  EXPECT_LT(rms, 0.012);  // range noise sigma 10 mm, seen at a slant.
}

}  // namespace
}  // namespace designate::hardware
