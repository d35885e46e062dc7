// designate-cli: a command-line client for designate servers. Each subcommand talks to one server
// (--server HOST:PORT, the all-in-one or orchestrator by default) and exits non-zero with one line
// on stderr when the server says no.

#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>

#include "absl/status/status.h"
#include "client/probe.h"
#include "designate/v1/kinematics.grpc.pb.h"

namespace {

using designate::v1::Kinematics;

struct Common {
  std::string server = "127.0.0.1:50050";
  double timeout_s = 10.0;

  std::shared_ptr<grpc::Channel> Channel() const {
    return grpc::CreateChannel(server, grpc::InsecureChannelCredentials());
  }
  std::chrono::milliseconds Timeout() const {
    return std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  }
  void SetDeadline(grpc::ClientContext* context) const {
    context->set_deadline(std::chrono::system_clock::now() + Timeout());
  }
};

int Fail(const std::string& what) {
  std::cerr << "designate-cli: " << what << std::endl;
  return 1;
}

int Fail(const grpc::Status& status, const std::string& rpc) {
  return Fail(rpc + " failed: " +
              absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code())) + ": " +
              status.error_message());
}

int RunServices(const Common& common) {
  auto names = designate::client::ListServicesByReflection(common.Channel(), common.Timeout());
  if (!names.ok()) return Fail("reflection on " + common.server + ": " + names.status().ToString());
  for (const std::string& name : *names) std::cout << name << "\n";
  return 0;
}

int RunHealth(const Common& common) {
  auto channel = common.Channel();
  auto names = designate::client::ListServicesByReflection(channel, common.Timeout());
  if (!names.ok()) return Fail("reflection on " + common.server + ": " + names.status().ToString());
  bool all_serving = true;
  std::vector<std::string> services = {""};
  services.insert(services.end(), names->begin(), names->end());
  for (const std::string& service : services) {
    if (service.starts_with("grpc.")) continue;
    auto status = designate::client::CheckHealth(channel, service, common.Timeout());
    const std::string shown = status.ok() ? *status : status.status().ToString();
    all_serving = all_serving && status.ok() && *status == "SERVING";
    std::cout << (service.empty() ? "(server)" : service) << "\t" << shown << "\n";
  }
  return all_serving ? 0 : 1;
}

void PrintWorkspace(const designate::v1::Workspace& workspace) {
  const auto& c = workspace.sphere().center();
  std::cout << "workspace sphere in " << workspace.frame_id() << ": centre (" << c.x() << ", "
            << c.y() << ", " << c.z() << ") m, radius " << workspace.sphere().radius()
            << " m, lowest joint " << workspace.lowest_joint() << "\n";
}

int RunLoadRobot(const Common& common, const std::string& urdf_path, const std::string& base,
                 const std::string& tip) {
  std::ifstream file(urdf_path);
  if (!file) return Fail("cannot read URDF file '" + urdf_path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  designate::v1::LoadRobotRequest request;
  request.set_urdf(text.str());
  request.set_base_link(base);
  request.set_tip_link(tip);
  designate::v1::LoadRobotResponse response;
  grpc::ClientContext context;
  common.SetDeadline(&context);
  grpc::Status status = Kinematics::NewStub(common.Channel())->LoadRobot(&context, request, &response);
  if (!status.ok()) return Fail(status, "LoadRobot");
  std::cout << "loaded " << response.robot_name() << " (" << response.link_count()
            << " links); arm joints:";
  for (const std::string& joint : response.joint_names()) std::cout << " " << joint;
  std::cout << "\n";
  PrintWorkspace(response.workspace());
  return 0;
}

int RunWorkspace(const Common& common) {
  designate::v1::Workspace response;
  grpc::ClientContext context;
  common.SetDeadline(&context);
  grpc::Status status = Kinematics::NewStub(common.Channel())
                            ->GetWorkspace(&context, designate::v1::GetWorkspaceRequest(), &response);
  if (!status.ok()) return Fail(status, "GetWorkspace");
  PrintWorkspace(response);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("designate-cli: talk to designate servers (video designation of manipulation "
               "targets).\nStart a server first, e.g. build/bin/designate-allinone.",
               "designate-cli");
  app.require_subcommand(1);
  Common common;
  app.add_option("--server", common.server, "server HOST:PORT (default 127.0.0.1:50050)");
  app.add_option("--timeout-s", common.timeout_s, "deadline of each call, seconds (default 10)");
  int result = 0;

  app.add_subcommand("services", "list the services the server offers (reflection)")
      ->callback([&] { result = RunServices(common); });
  app.add_subcommand("health", "health of the server and of each of its services")
      ->callback([&] { result = RunHealth(common); });

  std::string urdf, base, tip;
  CLI::App* load = app.add_subcommand("load-robot", "load a URDF into the kinematics service");
  load->add_option("--urdf", urdf, "URDF file")->required();
  load->add_option("--tip", tip, "the arm's last link")->required();
  load->add_option("--base", base, "the arm's base link (default: the URDF's root)");
  load->callback([&] { result = RunLoadRobot(common, urdf, base, tip); });
  app.add_subcommand("workspace", "the loaded arm's workspace sphere")
      ->callback([&] { result = RunWorkspace(common); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "designate-cli: error: " << e.what() << " (see --help)" << std::endl;
    return 2;
  }
  return result;
}
