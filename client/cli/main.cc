// designate-cli: a command-line client for designate servers. Each subcommand talks to one server
// (--server HOST:PORT, the all-in-one or orchestrator by default) and exits non-zero with one line
// on stderr when the server says no.

#include <CLI/CLI.hpp>
#include <iostream>

#include "client/cli/common.h"
#include "client/cli/fleet_commands.h"
#include "client/cli/gateway_commands.h"
#include "client/cli/kinematics_commands.h"
#include "client/cli/orchestrator_commands.h"
#include "client/cli/record_command.h"
#include "client/probe.h"

namespace {

using designate::cli::Common;
using designate::cli::Fail;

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "designate-cli: talk to designate servers (video designation of manipulation "
      "targets).\nStart a server first, e.g. build/bin/designate-allinone.",
      "designate-cli");
  app.require_subcommand(1);
  Common common;
  app.add_option("--server", common.server, "server HOST:PORT (default 127.0.0.1:50050)");
  app.add_option("--timeout-s", common.timeout_s, "deadline of each call, seconds (default 10)");
  app.add_option("--ca", common.ca,
                 "mutual TLS: PEM of the CA that signed the server's certificate");
  app.add_option("--cert", common.cert, "mutual TLS: this client's certificate (PEM)");
  app.add_option("--key", common.key, "mutual TLS: this client's private key (PEM)");
  app.add_option("--fleet", common.fleet,
                 "fleet file (YAML: robots with their orchestrator address and TLS files)");
  app.add_option("--robot", common.robot,
                 "talk to this robot of --fleet (instead of --server and the TLS flags)");
  int result = 0;

  app.add_subcommand("services", "list the services the server offers (reflection)")->callback([&] {
    result = RunServices(common);
  });
  app.add_subcommand("health", "health of the server and of each of its services")->callback([&] {
    result = RunHealth(common);
  });

  designate::cli::AddKinematicsCommands(app, common, &result);
  designate::cli::AddGatewayCommands(app, common, &result);
  designate::cli::AddRecordCommand(app, common, &result);
  designate::cli::AddOrchestratorCommands(app, common, &result);
  designate::cli::AddFleetCommands(app, common, &result);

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
