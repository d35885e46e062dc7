#include "client/cli/fleet_commands.h"

#include <cstdio>
#include <future>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/probe.h"
#include "designate/v1/orchestrator.grpc.pb.h"

namespace designate::cli {
namespace {

// One robot's line: up (cameras, controller, what moves) or down (why).
std::string RobotLine(const client::FleetRobot& robot, std::chrono::milliseconds timeout) {
  const std::string head = absl::StrCat(robot.name, "\t", robot.channel.server, "\t");
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::MakeChannel(robot.channel);
  if (!channel.ok()) return absl::StrCat(head, "DOWN (", channel.status().message(), ")");
  absl::StatusOr<std::string> health =
      client::CheckHealth(*channel, "designate.v1.Orchestrator", timeout);
  if (!health.ok()) return absl::StrCat(head, "DOWN (", health.status().ToString(), ")");
  if (*health != "SERVING") return absl::StrCat(head, "DOWN (health ", *health, ")");
  auto stub = v1::Orchestrator::NewStub(*channel);
  const auto deadline = [&](grpc::ClientContext* c) {
    c->set_deadline(std::chrono::system_clock::now() + timeout);
  };
  grpc::ClientContext cameras_context, activity_context;
  deadline(&cameras_context);
  deadline(&activity_context);
  v1::ListCamerasResponse cameras;
  v1::Activity activity;
  std::vector<std::string> ids;
  if (grpc::Status s = stub->ListCameras(&cameras_context, {}, &cameras); s.ok()) {
    for (const auto& c : cameras.cameras()) ids.push_back(c.id());
  } else {
    ids.push_back(absl::StrCat("(cameras: ", s.error_message(), ")"));
  }
  const grpc::Status active = stub->GetActivity(&activity_context, {}, &activity);
  std::string controller = !active.ok() ? absl::StrCat("(activity: ", active.error_message(), ")")
                           : activity.controlling_client().empty()
                               ? "free"
                               : absl::StrCat("held by ", activity.controlling_client());
  return absl::StrCat(head, "up\tcameras ", absl::StrJoin(ids, ","), "\tarm ", controller,
                      activity.stopped() ? "\tSTOPPED" : "",
                      activity.arm_moving() || activity.base_moving() ? "\tmoving" : "",
                      "\trunning ", activity.running_size());
}

/// Every robot in the fleet, asked at once: an unreachable one shows as down after the timeout,
/// the others as they answer. Exit 0 when every robot is up, 1 otherwise; 2 for a fleet file that
/// cannot be read or is malformed (as with --robot), so that it is told apart from a robot down.
int RunRobots(const Common& common) {
  if (common.fleet.empty()) {
    Fail("robots needs --fleet FILE");
    return 2;
  }
  absl::StatusOr<std::vector<client::FleetRobot>> fleet = client::LoadFleet(common.fleet);
  if (!fleet.ok()) {
    Fail(std::string(fleet.status().message()));
    return 2;
  }
  std::vector<std::future<std::string>> lines;
  for (const client::FleetRobot& robot : *fleet) {
    lines.push_back(std::async(std::launch::async, RobotLine, robot, common.Timeout()));
  }
  bool all_up = true;
  std::printf("robot\torchestrator\tstate\n");
  for (std::future<std::string>& line : lines) {
    const std::string text = line.get();
    all_up = all_up && text.find("\tup\t") != std::string::npos;
    std::printf("%s\n", text.c_str());
  }
  return all_up ? 0 : 1;
}

}  // namespace

void AddFleetCommands(CLI::App& app, const Common& common, int* result) {
  app.add_subcommand("robots",
                     "every robot in --fleet FILE: up or down (why), its cameras, who holds its "
                     "arm (exit 1 when one is down)")
      ->callback([&common, result] { *result = RunRobots(common); });
}

}  // namespace designate::cli
