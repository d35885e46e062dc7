// Speed of the simulated rig: lidar lines and camera frames on the built-in rig and scenes.
// Prints markdown tables; asserts nothing. Usage: gateway_benchmark [lines] [frames]
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "benchmarks/stats.h"
#include "hardware_gateway/rig.h"
#include "hardware_gateway/sim/lidar_model.h"
#include "hardware_gateway/sim/renderer.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/sim_world.h"

namespace {

using namespace designate::hardware;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

void LidarTable(Rig& rig, int lines) {
  std::printf(
      "\nLidar simulation: %d lines of %d beams from the rig's lidar pose, tilting through the\n"
      "default window (scene objects and the robot's own links in the world)\n\n",
      lines, LidarOptions().beams);
  std::printf(
      "| scene             | shapes | points/s (sim) | lines/s (sim) | real-time factor |\n");
  std::printf(
      "|-------------------|--------|----------------|---------------|------------------|\n");
  const designate::robot_model::RobotModel& model = rig.model();
  const int lidar = *model.FindLink("lidar_link");
  const int tilt = *rig.joints().Index("ptu_tilt");
  for (const std::string& name : BuiltInSceneNames()) {
    const SimWorld world(*LoadScene(name), &model, &rig.joints());
    Eigen::VectorXd q = rig.joints().Get().positions;
    size_t points = 0;
    const auto start = Clock::now();
    for (int i = 0; i < lines; ++i) {
      q[tilt] = 0.1 + 0.7 * i / lines;
      const ShapeSet shapes = world.At(q);
      points += SimulateLine(shapes, model.CalcLinkPose(lidar, q), LidarOptions(), i).size();
    }
    const double s = Seconds(start);
    std::printf("| %-17s | %6zu | %14.0f | %13.0f | %15.1fx |\n", name.c_str(),
                world.At(q).shapes().size(), points / s, lines / s,
                lines / s / LidarOptions().rate_hz);
  }
}

void CameraTable(Rig& rig, int frames) {
  std::printf(
      "\nCamera frames: render the default scene from the mast camera, then JPEG-encode (quality "
      "90);\n"
      "%d frames each, milliseconds per frame\n\n",
      frames);
  std::printf(
      "| size      | supersample | render median | render p95 | encode median | total median |\n");
  std::printf(
      "|-----------|-------------|---------------|------------|---------------|--------------|\n");
  const designate::robot_model::RobotModel& model = rig.model();
  const SimWorld world(*LoadScene("objects_on_ground"), &model, &rig.joints());
  const Eigen::VectorXd q = rig.joints().Get().positions;
  const ShapeSet shapes = world.At(q);
  const Eigen::Isometry3d X_WC =
      model.CalcLinkPose(*model.FindLink("mast_camera_optical_frame"), q);
  struct Size {
    int width, height, supersample;
  };
  for (const Size size :
       {Size{640, 480, 1}, Size{1280, 720, 1}, Size{1280, 720, 2}, Size{1920, 1080, 1}}) {
    designate::camera::CameraCalibration c;
    c.width = size.width;
    c.height = size.height;
    const double f = 0.72 * size.width;
    c.K = {f, 0, size.width / 2.0, 0, f, size.height / 2.0, 0, 0, 1};
    c.D = {-0.08, 0.03, 0, 0, 0};
    const SceneRenderer renderer = *SceneRenderer::Create(c, size.supersample);
    std::vector<double> render_ms, encode_ms, total_ms;
    for (int i = 0; i < frames; ++i) {
      const auto start = Clock::now();
      const std::vector<uint8_t> bgr = renderer.Render(shapes, X_WC, Lighting{});
      const double rendered = Seconds(start);
      const std::string jpeg = renderer.EncodeJpeg(bgr, 90);
      const double total = Seconds(start);
      render_ms.push_back(1e3 * rendered);
      encode_ms.push_back(1e3 * (total - rendered));
      total_ms.push_back(1e3 * total);
    }
    std::printf("| %4dx%-4d | %11d | %13.1f | %10.1f | %13.1f | %12.1f |\n", size.width,
                size.height, size.supersample, designate::bench::Median(render_ms),
                designate::bench::Quantile(render_ms, 0.95), designate::bench::Median(encode_ms),
                designate::bench::Median(total_ms));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int lines = argc > 1 ? std::atoi(argv[1]) : 400;
  const int frames = argc > 2 ? std::atoi(argv[2]) : 20;
  absl::StatusOr<std::unique_ptr<Rig>> rig = BuildRig(YAML::Load("{time_scale: 0}"), "");
  if (!rig.ok()) {
    std::fprintf(stderr, "gateway_benchmark: %s\n", std::string(rig.status().message()).c_str());
    return 1;
  }
  LidarTable(**rig, lines);
  CameraTable(**rig, frames);
  return 0;
}
