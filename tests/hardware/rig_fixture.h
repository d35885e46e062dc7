#pragma once

// Builds rigs from YAML text for tests: the built-in sim rig with the given keys replaced.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "hardware_gateway/rig.h"

namespace designate::hardware::testing {

/// The built-in rig, instant (time_scale 0), with `yaml` (a hardware_gateway section) laid over.
inline std::unique_ptr<Rig> MakeRig(const std::string& yaml = "",
                                    const std::string& base_dir = "") {
  YAML::Node section = yaml.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Load(yaml);
  if (!section["time_scale"]) section["time_scale"] = 0.0;
  absl::StatusOr<std::unique_ptr<Rig>> rig = BuildRig(section, base_dir);
  EXPECT_TRUE(rig.ok()) << rig.status();
  return rig.ok() ? *std::move(rig) : nullptr;
}

inline absl::Status RigError(const std::string& yaml, const std::string& base_dir = "") {
  absl::StatusOr<std::unique_ptr<Rig>> rig = BuildRig(YAML::Load(yaml), base_dir);
  return rig.status();
}

}  // namespace designate::hardware::testing
