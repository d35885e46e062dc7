#include "libs/geometry/rigid_transform.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace designate::geometry {

Eigen::Isometry3d MakeTransform(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

Eigen::Isometry3d MakeTransform(const Eigen::Vector3d& translation,
                                const Eigen::Quaterniond& rotation) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation.normalized().toRotationMatrix();
  X.translation() = translation;
  return X;
}

bool IsFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

absl::Status CheckFinite(const Eigen::Vector3d& v, absl::string_view what) {
  if (v.allFinite()) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(what, " is not finite: (", v.x(), ", ", v.y(), ", ", v.z(), ")"));
}

double RotationDistance(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const double cos_angle = ((R_a.transpose() * R_b).trace() - 1.0) / 2.0;
  return std::acos(std::clamp(cos_angle, -1.0, 1.0));
}

}  // namespace designate::geometry
