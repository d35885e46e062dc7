#include "services/chassis/service_main.h"

#include <grpc/support/log.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "absl/strings/str_replace.h"

namespace designate::chassis {
namespace {

struct Flags {
  std::string config_path;
  std::string listen;
  std::string log_level;
  int max_message_mb = 0;
  PeerAddresses peers{"", "", ""};
};

int FailLine(const std::string& program, absl::string_view message, int code) {
  std::cerr << program << ": error: " << absl::StrReplaceAll(message, {{"\n", " "}}) << std::endl;
  return code;
}

void AddFlags(CLI::App& app, const ServiceMainSpec& spec, Flags* flags) {
  app.add_option("--config", flags->config_path, "YAML configuration file (flags override it)");
  app.add_option("--listen", flags->listen,
                 "HOST:PORT to serve on (default " + spec.default_listen + ")");
  app.add_option("--log-level", flags->log_level, "trace, debug, info, warn, error or off");
  app.add_option("--max-message-mb", flags->max_message_mb,
                 "largest gRPC message, MiB (default 64)");
  if (spec.takes_peers) {
    app.add_option("--gateway", flags->peers.gateway, "hardware gateway HOST:PORT");
    app.add_option("--perception", flags->peers.perception, "perception service HOST:PORT");
    app.add_option("--kinematics", flags->peers.kinematics, "kinematics service HOST:PORT");
  }
}

absl::StatusOr<ChassisConfig> ResolveConfig(const ServiceMainSpec& spec, const Flags& flags) {
  ChassisConfig config;
  config.server.listen_address = spec.default_listen;
  std::vector<std::string> sections = spec.config_sections;
  if (spec.takes_peers) sections.push_back("peers");
  if (!flags.config_path.empty()) {
    if (absl::Status s = LoadConfigFile(flags.config_path, sections, &config); !s.ok()) return s;
  }
  if (!flags.listen.empty()) config.server.listen_address = flags.listen;
  if (!flags.log_level.empty()) config.log_level = flags.log_level;
  if (flags.max_message_mb != 0) config.server.max_message_mb = flags.max_message_mb;
  if (!flags.peers.gateway.empty()) config.peers.gateway = flags.peers.gateway;
  if (!flags.peers.perception.empty()) config.peers.perception = flags.peers.perception;
  if (!flags.peers.kinematics.empty()) config.peers.kinematics = flags.peers.kinematics;
  if (absl::Status s = config.Validate(); !s.ok()) return s;
  return config;
}

/// Blocks SIGINT and SIGTERM in this thread and every thread it starts later, so that
/// WaitForShutdownSignal() receives them synchronously.
sigset_t BlockShutdownSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

/// gRPC core's own log lines go to our log, one level lower (its errors, such as the details of a
/// failed bind, are warnings here: the chassis reports the failure itself, on one line).
void LogGrpcCore(gpr_log_func_args* args) {
  switch (args->severity) {
    case GPR_LOG_SEVERITY_ERROR:
      spdlog::warn("grpc: {}", args->message);
      break;
    case GPR_LOG_SEVERITY_INFO:
      spdlog::debug("grpc: {}", args->message);
      break;
    default:
      spdlog::trace("grpc: {}", args->message);
      break;
  }
}

int WaitForShutdownSignal(const sigset_t& signals) {
  int signal_number = 0;
  sigwait(&signals, &signal_number);
  return signal_number;
}

}  // namespace

int RunServiceMain(int argc, char** argv, const ServiceMainSpec& spec) {
  const sigset_t signals = BlockShutdownSignals();  // before any thread starts.
  CLI::App app(spec.description, spec.program);
  Flags flags;
  AddFlags(app, spec, &flags);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return FailLine(spec.program, e.what(), 2);
  }
  absl::StatusOr<ChassisConfig> config = ResolveConfig(spec, flags);
  if (!config.ok()) return FailLine(spec.program, config.status().message(), 2);
  spdlog::set_level(spdlog::level::from_str(config->log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ [" + spec.program + "] %v");
  gpr_set_log_function(LogGrpcCore);

  absl::StatusOr<ServiceBundle> bundle = spec.build(*config);
  if (!bundle.ok()) {
    // A file the config names that is missing or malformed is a bad config too.
    const absl::StatusCode code = bundle.status().code();
    const bool config_error =
        code == absl::StatusCode::kInvalidArgument || code == absl::StatusCode::kNotFound;
    return FailLine(spec.program, bundle.status().ToString(), config_error ? 2 : 1);
  }
  std::function<void(RunningServer&)> on_started = std::move(bundle->on_started);
  if (bundle->internal_services.empty() && !config->internal_listen.empty()) {
    // One config file may serve every executable (the all-in-one's and the separate ones').
    spdlog::warn("server.internal_listen ignored: {} has no internal services of its own",
                 spec.program);
  }
  const auto warn_roles = [](const ServerOptions& options,
                             const std::vector<NamedService>& services) {
    std::vector<std::string> names;
    for (const NamedService& service : services) names.push_back(service.full_name);
    if (std::string warning = RolesWarning(options, names); !warning.empty()) {
      spdlog::warn("{}", warning);
    }
  };
  std::unique_ptr<RunningServer> internal;
  if (!bundle->internal_services.empty()) {
    ServerOptions options = config->server;
    options.listen_address = config->internal_listen;
    options.tls = config->internal_tls;
    warn_roles(options, bundle->internal_services);
    absl::StatusOr<std::unique_ptr<RunningServer>> started =
        RunningServer::Start(options, std::move(bundle->internal_services));
    if (!started.ok()) return FailLine(spec.program, started.status().message(), 1);
    internal = *std::move(started);
    if (on_started) on_started(*internal);
    if (internal->address().empty()) {
      spdlog::info("internal services in process only (server.internal_listen not set)");
    } else {
      spdlog::info("internal services on {}", internal->address());
    }
  }
  warn_roles(config->server, bundle->services);
  absl::StatusOr<std::unique_ptr<RunningServer>> server =
      RunningServer::Start(config->server, std::move(bundle->services));
  if (!server.ok()) return FailLine(spec.program, server.status().message(), 1);
  if (on_started && !internal) on_started(**server);
  spdlog::info("serving on {} (health and reflection enabled)", (*server)->address());

  const int signal_number = WaitForShutdownSignal(signals);
  spdlog::info("received {}, shutting down", signal_number == SIGINT ? "SIGINT" : "SIGTERM");
  (*server)->Shutdown();  // first: its services call the internal ones while they stop.
  if (internal) internal->Shutdown();
  spdlog::info("stopped");
  return 0;
}

}  // namespace designate::chassis
