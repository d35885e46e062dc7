#include "client/fleet.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "proto/wire/limits.h"

namespace designate::client {
namespace {

constexpr size_t kMaxRobots = 256;

absl::StatusOr<std::string> Text(const YAML::Node& entry, const std::string& field,
                                 const std::string& where, bool required) {
  const YAML::Node value = entry[field];
  if (!value || value.IsNull()) {
    if (!required) return std::string();
    return absl::InvalidArgumentError(absl::StrCat(where, " has no '", field, "'"));
  }
  if (!value.IsScalar())
    return absl::InvalidArgumentError(absl::StrCat(where, ": '", field, "' is not text"));
  const std::string text = value.as<std::string>();
  if (absl::Status s =
          wire::CheckText(text, absl::StrCat(where, " ", field), wire::kMaxIdBytes * 4);
      !s.ok()) {
    return s;
  }
  if (required && text.empty())
    return absl::InvalidArgumentError(absl::StrCat(where, ": '", field, "' is empty"));
  return text;
}

/// INVALID_ARGUMENT naming the first key of `map` that is not `allowed` (a misspelt "cert" must
/// not leave a robot quietly without TLS).
absl::Status OnlyKeys(const YAML::Node& map, const std::vector<std::string>& allowed,
                      const std::string& where) {
  for (const auto& entry : map) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "(not text)";
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": unknown key '", key, "' (expected: ", absl::StrJoin(allowed, ", "), ")"));
    }
  }
  return absl::OkStatus();
}

std::string Resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / path).string();
}

absl::StatusOr<FleetRobot> RobotOf(const YAML::Node& entry, size_t index,
                                   const std::string& base_dir) {
  const std::string where = absl::StrCat("fleet entry ", index + 1);
  if (!entry.IsMap()) return absl::InvalidArgumentError(absl::StrCat(where, " is not a map"));
  if (absl::Status s =
          OnlyKeys(entry, {"name", "orchestrator", "ca", "cert", "key", "tls_name"}, where);
      !s.ok()) {
    return s;
  }
  absl::StatusOr<std::string> name = Text(entry, "name", where, true);
  if (!name.ok()) return name.status();
  const std::string named = absl::StrCat(where, " ('", *name, "')");
  absl::StatusOr<std::string> address = Text(entry, "orchestrator", named, true);
  if (!address.ok()) return address.status();
  FleetRobot robot{.name = *name, .channel = {.server = *address}};
  for (auto [field, out] : {std::pair{"ca", &robot.channel.ca},
                            {"cert", &robot.channel.cert},
                            {"key", &robot.channel.key}}) {
    absl::StatusOr<std::string> path = Text(entry, field, named, false);
    if (!path.ok()) return path.status();
    *out = Resolve(*path, base_dir);
  }
  const int given =
      !robot.channel.ca.empty() + !robot.channel.cert.empty() + !robot.channel.key.empty();
  if (given != 0 && given != 3) {
    return absl::InvalidArgumentError(
        absl::StrCat(named, ": TLS needs all of ca, cert and key (or none), got ", given));
  }
  absl::StatusOr<std::string> tls_name = Text(entry, "tls_name", named, false);
  if (!tls_name.ok()) return tls_name.status();
  if (given == 3) robot.channel.server_name = tls_name->empty() ? *name : *tls_name;
  return robot;
}

}  // namespace

absl::StatusOr<std::vector<FleetRobot>> ParseFleet(const std::string& yaml_text,
                                                   const std::string& base_dir) {
  YAML::Node document;
  try {
    document = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("the fleet file is not YAML: ", e.what()));
  }
  if (document.IsMap()) {
    if (absl::Status s = OnlyKeys(document, {"robots"}, "the fleet file"); !s.ok()) return s;
  }
  const YAML::Node robots = document.IsMap() ? document["robots"] : YAML::Node();
  if (!robots || !robots.IsSequence() || robots.size() == 0)
    return absl::InvalidArgumentError(
        "the fleet file needs a 'robots' list with one robot or more");
  if (robots.size() > kMaxRobots) {
    return absl::InvalidArgumentError(
        absl::StrCat("the fleet lists ", robots.size(), " robots, over the limit of ", kMaxRobots));
  }
  std::vector<FleetRobot> fleet;
  std::map<std::string, size_t> seen;  // name -> entry number.
  for (size_t i = 0; i < robots.size(); ++i) {
    absl::StatusOr<FleetRobot> robot = RobotOf(robots[i], i, base_dir);
    if (!robot.ok()) return robot.status();
    if (auto [it, fresh] = seen.emplace(robot->name, i + 1); !fresh) {
      return absl::InvalidArgumentError(absl::StrCat("the fleet names robot '", robot->name,
                                                     "' twice (entries ", it->second, " and ",
                                                     i + 1, ")"));
    }
    fleet.push_back(*std::move(robot));
  }
  return fleet;
}

absl::StatusOr<std::vector<FleetRobot>> LoadFleet(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read the fleet file '", path, "'"));
  std::stringstream text;
  text << in.rdbuf();
  return ParseFleet(text.str(), std::filesystem::path(path).parent_path().string());
}

absl::StatusOr<FleetRobot> FindRobot(const std::vector<FleetRobot>& fleet,
                                     const std::string& name) {
  std::vector<std::string> names;
  for (const FleetRobot& robot : fleet) {
    if (robot.name == name) return robot;
    names.push_back(robot.name);
  }
  return absl::NotFoundError(absl::StrCat("the fleet has no robot '", name,
                                          "' (it has: ", absl::StrJoin(names, ", "), ")"));
}

}  // namespace designate::client
