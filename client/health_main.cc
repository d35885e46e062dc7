// designate-health: the container health check. Asks a server's grpc.health.v1 service whether
// it (or one of its services) is SERVING; exit 0 if so, 1 otherwise, with one line saying why.
// Small on purpose (gRPC only): it goes into every service image.

#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/channel.h"
#include "client/probe.h"

int main(int argc, char** argv) {
  designate::client::ChannelOptions options;
  std::string service;
  double timeout_s = 3.0;
  CLI::App app("designate-health: exit 0 when the server's health service says SERVING",
               "designate-health");
  app.add_option("--server", options.server, "server HOST:PORT (default 127.0.0.1:50050)");
  app.add_option("--service", service, "a service's full name (default: the whole server)");
  app.add_option("--timeout-s", timeout_s, "deadline, seconds (default 3)");
  app.add_option("--ca", options.ca, "mutual TLS: the CA that signed the server's certificate");
  app.add_option("--cert", options.cert, "mutual TLS: this client's certificate");
  app.add_option("--key", options.key, "mutual TLS: this client's key");
  CLI11_PARSE(app, argc, argv);
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = designate::client::MakeChannel(options);
  if (!channel.ok()) {
    std::fprintf(stderr, "designate-health: %s\n", std::string(channel.status().message()).c_str());
    return 2;
  }
  absl::StatusOr<std::string> status = designate::client::CheckHealth(
      *channel, service, std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
  if (!status.ok()) {
    std::fprintf(stderr, "designate-health: %s: %s\n", options.server.c_str(),
                 status.status().ToString().c_str());
    return 1;
  }
  std::printf("%s\n", status->c_str());
  return *status == "SERVING" ? 0 : 1;
}
