#include "libs/config/config_node.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace designate::config {

absl::Status ConfigNode::Error(const std::string& key, const std::string& what) const {
  const std::string where =
      path_.empty() ? key : (key.empty() ? path_ : absl::StrCat(path_, ".", key));
  return absl::InvalidArgumentError(where.empty() ? what : absl::StrCat(where, ": ", what));
}

absl::Status ConfigNode::CheckKeys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) return Error("", "must be a mapping");
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      return Error("", absl::StrCat("unknown key '", key,
                                    "' (expected: ", absl::StrJoin(allowed, ", "), ")"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> ConfigNode::String(const std::string& key,
                                               const std::string& fallback) const {
  if (!Has(key)) return fallback;
  if (!node_[key].IsScalar()) return Error(key, "must be a string");
  return node_[key].as<std::string>();
}

absl::StatusOr<double> ConfigNode::Double(const std::string& key, double fallback) const {
  if (!Has(key)) return fallback;
  double value = 0.0;
  if (!node_[key].IsScalar() || !YAML::convert<double>::decode(node_[key], value)) {
    return Error(key,
                 absl::StrCat("must be a number, got '",
                              node_[key].IsScalar() ? node_[key].Scalar() : "a list or map", "'"));
  }
  if (!std::isfinite(value)) return Error(key, "must be finite");
  return value;
}

absl::StatusOr<double> ConfigNode::Positive(const std::string& key, double fallback,
                                            bool allow_zero) const {
  absl::StatusOr<double> value = Double(key, fallback);
  if (!value.ok()) return value;
  if (*value < 0 || (*value == 0 && !allow_zero)) {
    return Error(key, absl::StrCat("must be ", allow_zero ? ">= 0" : "> 0", ", got ", *value));
  }
  return value;
}

absl::StatusOr<double> ConfigNode::InRange(const std::string& key, double fallback, double lo,
                                           double hi) const {
  absl::StatusOr<double> value = Double(key, fallback);
  if (!value.ok()) return value;
  if (*value < lo || *value > hi)
    return Error(key, absl::StrCat("must be in [", lo, ", ", hi, "], got ", *value));
  return value;
}

absl::Status ConfigNode::ReadInRange(std::initializer_list<Bounded> fields) const {
  for (const Bounded& f : fields) {
    absl::StatusOr<double> v = InRange(f.key, *f.value, f.lo, f.hi);
    if (!v.ok()) return v.status();
    *f.value = *v;
  }
  return absl::OkStatus();
}

absl::StatusOr<int> ConfigNode::Int(const std::string& key, int fallback) const {
  if (!Has(key)) return fallback;
  int value = 0;
  if (!node_[key].IsScalar() || !YAML::convert<int>::decode(node_[key], value)) {
    return Error(key, "must be an integer");
  }
  return value;
}

absl::StatusOr<bool> ConfigNode::Bool(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  bool value = false;
  if (!node_[key].IsScalar() || !YAML::convert<bool>::decode(node_[key], value)) {
    return Error(key, "must be true or false");
  }
  return value;
}

absl::StatusOr<std::vector<double>> ConfigNode::Doubles(const std::string& key,
                                                        std::vector<double> fallback) const {
  if (!Has(key)) return fallback;
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) return Error(key, "must be a list of numbers");
  std::vector<double> values;
  for (size_t i = 0; i < list.size(); ++i) {
    double value = 0.0;
    if (!list[i].IsScalar() || !YAML::convert<double>::decode(list[i], value) ||
        !std::isfinite(value)) {
      return Error(absl::StrCat(key, "[", i, "]"), "must be a finite number");
    }
    values.push_back(value);
  }
  return values;
}

absl::StatusOr<Eigen::Vector3d> ConfigNode::Vector3(const std::string& key,
                                                    const Eigen::Vector3d& fallback) const {
  if (!Has(key)) return fallback;
  absl::StatusOr<std::vector<double>> values = Doubles(key, {});
  if (!values.ok()) return values.status();
  if (values->size() != 3)
    return Error(key, absl::StrCat("must have 3 numbers, got ", values->size()));
  return Eigen::Vector3d((*values)[0], (*values)[1], (*values)[2]);
}

absl::StatusOr<Eigen::Isometry3d> ConfigNode::Pose(const std::string& xyz_key,
                                                   const std::string& rpy_key) const {
  absl::StatusOr<Eigen::Vector3d> xyz = Vector3(xyz_key, Eigen::Vector3d::Zero());
  if (!xyz.ok()) return xyz.status();
  absl::StatusOr<Eigen::Vector3d> rpy = Vector3(rpy_key, Eigen::Vector3d::Zero());
  if (!rpy.ok()) return rpy.status();
  return TransformFromXyzRpy(*xyz, *rpy);
}

Eigen::Isometry3d TransformFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = xyz;
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

}  // namespace designate::config
