// The orchestrator issue's benchmark: plan-only designations on the default simulated scene,
// per-stage device time (the sim models time_scale 1: what the devices would take) and compute
// time, median and p95, over the four services in one in-process server. Then the same clicks
// again, executed with the base allowed to drive (APPROACH), each from the start pose on a fresh
// stack: the share that ends DONE with and without an approach, and the drives' device time.
// Between the two, the reach view's cost and how often its shading at the clicked pixel agreed
// with what the click's designation did.
// Prints markdown tables; asserts nothing. Usage: designate_benchmark [designations] [rig
// variant] (variants: lidar_ptu, the default; rgbd_mast; rgbd_ptu; lidar3d_mast:
// docs/hardware_gateway.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>

#include "absl/strings/str_cat.h"
#include "benchmarks/stack.h"
#include "benchmarks/stats.h"
#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "hardware_gateway/assets.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/shapes.h"
#include "libs/camera/camera_model.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/camera_info.h"

namespace {

using namespace designate;
using bench::MakeStack;
using bench::Stack;

// One designation: its status and, when it ended DONE, its result.
grpc::Status Designate(v1::Orchestrator::Stub& stub, const Eigen::Vector2d& px, bool drive,
                       v1::DesignateResult* result) {
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  request.mutable_pixel()->set_u(px.x());
  request.mutable_pixel()->set_v(px.y());
  request.set_client_id("benchmark");
  request.set_execute(drive);
  request.set_allow_base_motion(drive);
  grpc::ClientContext context;
  auto reader = stub.Designate(&context, request);
  v1::DesignateEvent event;
  while (reader->Read(&event)) {
    if (event.stage() == v1::DONE) *result = event.result();
  }
  return reader->Finish();
}

// A reach view of the mast camera, and the wall time it took (s).
std::pair<v1::ReachView, double> ReachViewOf(v1::Orchestrator::Stub& stub, int columns, int rows) {
  v1::GetReachViewRequest request;
  request.set_camera_id("mast_camera");
  request.set_columns(columns);
  request.set_rows(rows);
  grpc::ClientContext context;
  v1::ReachView view;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status status = stub.GetReachView(&context, request, &view);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!status.ok()) std::printf("GetReachView failed: %s\n", status.error_message().c_str());
  return {view, s};
}

// The reach view's hint at the clicked pixels against what their plan-only designations did:
// how often the shading an operator saw before the click agreed with the outcome.
void PrintReachAgreement(v1::Orchestrator::Stub& stub, const std::vector<Eigen::Vector2d>& clicked,
                         const std::vector<grpc::StatusCode>& codes) {
  for (const auto& [columns, rows] : {std::pair{32, 24}, {64, 48}}) {
    std::vector<double> seconds, per_cell_ms;
    v1::ReachView view;
    for (int k = 0; k < 5; ++k) {
      auto [answer, s] = ReachViewOf(stub, columns, rows);
      view = answer;
      seconds.push_back(s);
      per_cell_ms.push_back(1e3 * s / (columns * rows));
    }
    std::printf(
        "\nReach view %dx%d of the mast camera after the run (map of every scan): wall time "
        "median %.3f s, p95 %.3f s (%.3f ms a cell); %u cells from the map, %u by IK\n",
        columns, rows, bench::Quantile(seconds, 0.5), bench::Quantile(seconds, 0.95),
        bench::Quantile(per_cell_ms, 0.5), view.cells_on_map(), view.ik_checks());
    if (columns != 64) continue;
    // view class -> designation outcome -> count.
    std::map<std::string, std::map<std::string, int>> table;
    for (size_t i = 0; i < clicked.size(); ++i) {
      const int c = static_cast<int>(clicked[i].x() * columns / view.width());
      const int r = static_cast<int>(clicked[i].y() * rows / view.height());
      const std::string shown = v1::Reach_Name(view.cells(r * columns + c));
      const std::string did =
          codes[i] == grpc::StatusCode::OK                    ? "DONE"
          : codes[i] == grpc::StatusCode::OUT_OF_RANGE        ? "OUT_OF_RANGE (suggested or none)"
          : codes[i] == grpc::StatusCode::FAILED_PRECONDITION ? "FAILED_PRECONDITION (blocked)"
                                                              : "other";
      ++table[shown][did];
    }
    std::printf(
        "\n| shaded at the click (64x48) | designation outcome | clicks |\n|---|---|---|\n");
    for (const auto& [shown, row] : table) {
      for (const auto& [did, n] : row)
        std::printf("| %s | %s | %d |\n", shown.c_str(), did.c_str(), n);
    }
  }
}

std::string OutcomeOf(const grpc::Status& status) {
  const std::string stage = status.error_message().substr(0, status.error_message().find(':'));
  return status.ok()
             ? "OK"
             : absl::StrCat(
                   absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code())),
                   " at ", stage);
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 100;
  const std::string variant = argc > 2 ? argv[2] : "lidar_ptu";
  std::unique_ptr<Stack> stack = MakeStack(variant);
  v1::Orchestrator::Stub* stub = stack->stub.get();
  v1::HardwareGateway::Stub* gateway = stack->gateway.get();

  // Pixels on the scene's objects, from the mast camera at the rig's start pose.
  grpc::ClientContext info_context;
  v1::GetCameraInfoRequest info_request;
  info_request.set_camera_id("mast_camera");
  v1::CameraInfo info;
  if (!gateway->GetCameraInfo(&info_context, info_request, &info).ok()) return 1;
  const camera::CameraModel camera = *wire::CameraModelFromProto(info);
  grpc::ClientContext description_context;
  v1::RobotDescription description;
  if (!gateway->GetRobotDescription(&description_context, {}, &description).ok()) return 1;
  const robot_model::RobotModel model = *robot_model::ParseUrdf(description.urdf());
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
  std::vector<double> motion_s, points;  // the planned arm motion: its duration, its points.
  std::map<std::string, int> outcomes;
  std::map<std::string, std::string> examples;  // the first message of each outcome.
  std::vector<Eigen::Vector2d> clicked;
  for (int attempts = 0; static_cast<int>(clicked.size()) < count && attempts < 100 * count;
       ++attempts) {
    const Eigen::Vector2d px(u(rng), v(rng));
    const auto hit =
        shapes.Cast(X_WC.translation(), X_WC.linear() * *camera.PixelToRay(px), 1e-4, 50);
    if (hit && hit->shape >= 0) clicked.push_back(px);
  }
  std::vector<grpc::StatusCode> codes;
  for (const Eigen::Vector2d& px : clicked) {
    v1::DesignateResult result;
    const grpc::Status status = Designate(*stub, px, false, &result);
    ++outcomes[OutcomeOf(status)];
    examples.emplace(OutcomeOf(status), status.error_message());
    codes.push_back(status.error_code());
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
    if (result.path().points_size() > 1) {
      motion_s.push_back(result.path().points().rbegin()->time_from_start_ns() * 1e-9);
      points.push_back(result.path().points_size());
    }
  }
  std::printf(
      "\nPlan-only designations on objects_on_ground from the mast camera (random pixels on "
      "objects),\n"
      "rig variant %s, four services in one process, every designation scanning; %d requested.\n"
      "Outcomes:",
      variant.c_str(), count);
  for (const auto& [what, n] : outcomes) std::printf(" %s %d;", what.c_str(), n);
  std::printf("\nThe first message of each:\n");
  for (const auto& [what, message] : examples) {
    if (what != "OK") std::printf("- %s: %s\n", what.c_str(), message.c_str());
  }
  std::printf("\n| stage | device median s | device p95 s | compute median s | compute p95 s |\n");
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
  std::printf(
      "planned arm motion (what executing the paths would add, blended through their corners): "
      "median %.2f s, p95 %.2f s over %zu paths, median %.0f trajectory points\n",
      bench::Quantile(motion_s, 0.5), bench::Quantile(motion_s, 0.95), motion_s.size(),
      bench::Quantile(points, 0.5));
  PrintReachAgreement(*stub, clicked, codes);
  stack.reset();

  // The same clicks, executed with the base allowed to drive, each from the start pose.
  std::map<std::string, int> driven_outcomes;
  std::map<std::string, std::string> driven_examples;
  std::vector<double> drive_device, drive_distance, approach_compute;
  int done_here = 0, done_after_drive = 0;
  for (const Eigen::Vector2d& px : clicked) {
    std::unique_ptr<Stack> fresh = MakeStack(variant);
    v1::DesignateResult result;
    const grpc::Status status = Designate(*fresh->stub, px, true, &result);
    ++driven_outcomes[OutcomeOf(status)];
    driven_examples.emplace(OutcomeOf(status), status.error_message());
    if (!status.ok()) continue;
    if (!result.approach().driven()) {
      ++done_here;
      continue;
    }
    ++done_after_drive;
    drive_distance.push_back(result.approach().distance_m());
    for (const v1::StageTime& t : result.stage_times()) {
      if (t.stage() != v1::APPROACH) continue;
      drive_device.push_back(t.device_time_ns() * 1e-9);
      approach_compute.push_back(t.compute_time_ns() * 1e-9);
    }
  }
  const double n = std::max<size_t>(clicked.size(), 1);
  std::printf(
      "\nThe same %zu clicks executed with allow_base_motion, each from the start pose.\n"
      "Outcomes:",
      clicked.size());
  for (const auto& [what, k] : driven_outcomes) std::printf(" %s %d;", what.c_str(), k);
  std::printf("\nThe first message of each:\n");
  for (const auto& [what, message] : driven_examples) {
    if (what != "OK") std::printf("- %s: %s\n", what.c_str(), message.c_str());
  }
  std::printf(
      "\n| ends DONE | share |\n|---|---|\n| without an approach (the plan-only run) | %.0f%% |\n"
      "| from where it stands (execute) | %.0f%% |\n| after an approach | %.0f%% |\n"
      "| with or without one | %.0f%% |\n",
      100.0 * outcomes["OK"] / n, 100.0 * done_here / n, 100.0 * done_after_drive / n,
      100.0 * (done_here + done_after_drive) / n);
  std::printf(
      "\n| approach (%zu driven) | median | p95 |\n|---|---|---|\n| drive device time s | %.2f | "
      "%.2f |\n| drive distance m | %.2f | %.2f |\n| APPROACH compute s | %.3f | %.3f |\n",
      drive_device.size(), bench::Quantile(drive_device, 0.5), bench::Quantile(drive_device, 0.95),
      bench::Quantile(drive_distance, 0.5), bench::Quantile(drive_distance, 0.95),
      bench::Quantile(approach_compute, 0.5), bench::Quantile(approach_compute, 0.95));
  return 0;
}
