#pragma once

// Drivers by name. A driver's .cc registers its factory with DESIGNATE_REGISTER_DRIVER; the
// drivers are linked as an object library so the registrations are never dropped.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "hardware_gateway/rig.h"
#include "libs/config/config_node.h"

namespace designate::hardware {

template <typename Device>
class DriverRegistry {
 public:
  using Factory = std::function<absl::StatusOr<std::unique_ptr<Device>>(
      const config::ConfigNode& config, RigContext& context)>;

  static DriverRegistry& Get() {
    static auto* registry = new DriverRegistry();
    return *registry;
  }

  bool Register(const std::string& name, Factory factory) {
    return factories_.emplace(name, std::move(factory)).second;
  }

  /// The device from driver `name`; INVALID_ARGUMENT listing the drivers when it is unknown.
  /// Factories name bad keys by the config node's path.
  absl::StatusOr<std::unique_ptr<Device>> Create(const std::string& kind, const std::string& name,
                                                 const config::ConfigNode& config,
                                                 RigContext& context) const {
    const auto it = factories_.find(name);
    if (it == factories_.end()) {
      std::vector<std::string> names;
      for (const auto& [known, factory] : factories_) names.push_back(known);
      return config.Error("driver",
                          absl::StrCat("unknown ", kind, " driver '", name,
                                       "' (available: ", absl::StrJoin(names, ", "), ")"));
    }
    return it->second(config, context);
  }

 private:
  std::map<std::string, Factory> factories_;
};

#define DESIGNATE_DRIVER_CONCAT_INNER(a, b) a##b
#define DESIGNATE_DRIVER_CONCAT(a, b) DESIGNATE_DRIVER_CONCAT_INNER(a, b)
/// DESIGNATE_REGISTER_DRIVER(Camera, "sim", factory) at namespace scope in the driver's .cc.
#define DESIGNATE_REGISTER_DRIVER(Device, name, factory)                                    \
  [[maybe_unused]] static const bool DESIGNATE_DRIVER_CONCAT(designate_driver_, __LINE__) = \
      ::designate::hardware::DriverRegistry<::designate::hardware::Device>::Get().Register( \
          name, factory)

}  // namespace designate::hardware
