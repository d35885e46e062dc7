#include "client/cli/orchestrator_commands.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/annotate.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "libs/geometry/spec_defaults.h"

namespace designate::cli {
namespace {

using v1::Orchestrator;

int RunCameras(const Common& common) {
  auto stub = Orchestrator::NewStub(common.Channel());
  grpc::ClientContext context;
  common.SetDeadline(&context);
  v1::ListCamerasResponse cameras;
  if (grpc::Status s = stub->ListCameras(&context, {}, &cameras); !s.ok())
    return Fail(s, "ListCameras");
  for (const auto& c : cameras.cameras()) {
    std::printf("%-16s %ux%u  %s\n", c.id().c_str(), c.width(), c.height(), c.frame_id().c_str());
  }
  return 0;
}

const char* StateName(v1::DeviceDiagnostics::State state) {
  switch (state) {
    case v1::DeviceDiagnostics::OK:
      return "ok";
    case v1::DeviceDiagnostics::DEGRADED:
      return "DEGRADED";
    case v1::DeviceDiagnostics::DOWN:
      return "DOWN";
    default:
      return "?";
  }
}

/// One line per device, then its counters and last error; exit 1 when any device is down.
int RunDevices(const Common& common) {
  auto stub = Orchestrator::NewStub(common.Channel());
  grpc::ClientContext context;
  common.SetDeadline(&context);
  v1::GetDiagnosticsResponse diagnostics;
  if (grpc::Status s = stub->GetDiagnostics(&context, {}, &diagnostics); !s.ok())
    return Fail(s, "GetDiagnostics");
  bool any_down = false;
  std::printf("%-16s %-13s %-14s %-9s %8s  %s\n", "device", "kind", "driver", "state", "rate Hz",
              "detail");
  for (const auto& d : diagnostics.devices()) {
    any_down |= d.state() == v1::DeviceDiagnostics::DOWN;
    std::printf("%-16s %-13s %-14s %-9s %8.1f  %s\n", d.id().c_str(), d.kind().c_str(),
                d.driver().c_str(), StateName(d.state()), d.rate_hz(), d.detail().c_str());
    std::string counters;
    for (const auto& [name, count] : d.counters())
      absl::StrAppend(&counters, " ", name, "=", count);
    if (!counters.empty()) std::printf("%16s  counters:%s\n", "", counters.c_str());
    if (!d.last_error().empty()) {
      const double ago = (diagnostics.stamp_ns() - d.last_error_stamp_ns()) * 1e-9;
      std::printf("%16s  last error %.1f s ago: %s\n", "", ago, d.last_error().c_str());
    }
  }
  return any_down ? 1 : 0;
}

struct DesignateFlags {
  std::string camera, pixel, client = "designate-cli", output = "designation.png";
  bool execute = false, drive = false;
  double standoff_m = 0.0;
};

void PrintApproach(const v1::Approach& a) {
  std::printf("  %-13s %.2f m forward, %.2f m left, turn %.0f deg: %.2f m, %.1f s%s\n", "approach",
              a.forward_m(), a.left_m(), a.heading_rad() * 180 / M_PI, a.distance_m(),
              a.drive_time_s(), a.driven() ? " (driven)" : "");
}

void PrintPoint(const char* label, const v1::PointStamped& p) {
  std::printf("  %-13s (%.4f, %.4f, %.4f) m in %s\n", label, p.point().x(), p.point().y(),
              p.point().z(), p.header().frame_id().c_str());
}

void PrintResult(const v1::DesignateResult& r) {
  std::printf("result %s:\n", r.designation_id().c_str());
  PrintPoint("estimated POI", r.estimated_poi());
  PrintPoint("refined POI", r.refined_poi());
  const auto& g = r.goal_pose().position();
  std::printf("  %-13s (%.4f, %.4f, %.4f) m\n", "goal", g.x(), g.y(), g.z());
  std::printf("  %-13s %s:", "joints", r.ik_mode().c_str());
  for (int i = 0; i < r.joint_solution().name_size(); ++i)
    std::printf(" %.3f", r.joint_solution().position(i));
  const double motion_s =
      r.path().points().empty() ? 0.0 : r.path().points().rbegin()->time_from_start_ns() * 1e-9;
  std::printf("\n  %-13s %d trajectory points, %.2f s of arm motion, %s\n", "path",
              r.path().points_size(), motion_s, r.executed() ? "executed" : "not executed");
  if (r.has_approach()) PrintApproach(r.approach());
  int64_t device = 0, compute = 0;
  for (const auto& t : r.stage_times()) {
    std::printf("    %-9s device %8.3f s  compute %8.4f s\n", v1::Stage_Name(t.stage()).c_str(),
                t.device_time_ns() * 1e-9, t.compute_time_ns() * 1e-9);
    device += t.device_time_ns();
    compute += t.compute_time_ns();
  }
  std::printf("    %-9s device %8.3f s  compute %8.4f s\n", "total", device * 1e-9, compute * 1e-9);
}

int RunDesignate(const Common& common, const DesignateFlags& flags) {
  std::vector<std::string> parts = absl::StrSplit(flags.pixel, ',');
  double u = 0, v = 0;
  if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &u) || !absl::SimpleAtod(parts[1], &v)) {
    return Fail("--pixel must be U,V in pixels (e.g. 640,400), got '" + flags.pixel + "'");
  }
  auto stub = Orchestrator::NewStub(common.Channel());
  // The frame to annotate, whose stamp then fixes the camera pose; without an image to write,
  // the latest frame (stamp 0) spares a frame's transfer.
  v1::Frame frame;
  frame.set_camera_id(flags.camera);
  if (!flags.output.empty()) {
    grpc::ClientContext context;
    common.SetDeadline(&context);
    v1::GetFrameRequest request;
    request.set_camera_id(flags.camera);
    if (grpc::Status s = stub->GetFrame(&context, request, &frame); !s.ok())
      return Fail(s, "GetFrame");
  }
  v1::DesignateRequest request;
  request.set_camera_id(frame.camera_id());
  request.mutable_pixel()->set_u(u);
  request.mutable_pixel()->set_v(v);
  request.set_frame_stamp_ns(frame.stamp_ns());
  request.set_execute(flags.execute);
  request.set_allow_base_motion(flags.drive);
  request.set_standoff_m(flags.standoff_m);
  request.set_client_id(flags.client);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  auto reader = stub->Designate(&context, request);
  v1::DesignateEvent event;
  v1::DesignateResult result;
  std::optional<v1::Approach> suggested;
  while (reader->Read(&event)) {
    std::printf("[%-8s] %s\n", v1::Stage_Name(event.stage()).c_str(), event.message().c_str());
    std::fflush(stdout);
    if (event.stage() == v1::DONE) result = event.result();
    if (event.has_approach()) suggested = event.approach();
  }
  if (grpc::Status s = reader->Finish(); !s.ok()) {
    if (suggested && !suggested->driven()) {
      std::printf("the arm reaches the object from elsewhere:\n");
      PrintApproach(*suggested);
      std::printf("  designate again with --execute --drive to drive there and reach it\n");
    }
    return Fail(s, "Designate");
  }
  PrintResult(result);
  if (!flags.output.empty()) {
    absl::StatusOr<std::string> image =
        client::AnnotateDesignation(frame.jpeg(), request.pixel(), result, flags.output);
    if (!image.ok()) return Fail("annotated image: " + std::string(image.status().message()));
    std::ofstream(flags.output, std::ios::binary) << *image;
    std::printf("annotated frame: %s\n", flags.output.c_str());
  }
  return 0;
}

int RunStop(const Common& common, const std::string& client, bool resume) {
  auto stub = Orchestrator::NewStub(common.Channel());
  grpc::ClientContext context;
  common.SetDeadline(&context);
  if (resume) {
    v1::OrchestratorResumeRequest request;
    request.set_client_id(client);
    v1::OrchestratorResumeResponse response;
    if (grpc::Status s = stub->Resume(&context, request, &response); !s.ok())
      return Fail(s, "Resume");
    std::printf("motion allowed again\n");
    return 0;
  }
  v1::StopRequest request;
  request.set_client_id(client);
  request.set_reason("designate-cli stop");
  v1::StopResponse response;
  if (grpc::Status s = stub->Stop(&context, request, &response); !s.ok()) return Fail(s, "Stop");
  std::printf("stopped: all motion halted until 'designate-cli resume'\n");
  return 0;
}

int RunHistory(const Common& common, int limit) {
  auto stub = Orchestrator::NewStub(common.Channel());
  grpc::ClientContext context;
  common.SetDeadline(&context);
  v1::ListDesignationsRequest request;
  request.set_limit(limit);
  v1::ListDesignationsResponse response;
  if (grpc::Status s = stub->ListDesignations(&context, request, &response); !s.ok())
    return Fail(s, "ListDesignations");
  for (const auto& d : response.designations()) {
    std::printf("%s  %-14s %-8s %-19s pixel (%.0f, %.0f) on %s%s  %s\n", d.designation_id().c_str(),
                d.client_id().c_str(), d.request().execute() ? "execute" : "plan",
                d.outcome().c_str(), d.request().pixel().u(), d.request().pixel().v(),
                d.request().camera_id().c_str(), d.result().executed() ? " (moved)" : "",
                d.message().c_str());
  }
  return 0;
}

struct ReachViewFlags {
  std::string camera;
  uint32_t columns = 0, rows = 0;
};

char ReachGlyph(v1::Reach reach) {
  switch (reach) {
    case v1::REACH_NOW:
      return '#';
    case v1::REACH_AFTER_APPROACH:
      return '+';
    case v1::REACH_BEYOND:
      return '.';
    default:
      return ' ';
  }
}

/// The camera's reach view as a character grid, one character per cell.
int RunReachView(const Common& common, const ReachViewFlags& flags) {
  auto stub = Orchestrator::NewStub(common.Channel());
  grpc::ClientContext context;
  common.SetDeadline(&context);
  v1::GetReachViewRequest request;
  request.set_camera_id(flags.camera);
  request.set_columns(flags.columns);
  request.set_rows(flags.rows);
  v1::ReachView view;
  if (grpc::Status s = stub->GetReachView(&context, request, &view); !s.ok())
    return Fail(s, "GetReachView");
  std::printf(
      "%s %ux%u, %ux%u cells (%u from the map, the rest from the ground): %u reachable "
      "now (#), %u after an approach (+), beyond (.), no surface ( )\n",
      view.camera_id().c_str(), view.width(), view.height(), view.columns(), view.rows(),
      view.cells_on_map(), view.reachable_now(), view.after_approach());
  for (uint32_t r = 0; r < view.rows(); ++r) {
    std::string line(view.columns(), ' ');
    for (uint32_t c = 0; c < view.columns(); ++c) {
      const int at = static_cast<int>(r * view.columns() + c);
      if (at < view.cells_size()) line[c] = ReachGlyph(view.cells(at));
    }
    std::printf("|%s|\n", line.c_str());
  }
  return 0;
}

std::string DescribeActivity(const v1::Activity& a) {
  std::string text = absl::StrCat(
      "controlling client: ", a.controlling_client().empty() ? "none" : a.controlling_client(),
      a.stopped() ? "  STOPPED" : "", a.arm_moving() ? "  arm moving" : "",
      a.ptu_moving() ? "  PTU moving" : "", a.base_moving() ? "  base moving" : "", "  observers ",
      a.observers());
  for (const v1::RunningDesignation& r : a.running()) {
    absl::StrAppend(&text, "\n  running ", r.designation_id(), " by ", r.client_id(), " (",
                    r.request().execute() ? "execute" : "plan", ") at ", v1::Stage_Name(r.stage()));
  }
  return text;
}

int RunActivity(const Common& common) {
  auto stub = Orchestrator::NewStub(common.Channel());
  grpc::ClientContext context;
  common.SetDeadline(&context);
  v1::Activity activity;
  if (grpc::Status s = stub->GetActivity(&context, {}, &activity); !s.ok())
    return Fail(s, "GetActivity");
  std::printf("%s\n", DescribeActivity(activity).c_str());
  return 0;
}

struct WatchFlags {
  std::string client;
  int designations = 0;  // stop after this many have finished; 0: until interrupted.
};

/// Every designation's events, from whichever client, one line each, as they happen.
int RunWatch(const Common& common, const WatchFlags& flags) {
  auto stub = Orchestrator::NewStub(common.Channel());
  grpc::ClientContext context;  // no deadline: a watch lasts.
  v1::WatchDesignationsRequest request;
  request.set_client_id(flags.client);
  auto reader = stub->WatchDesignations(&context, request);
  v1::WatchEvent e;
  int finished = 0;
  while (reader->Read(&e)) {
    const std::string who = absl::StrCat(e.designation_id(), " ", e.client_id(),
                                         e.replay() ? " (before you joined)" : "");
    if (e.has_activity()) {
      std::printf("activity: %s\n", DescribeActivity(e.activity()).c_str());
    } else if (e.has_started()) {
      std::printf("%s: started %s pixel (%.0f, %.0f) on %s\n", who.c_str(),
                  e.started().execute() ? "execute" : "plan", e.started().pixel().u(),
                  e.started().pixel().v(), e.started().camera_id().c_str());
    } else if (e.has_event()) {
      std::printf("%s: [%s] %s\n", who.c_str(), v1::Stage_Name(e.event().stage()).c_str(),
                  e.event().message().c_str());
    } else if (e.has_finished()) {
      std::printf("%s: finished %s %s\n", who.c_str(), e.finished().outcome().c_str(),
                  e.finished().message().c_str());
      if (flags.designations > 0 && ++finished >= flags.designations) {
        std::fflush(stdout);
        context.TryCancel();
        break;
      }
    }
    std::fflush(stdout);
  }
  const grpc::Status status = reader->Finish();
  if (status.ok() || status.error_code() == grpc::StatusCode::CANCELLED) return 0;
  return Fail(status, "WatchDesignations");
}

}  // namespace

void AddOrchestratorCommands(CLI::App& app, const Common& common, int* result) {
  app.add_subcommand("cameras", "list the cameras you can designate from")
      ->callback([&common, result] { *result = RunCameras(common); });
  app.add_subcommand("devices",
                     "every device's health: driver, state, measured rate, error counters, last "
                     "error (exit 1 when one is down)")
      ->callback([&common, result] { *result = RunDevices(common); });

  static DesignateFlags designate;
  CLI::App* d = app.add_subcommand(
      "designate",
      "click a pixel: the robot finds the object there and plans (or, with --execute, "
      "moves) its arm to a safe offset from it; prints each stage and the result");
  d->add_option("--camera", designate.camera,
                "camera id (designate-cli cameras; default: the first)");
  d->add_option("--pixel", designate.pixel, "the clicked pixel U,V (pixels, origin top-left)")
      ->required();
  d->add_flag("--execute", designate.execute,
              "move the arm along the planned path (default: plan only)");
  d->add_flag("--drive", designate.drive,
              "with --execute: let the base drive to where the arm reaches the object (APPROACH); "
              "without it, an object out of reach only gets a suggestion");
  d->add_option("--standoff", designate.standoff_m,
                absl::StrCat("metres between the end effector and the object (default ",
                             kDefaultStandoffM, ")"));
  d->add_option("--client", designate.client, "who is asking (default designate-cli)");
  d->add_option("-o,--output", designate.output,
                "annotated frame to write, .png or .jpg (default designation.png; empty: none)");
  d->callback([&common, result] { *result = RunDesignate(common, designate); });

  static ReachViewFlags reach_view;
  CLI::App* rv = app.add_subcommand(
      "reach-view", "what the arm can reach in a camera's view now, as a grid of characters");
  rv->add_option("--camera", reach_view.camera, "camera id (default: the first)");
  rv->add_option("--columns", reach_view.columns, "cells across (default 32)");
  rv->add_option("--rows", reach_view.rows, "cells down (default 24)");
  rv->callback([&common, result] { *result = RunReachView(common, reach_view); });

  app.add_subcommand("activity",
                     "who controls the arm, what moves, and the designations running now")
      ->callback([&common, result] { *result = RunActivity(common); });
  static WatchFlags watch;
  CLI::App* w = app.add_subcommand(
      "watch", "every designation's stages as they happen, from whichever client (no lease)");
  w->add_option("--client", watch.client, "only this client's designations");
  w->add_option("--count", watch.designations, "stop after this many designations finished");
  w->callback([&common, result] { *result = RunWatch(common, watch); });

  static std::string stop_client = "designate-cli";
  app.add_subcommand("stop", "halt all motion now, whoever started it")
      ->callback([&common, result] { *result = RunStop(common, stop_client, false); });
  app.add_subcommand("resume", "allow motion again after stop")->callback([&common, result] {
    *result = RunStop(common, stop_client, true);
  });

  static int limit = 20;
  CLI::App* h =
      app.add_subcommand("history", "the latest designations from the audit log, newest first");
  h->add_option("--limit", limit, "how many (default 20)");
  h->callback([&common, result] { *result = RunHistory(common, limit); });
}

}  // namespace designate::cli
