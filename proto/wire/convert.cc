#include "proto/wire/convert.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "libs/geometry/rigid_transform.h"

namespace designate::wire {
namespace {

absl::StatusOr<Eigen::Vector3d> Checked(const Eigen::Vector3d& v, absl::string_view field) {
  if (absl::Status s = geometry::CheckFinite(v, field); !s.ok()) return s;
  if (v.cwiseAbs().maxCoeff() > kMaxCoordinate) {
    return absl::InvalidArgumentError(absl::StrCat(field, " (", v.x(), ", ", v.y(), ", ", v.z(),
                                                   ") is beyond +-", kMaxCoordinate));
  }
  return v;
}

/// A response always carries a unit quaternion, even for a rotation accumulated with rounding.
Eigen::Quaterniond UnitQuaternion(const Eigen::Isometry3d& X) {
  return Eigen::Quaterniond(X.linear()).normalized();
}

}  // namespace

absl::StatusOr<Eigen::Vector3d> FromProto(const v1::Point& point, absl::string_view field) {
  return Checked(Eigen::Vector3d(point.x(), point.y(), point.z()), field);
}

absl::StatusOr<Eigen::Vector3d> FromProto(const v1::Vector3& vector, absl::string_view field) {
  return Checked(Eigen::Vector3d(vector.x(), vector.y(), vector.z()), field);
}

absl::StatusOr<Eigen::Quaterniond> FromProto(const v1::Quaternion& q, absl::string_view field) {
  const Eigen::Quaterniond quaternion(q.w(), q.x(), q.y(), q.z());
  if (!quaternion.coeffs().allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat(field, " is not finite"));
  }
  const double norm = quaternion.norm();
  if (norm == 0.0) return Eigen::Quaterniond::Identity();
  if (std::abs(norm - 1.0) > 1e-3) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " is not a unit quaternion (norm ", norm, ")"));
  }
  return quaternion.normalized();
}

absl::StatusOr<Eigen::Isometry3d> FromProto(const v1::Pose& pose, absl::string_view field) {
  absl::StatusOr<Eigen::Vector3d> p = FromProto(pose.position(), absl::StrCat(field, ".position"));
  if (!p.ok()) return p.status();
  absl::StatusOr<Eigen::Quaterniond> q =
      FromProto(pose.orientation(), absl::StrCat(field, ".orientation"));
  if (!q.ok()) return q.status();
  return geometry::MakeTransform(*p, *q);
}

absl::StatusOr<Eigen::Isometry3d> FromProto(const v1::Transform& transform,
                                            absl::string_view field) {
  absl::StatusOr<Eigen::Vector3d> p =
      FromProto(transform.translation(), absl::StrCat(field, ".translation"));
  if (!p.ok()) return p.status();
  absl::StatusOr<Eigen::Quaterniond> q =
      FromProto(transform.rotation(), absl::StrCat(field, ".rotation"));
  if (!q.ok()) return q.status();
  return geometry::MakeTransform(*p, *q);
}

void ToProto(const Eigen::Vector3d& p, v1::Point* out) {
  out->set_x(p.x());
  out->set_y(p.y());
  out->set_z(p.z());
}

void ToProto(const Eigen::Isometry3d& X, v1::Pose* out) {
  ToProto(Eigen::Vector3d(X.translation()), out->mutable_position());
  const Eigen::Quaterniond q = UnitQuaternion(X);
  out->mutable_orientation()->set_x(q.x());
  out->mutable_orientation()->set_y(q.y());
  out->mutable_orientation()->set_z(q.z());
  out->mutable_orientation()->set_w(q.w());
}

void ToProto(const Eigen::Vector3d& v, v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

void ToProto(const Eigen::Isometry3d& X, v1::Transform* out) {
  ToProto(Eigen::Vector3d(X.translation()), out->mutable_translation());
  const Eigen::Quaterniond q = UnitQuaternion(X);
  out->mutable_rotation()->set_x(q.x());
  out->mutable_rotation()->set_y(q.y());
  out->mutable_rotation()->set_z(q.z());
  out->mutable_rotation()->set_w(q.w());
}

absl::StatusOr<geometry::FieldOfView> FromProto(const v1::FieldOfView& view,
                                                absl::string_view field) {
  if (!v1::FieldOfView::Axes_IsValid(view.axes())) {
    return absl::InvalidArgumentError(absl::StrCat(
        field, " axes ", view.axes(), " is not an axes convention designate.v1 defines"));
  }
  const geometry::FieldOfView out{.axes = view.axes() == v1::FieldOfView::FORWARD_X
                                              ? geometry::FieldOfView::Axes::kForwardX
                                              : geometry::FieldOfView::Axes::kOptical,
                                  .horizontal_min_rad = view.horizontal_min_rad(),
                                  .horizontal_max_rad = view.horizontal_max_rad(),
                                  .vertical_min_rad = view.vertical_min_rad(),
                                  .vertical_max_rad = view.vertical_max_rad(),
                                  .min_range_m = view.min_range_m(),
                                  .max_range_m = view.max_range_m()};
  if (!out.Valid()) {
    return absl::InvalidArgumentError(
        absl::StrCat(field,
                     " is not a valid field of view (ordered finite angles within (-pi, pi] and "
                     "[-pi/2, pi/2], 0 <= min_range_m < max_range_m): ",
                     out.Describe()));
  }
  return out;
}

void ToProto(const geometry::FieldOfView& view, v1::FieldOfView* out) {
  out->set_axes(view.axes == geometry::FieldOfView::Axes::kForwardX ? v1::FieldOfView::FORWARD_X
                                                                    : v1::FieldOfView::OPTICAL);
  out->set_horizontal_min_rad(view.horizontal_min_rad);
  out->set_horizontal_max_rad(view.horizontal_max_rad);
  out->set_vertical_min_rad(view.vertical_min_rad);
  out->set_vertical_max_rad(view.vertical_max_rad);
  out->set_min_range_m(view.min_range_m);
  out->set_max_range_m(view.max_range_m);
}

absl::Status CheckTrajectoryValues(const v1::JointTrajectory& trajectory) {
  const int n = trajectory.joint_names_size();
  using Values = google::protobuf::RepeatedField<double>;
  for (int p = 0; p < trajectory.points_size(); ++p) {
    const v1::JointTrajectoryPoint& point = trajectory.points(p);
    if (point.positions_size() != n) {
      return absl::InvalidArgumentError(absl::StrCat("trajectory.points[", p, "] has ",
                                                     point.positions_size(), " positions for ", n,
                                                     " joint names"));
    }
    for (const auto& [field, values] :
         {std::pair<const char*, const Values*>{"positions", &point.positions()},
          std::pair<const char*, const Values*>{"velocities", &point.velocities()},
          std::pair<const char*, const Values*>{"accelerations", &point.accelerations()}}) {
      if (!values->empty() && values->size() != n) {
        return absl::InvalidArgumentError(absl::StrCat("trajectory.points[", p, "] has ",
                                                       values->size(), " ", field, " for ", n,
                                                       " joint names (give none or one each)"));
      }
      for (int j = 0; j < values->size(); ++j) {
        if (!std::isfinite(values->Get(j))) {
          return absl::InvalidArgumentError(absl::StrCat("trajectory.points[", p, "].", field, "[",
                                                         j, "] is not finite (", values->Get(j),
                                                         ")"));
        }
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace designate::wire
