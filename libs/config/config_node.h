#pragma once

// Typed, checked reads of one YAML mapping of the gateway's configuration. Every error is
// INVALID_ARGUMENT and names the key by its path ("hardware_gateway.cameras[0].fx").

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <initializer_list>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace designate::config {

class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  bool Has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }
  ConfigNode Child(const std::string& key) const { return {node_[key], path_ + "." + key}; }

  /// OK when the node is a mapping whose keys are all in `allowed`.
  absl::Status CheckKeys(const std::vector<std::string>& allowed) const;

  absl::StatusOr<std::string> String(const std::string& key, const std::string& fallback) const;
  absl::StatusOr<double> Double(const std::string& key, double fallback) const;
  /// A finite value > 0 (or >= 0 with allow_zero).
  absl::StatusOr<double> Positive(const std::string& key, double fallback,
                                  bool allow_zero = false) const;
  /// A value in [lo, hi].
  absl::StatusOr<double> InRange(const std::string& key, double fallback, double lo,
                                 double hi) const;
  /// InRange for several keys at once: each `value` holds its fallback and receives the value
  /// read; the first key out of range stops the reads with its error.
  struct Bounded {
    const char* key;
    double* value;
    double lo, hi;
  };
  absl::Status ReadInRange(std::initializer_list<Bounded> fields) const;
  absl::StatusOr<int> Int(const std::string& key, int fallback) const;
  /// true or false (YAML's spellings of them).
  absl::StatusOr<bool> Bool(const std::string& key, bool fallback) const;
  absl::StatusOr<std::vector<double>> Doubles(const std::string& key,
                                              std::vector<double> fallback) const;
  absl::StatusOr<Eigen::Vector3d> Vector3(const std::string& key,
                                          const Eigen::Vector3d& fallback) const;
  /// xyz (m) and rpy (rad, fixed-axis roll, pitch, yaw) keys as a transform.
  absl::StatusOr<Eigen::Isometry3d> Pose(const std::string& xyz_key,
                                         const std::string& rpy_key) const;

  absl::Status Error(const std::string& key, const std::string& what) const;

 private:
  YAML::Node node_;
  std::string path_;
};

/// A transform from roll, pitch, yaw (fixed axes x, y, z) and a translation.
Eigen::Isometry3d TransformFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

}  // namespace designate::config
