// The orchestrator issue's benchmark: plan-only designations on the default simulated scene,
// per-stage device time (the sim models time_scale 1: what the devices would take) and compute
// time, median and p95, over the four services in one in-process server. Prints a markdown
// table; asserts nothing. Usage: designate_benchmark [designations] [rig variant]
// (variants: lidar_ptu, the default; rgbd_mast; rgbd_ptu; lidar3d_mast: docs/hardware_gateway.md).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>

#include "absl/strings/str_cat.h"
#include "benchmarks/stats.h"
#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "hardware_gateway/assets.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/shapes.h"
#include "libs/camera/camera_model.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/camera_info.h"
#include "services/chassis/server.h"
#include "services/hardware_gateway/gateway_service.h"
#include "services/kinematics/build.h"
#include "services/orchestrator/orchestrator_service.h"
#include "services/perception/perception_service.h"

namespace {

using namespace designate;

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 100;
  const std::string variant = argc > 2 ? argv[2] : "lidar_ptu";
  chassis::PeerChannels peers;
  // time_scale 0: devices report the time they would take, the run does not wait for it; every
  // designation scans (no reuse), so each one pays for a sweep.
  const YAML::Node document =
      YAML::Load("{hardware_gateway: {time_scale: 0, variant: " + variant +
                 "}, orchestrator: {audit_db: ':memory:', reuse_age_s: 0}}");
  chassis::ChassisConfig config;
  config.document = document;
  std::vector<chassis::NamedService> services;
  services.push_back(*gateway_service::BuildHardwareGatewayService(config));
  services.push_back(*perception_service::BuildPerceptionService(document, "", &peers));
  services.push_back(*kinematics_service::BuildKinematicsService(YAML::Node()));
  services.push_back(*orchestrator_service::BuildOrchestratorService(document, "", &peers));
  auto server =
      *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
  peers.SetAll(server->InProcessChannel());
  auto stub = v1::Orchestrator::NewStub(server->InProcessChannel());
  auto gateway = v1::HardwareGateway::NewStub(server->InProcessChannel());

  // Pixels on the scene's objects, from the mast camera at the rig's start pose.
  grpc::ClientContext info_context;
  v1::GetCameraInfoRequest info_request;
  info_request.set_camera_id("mast_camera");
  v1::CameraInfo info;
  if (!gateway->GetCameraInfo(&info_context, info_request, &info).ok()) return 1;
  const camera::CameraModel camera = *wire::CameraModelFromProto(info);
  const robot_model::RobotModel model =
      *robot_model::ParseUrdf(hardware::EmbeddedAsset("rigs/eod_rig.urdf"));
  grpc::ClientContext state_context;
  v1::RobotState state;
  if (!gateway->GetRobotState(&state_context, {}, &state).ok()) return 1;
  Eigen::VectorXd q = model.DefaultPositions();
  (void)model.SetNamedPositions(
      {state.joints().name().begin(), state.joints().name().end()},
      {state.joints().position().begin(), state.joints().position().end()}, &q);
  const Eigen::Isometry3d X_WC =
      model.CalcLinkPose(*model.FindLink("mast_camera_optical_frame"), q);
  const hardware::Scene scene = *hardware::LoadScene("objects_on_ground");
  const hardware::ShapeSet shapes(scene.ground, scene.objects);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, info.width() - 1), v(0, info.height() - 1);

  std::map<v1::Stage, std::pair<std::vector<double>, std::vector<double>>>
      times;  // device, compute (s)
  std::vector<double> device_total, compute_total;
  std::map<std::string, int> outcomes;
  for (int done = 0, attempts = 0; done < count && attempts < 100 * count; ++attempts) {
    const Eigen::Vector2d px(u(rng), v(rng));
    const auto hit =
        shapes.Cast(X_WC.translation(), X_WC.linear() * *camera.PixelToRay(px), 1e-4, 50);
    if (!hit || hit->shape < 0) continue;
    ++done;
    v1::DesignateRequest request;
    request.set_camera_id("mast_camera");
    request.mutable_pixel()->set_u(px.x());
    request.mutable_pixel()->set_v(px.y());
    request.set_client_id("benchmark");
    grpc::ClientContext context;
    auto reader = stub->Designate(&context, request);
    v1::DesignateEvent event;
    v1::DesignateResult result;
    while (reader->Read(&event)) {
      if (event.stage() == v1::DONE) result = event.result();
    }
    const grpc::Status status = reader->Finish();
    const std::string stage = status.error_message().substr(0, status.error_message().find(':'));
    ++outcomes[status.ok() ? "OK"
                           : absl::StrCat(absl::StatusCodeToString(
                                              static_cast<absl::StatusCode>(status.error_code())),
                                          " at ", stage)];
    if (!status.ok()) continue;
    double device = 0, compute = 0;
    for (const v1::StageTime& t : result.stage_times()) {
      times[t.stage()].first.push_back(t.device_time_ns() * 1e-9);
      times[t.stage()].second.push_back(t.compute_time_ns() * 1e-9);
      device += t.device_time_ns() * 1e-9;
      compute += t.compute_time_ns() * 1e-9;
    }
    device_total.push_back(device);
    compute_total.push_back(compute);
  }
  std::printf(
      "\nPlan-only designations on objects_on_ground from the mast camera (random pixels on "
      "objects),\n"
      "rig variant %s, four services in one process, every designation scanning; %d requested.\n"
      "Outcomes:",
      variant.c_str(), count);
  for (const auto& [what, n] : outcomes) std::printf(" %s %d;", what.c_str(), n);
  std::printf(
      "\n\n| stage | device median s | device p95 s | compute median s | compute p95 s |\n");
  std::printf("|-------|-----------------|--------------|------------------|---------------|\n");
  for (const auto& [stage, t] : times) {
    std::printf("| %-8s | %15.3f | %12.3f | %16.4f | %13.4f |\n", v1::Stage_Name(stage).c_str(),
                bench::Quantile(t.first, 0.5), bench::Quantile(t.first, 0.95),
                bench::Quantile(t.second, 0.5), bench::Quantile(t.second, 0.95));
  }
  std::printf("| %-8s | %15.3f | %12.3f | %16.4f | %13.4f |\n", "total",
              bench::Quantile(device_total, 0.5), bench::Quantile(device_total, 0.95),
              bench::Quantile(compute_total, 0.5), bench::Quantile(compute_total, 0.95));
  std::vector<double> ratio;
  for (size_t i = 0; i < device_total.size(); ++i)
    ratio.push_back(compute_total[i] / device_total[i]);
  std::printf(
      "\ncompute / device time per designation: median %.1f%%, p95 %.1f%% (target: 5%% or less)\n",
      100 * bench::Quantile(ratio, 0.5), 100 * bench::Quantile(ratio, 0.95));
  server->Shutdown();
  return 0;
}
