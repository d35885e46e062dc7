// Accuracy of the POI on simulated scenes (the perception issue's benchmark): clicks on objects
// seen by the mast camera, a lidar sweep of the scene with the noise model, then the ray cast in
// paper and refined modes. Error: the POI's 3D distance to the true surface point along the
// click's ray. Prints a markdown table; asserts nothing.
// Usage: perception_accuracy [clicks_per_scene]
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "benchmarks/stats.h"
#include "hardware_gateway/rig.h"
#include "hardware_gateway/sim/lidar_model.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/sim_world.h"
#include "libs/camera/camera_model.h"
#include "libs/perception/ray_cast.h"
#include "libs/perception/self_filter.h"

namespace {

using namespace designate;
using hardware::Shape;

struct Click {
  Eigen::Vector3d o_M, d_M;  // the pixel's ray in the map frame.
  Eigen::Vector3d truth_M;   // where it meets the scene.
  int object = -1;
};

// Inside the shape grown by `pad` (whether a POI lies on the clicked object).
bool NearShape(const Shape& s, const Eigen::Vector3d& p_W, double pad) {
  const Eigen::Vector3d p = s.X_WS.inverse() * p_W;
  switch (s.kind) {
    case Shape::Kind::kBox:
    case Shape::Kind::kCheckerboard:
      return ((p.cwiseAbs() - s.size / 2).array() <= pad).all();
    case Shape::Kind::kSphere:
      return p.norm() <= s.radius + pad;
    case Shape::Kind::kCylinder:
      return std::abs(p.z()) <= s.length / 2 + pad && p.head<2>().norm() <= s.radius + pad;
    case Shape::Kind::kCapsule: {
      const double z = std::clamp(p.z(), -s.length / 2, s.length / 2);
      return (p - Eigen::Vector3d(0, 0, z)).norm() <= s.radius + pad;
    }
  }
  return false;
}

struct Row {
  std::vector<double> errors_mm;
  int on_object = 0, found = 0, refused = 0, total = 0;
};

// The designation's own rule (DesignationOptions min_confidence and max_incidence_deg): a refined
// POI without a fitted surface, less sure than this, on a surface the ray grazes beyond 75
// degrees from its normal, or found more than 0.3 m past the first points along the ray, is
// refused rather than answered.
constexpr double kMinConfidence = 0.2;
constexpr double kMaxIncidenceRad = 75.0 * M_PI / 180;  // DesignationOptions::max_incidence_deg.
constexpr double kMaxPassedM = 0.3;                     // DesignationOptions::max_passed_m.

}  // namespace

int main(int argc, char** argv) {
  const int clicks_per_scene = argc > 1 ? std::atoi(argv[1]) : 250;
  absl::StatusOr<std::unique_ptr<hardware::Rig>> rig =
      hardware::BuildRig(YAML::Load("{time_scale: 0}"), "");
  if (!rig.ok()) return 1;
  const robot_model::RobotModel& model = (*rig)->model();
  const Eigen::VectorXd q0 = (*rig)->joints().Get().positions;
  const int map_link = *model.FindLink("arm_base_link"), lidar = *model.FindLink("lidar_link");
  const int camera_link = *model.FindLink("mast_camera_optical_frame");
  const int tilt = *(*rig)->joints().Index("ptu_tilt");
  const camera::CameraModel camera =
      *camera::CameraModel::Create((*(*rig)->FindCamera("mast_camera"))->calibration());
  const perception::SelfFilter filter = *perception::SelfFilter::Create(&model, map_link, {});
  const Eigen::Isometry3d X_MW = model.CalcLinkPose(map_link, q0).inverse();
  const Eigen::Isometry3d X_WC = model.CalcLinkPose(camera_link, q0);

  struct NoiseCase {
    double sigma, outliers;
  };
  const NoiseCase noise_cases[] = {{0.0, 0.0},  {0.01, 0.0},  {0.03, 0.0},
                                   {0.0, 0.01}, {0.01, 0.01}, {0.03, 0.01}};
  const double resolutions[] = {0.0762, 0.03};
  const perception::CastMode modes[] = {perception::CastMode::kPaper,
                                        perception::CastMode::kRefined};
  std::map<std::tuple<int, int, int>, Row> rows;  // (noise case, resolution, mode)

  for (const std::string scene_name : {"objects_on_ground", "bag_on_table"}) {
    const hardware::SimWorld world(*hardware::LoadScene(scene_name), &model, &(*rig)->joints());
    const hardware::ShapeSet shapes = world.At(q0);
    const size_t objects = world.scene().objects.size();
    // Clicks: random pixels whose ray first meets a scene object (table legs excepted).
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, camera.width() - 1), v(0, camera.height() - 1);
    std::vector<Click> clicks;
    for (int attempt = 0; attempt < 200000 && static_cast<int>(clicks.size()) < clicks_per_scene;
         ++attempt) {
      const Eigen::Vector3d ray_C = *camera.PixelToRay(Eigen::Vector2d(u(rng), v(rng)));
      const Eigen::Vector3d d_W = X_WC.linear() * ray_C;
      const auto hit = shapes.Cast(X_WC.translation(), d_W, 1e-4, 50);
      if (!hit || hit->shape < 0 || hit->shape >= static_cast<int>(objects)) continue;
      if (world.scene().objects[hit->shape].name.starts_with("table_leg")) continue;
      clicks.push_back({X_MW * X_WC.translation(), X_MW.linear() * d_W,
                        X_MW * (X_WC.translation() + hit->distance * d_W), hit->shape});
    }
    for (int n = 0; n < static_cast<int>(std::size(noise_cases)); ++n) {
      hardware::LidarOptions lidar_options;
      lidar_options.noise_sigma_m = noise_cases[n].sigma;
      lidar_options.outliers = noise_cases[n].outliers;
      // One sweep over the scene, 0.25 deg of tilt between lines (0.35 rad/s at 40 Hz).
      std::vector<Eigen::Vector3f> points;
      Eigen::VectorXd q = q0;
      uint64_t line = 0;
      for (double t = 0.05; t <= 0.80; t += 0.35 / 40, ++line) {
        q[tilt] = t;
        const Eigen::Isometry3d X_WS = model.CalcLinkPose(lidar, q);
        std::vector<Eigen::Vector3f> scan =
            hardware::SimulateLine(world.At(q), X_WS, lidar_options, 1000 * n + line);
        for (Eigen::Vector3f& p : scan) p = (X_MW * X_WS).cast<float>() * p;
        filter.Filter(q, &scan);
        points.insert(points.end(), scan.begin(), scan.end());
      }
      auto map = *perception::VoxelMap::Create({.resolution_m = resolutions[0]});
      (void)map->Insert(points, 1);
      (void)map->IndexAt(resolutions[1]);  // the second resolution's index, built once.
      for (int r = 0; r < 2; ++r) {
        for (int m = 0; m < 2; ++m) {
          Row& row = rows[{n, r, m}];
          for (const Click& click : clicks) {
            ++row.total;
            absl::StatusOr<perception::CastResult> cast = perception::CastRay(
                *map, click.o_M, click.d_M,
                {.mode = modes[m], .resolution_m = r == 0 ? 0.0 : resolutions[r]});
            if (!cast.ok()) continue;
            ++row.found;
            if (m == 1 &&
                (!cast->refined || cast->confidence < kMinConfidence ||
                 cast->incidence_rad > kMaxIncidenceRad || cast->passed_m > kMaxPassedM)) {
              ++row.refused;
              continue;
            }
            row.errors_mm.push_back(1e3 * (cast->p_MPoi_M - click.truth_M).norm());
            const Eigen::Vector3d p_W = X_MW.inverse() * cast->p_MPoi_M;
            row.on_object += NearShape(world.scene().objects[click.object], p_W, 0.02);
          }
        }
      }
    }
  }
  std::printf(
      "\nPOI accuracy: %d clicks per scene on objects_on_ground and bag_on_table (mast camera), "
      "one\n"
      "simulated sweep per scene and noise case (tilt 0.05-0.80 rad, 0.5 deg lines), "
      "self-filtered,\n"
      "min_points 5. Error: 3D distance to the true surface point along the click's ray. On "
      "object:\n"
      "the POI within 2 cm of the clicked object's surface. Refined mode answers only when sure\n"
      "(a fitted surface, confidence >= 0.2, at most 75 deg from its normal, at most 0.3 m past\n"
      "the first points along the ray, as REFINE decides); "
      "its error columns are over the\n"
      "answered clicks, and refused counts the rest of those found.\n\n",
      clicks_per_scene);
  std::printf(
      "| noise sigma | outliers | resolution | mode    | median mm | p95 mm | max mm | on object | "
      "found | refused |\n");
  std::printf(
      "|-------------|----------|------------|---------|-----------|--------|--------|-----------|-"
      "------|---------|\n");
  for (const auto& [key, row] : rows) {
    const auto [n, r, m] = key;
    std::printf(
        "| %8.0f mm | %7.0f%% | %8.4f m | %-7s | %9.1f | %6.1f | %6.1f | %8.1f%% | %4.1f%% | "
        "%6.1f%% |\n",
        1e3 * noise_cases[n].sigma, 100 * noise_cases[n].outliers, resolutions[r],
        m == 0 ? "paper" : "refined", bench::Quantile(row.errors_mm, 0.5),
        bench::Quantile(row.errors_mm, 0.95),
        row.errors_mm.empty() ? NAN : *std::max_element(row.errors_mm.begin(), row.errors_mm.end()),
        100.0 * row.on_object / row.total, 100.0 * row.found / row.total,
        100.0 * row.refused / row.total);
  }
  return 0;
}
