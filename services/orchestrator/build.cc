// The orchestrator's configuration (the `orchestrator` section) and the service built from it.

#include <cstdlib>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "libs/config/config_node.h"
#include "services/orchestrator/orchestrator_service.h"

namespace designate::orchestrator_service {

std::string DefaultStateDir() {
  const auto env = [](const char* name) -> std::string {
    const char* value = std::getenv(name);
    return value != nullptr ? value : "";
  };
  if (std::string dir = env("DESIGNATE_STATE_DIR"); !dir.empty()) return dir;
  if (std::string xdg = env("XDG_STATE_HOME"); !xdg.empty()) return xdg + "/designate";
  if (std::string home = env("HOME"); !home.empty()) return home + "/.local/state/designate";
  return "/var/lib/designate";
}

namespace {

// orchestrator.approach: where a mobile base may stand (libs/orchestration/approach.h).
absl::Status ReadApproach(const config::ConfigNode& node, orchestration::ApproachOptions* options) {
  if (!node.node() || node.node().IsNull()) return absl::OkStatus();
  if (absl::Status s = node.CheckKeys({"ground_clearance_m", "robot_height_m", "margin_m",
                                       "near_field_m", "blind_zone_m", "cell_m", "max_bearing_rad",
                                       "max_ik_checks", "max_looks"});
      !s.ok()) {
    return s;
  }
  double checks = options->max_ik_checks, looks = options->max_looks;
  if (absl::Status s = node.ReadInRange({
          {"ground_clearance_m", &options->ground_clearance_m, 0, 1},
          {"robot_height_m", &options->robot_height_m, 0.01, 20},
          {"margin_m", &options->margin_m, 0, 2},
          {"near_field_m", &options->near_field_m, 0, 5},
          {"blind_zone_m", &options->blind_zone_m, 0, 5},
          {"cell_m", &options->cell_m, 0.01, 1},
          {"max_bearing_rad", &options->max_bearing_rad, 0, M_PI},
          {"max_ik_checks", &checks, 1, 10000},
          {"max_looks", &looks, 0, 10},
      });
      !s.ok()) {
    return s;
  }
  options->max_ik_checks = static_cast<int>(checks);
  options->max_looks = static_cast<int>(looks);
  return absl::OkStatus();
}

absl::Status ReadSettings(const config::ConfigNode& node, OrchestratorSettings* settings) {
  orchestration::DesignationOptions& pipeline = settings->pipeline;
  if (absl::Status s = node.CheckKeys({"audit_db", "reuse_age_s", "standoff_m", "call_timeout_s",
                                       "scan_timeout_s", "plan_time_s", "allowed_zone_extra_m",
                                       "max_solutions_tried", "min_confidence", "max_incidence_deg",
                                       "max_passed_m", "stream_wait_s", "stop_at_corners",
                                       "self_click_padding_m", "approach"});
      !s.ok()) {
    return s;
  }
  if (absl::Status s = ReadApproach(node.Child("approach"), &pipeline.approach); !s.ok()) return s;
  absl::StatusOr<std::string> db = node.String("audit_db", settings->audit_db);
  if (!db.ok()) return db.status();
  settings->audit_db = *db;
  struct Number {
    const char* key;
    double* value;
    bool allow_zero;
  };
  for (const Number& n : {Number{"reuse_age_s", &pipeline.reuse_age_s, true},
                          Number{"standoff_m", &pipeline.standoff_m, true},
                          Number{"call_timeout_s", &settings->call_timeout_s, false},
                          Number{"scan_timeout_s", &settings->scan_timeout_s, false},
                          Number{"plan_time_s", &pipeline.plan_time_s, false},
                          Number{"allowed_zone_extra_m", &pipeline.allowed_zone_extra_m, true},
                          Number{"max_passed_m", &pipeline.max_passed_m, true},
                          Number{"stream_wait_s", &pipeline.stream_wait_s, false},
                          Number{"self_click_padding_m", &pipeline.self_click_padding_m, true}}) {
    absl::StatusOr<double> v = node.Positive(n.key, *n.value, n.allow_zero);
    if (!v.ok()) return v.status();
    *n.value = *v;
  }
  absl::StatusOr<bool> stop = node.Bool("stop_at_corners", pipeline.stop_at_corners);
  if (!stop.ok()) return stop.status();
  pipeline.stop_at_corners = *stop;
  absl::StatusOr<double> tries =
      node.Positive("max_solutions_tried", pipeline.max_solutions_tried, false);
  if (!tries.ok()) return tries.status();
  pipeline.max_solutions_tried = static_cast<int>(*tries);
  absl::StatusOr<double> confidence = node.InRange("min_confidence", pipeline.min_confidence, 0, 1);
  if (!confidence.ok()) return confidence.status();
  pipeline.min_confidence = *confidence;
  absl::StatusOr<double> incidence =
      node.InRange("max_incidence_deg", pipeline.max_incidence_deg, 0, 90);
  if (!incidence.ok()) return incidence.status();
  pipeline.max_incidence_deg = *incidence;
  return pipeline.Validate();
}

// The audit database's path: the config's (relative to the config file), else the state
// directory's.
absl::StatusOr<std::string> AuditPath(const std::string& configured, const std::string& base_dir) {
  if (configured == ":memory:") return configured;
  if (configured.empty()) {
    const std::filesystem::path dir = DefaultStateDir();
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) {
      return absl::UnavailableError(
          absl::StrCat("the state directory '", dir.string(), "' cannot be made: ", error.message(),
                       " (set DESIGNATE_STATE_DIR or orchestrator.audit_db)"));
    }
    return (dir / "designations.db").string();
  }
  if (!base_dir.empty() && !std::filesystem::path(configured).is_absolute()) {
    return (std::filesystem::path(base_dir) / configured).string();
  }
  return configured;
}

}  // namespace

absl::StatusOr<chassis::NamedService> BuildOrchestratorService(const YAML::Node& document,
                                                               const std::string& base_dir,
                                                               const chassis::PeerChannels* peers) {
  OrchestratorSettings settings;
  try {
    const config::ConfigNode node(
        document.IsMap() && document["orchestrator"] ? document["orchestrator"] : YAML::Node(),
        "orchestrator");
    if (node.node() && !node.node().IsNull()) {
      if (absl::Status s = ReadSettings(node, &settings); !s.ok()) return s;
    }
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("section 'orchestrator': ", e.what()));
  }
  absl::StatusOr<std::string> path = AuditPath(settings.audit_db, base_dir);
  if (!path.ok()) return path.status();
  absl::StatusOr<std::unique_ptr<AuditLog>> audit = AuditLog::Open(*path);
  if (!audit.ok()) return audit.status();
  spdlog::info("orchestrator: audit log at {}", *path);
  auto service = std::make_unique<OrchestratorService>(peers, settings, *std::move(audit));
  OrchestratorService* raw = service.get();
  return chassis::NamedService{v1::Orchestrator::service_full_name(), std::move(service),
                               [raw] { raw->StopBackgroundWork(); }};
}

}  // namespace designate::orchestrator_service
