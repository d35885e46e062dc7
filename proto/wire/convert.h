#pragma once

// designate.v1 geometry messages to and from Eigen, with the checks every service applies to what a
// client sends: NaN or infinite values, coordinates beyond kMaxCoordinate (whose norms and products
// would overflow or lose all precision), and quaternions far from unit length, are INVALID_ARGUMENT
// naming the field.

#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "designate/v1/common.pb.h"
#include "libs/geometry/sensor_view.h"

namespace designate::wire {

/// The largest coordinate a Point or Vector3 may carry, m (or the vector's unit): a thousand
/// kilometres, far beyond any robot's reach, far below where squares overflow.
inline constexpr double kMaxCoordinate = 1e6;

absl::StatusOr<Eigen::Vector3d> FromProto(const v1::Point& point, absl::string_view field);
absl::StatusOr<Eigen::Vector3d> FromProto(const v1::Vector3& vector, absl::string_view field);
/// An all-zero quaternion (an unset field) is the identity; otherwise its norm must be within
/// 1e-3 of 1, and it is normalised.
absl::StatusOr<Eigen::Quaterniond> FromProto(const v1::Quaternion& quaternion,
                                             absl::string_view field);
absl::StatusOr<Eigen::Isometry3d> FromProto(const v1::Pose& pose, absl::string_view field);
absl::StatusOr<Eigen::Isometry3d> FromProto(const v1::Transform& transform,
                                            absl::string_view field);

void ToProto(const Eigen::Vector3d& p, v1::Point* out);
void ToProto(const Eigen::Isometry3d& X, v1::Pose* out);
void ToProto(const Eigen::Vector3d& v, v1::Vector3* out);
void ToProto(const Eigen::Isometry3d& X, v1::Transform* out);

/// INVALID_ARGUMENT naming `field` when the view is not geometry::FieldOfView::Valid().
absl::StatusOr<geometry::FieldOfView> FromProto(const v1::FieldOfView& view,
                                                absl::string_view field);
void ToProto(const geometry::FieldOfView& view, v1::FieldOfView* out);

/// OK when every point of `trajectory` has one position per joint name, velocities and
/// accelerations empty or one per joint, and every value finite; INVALID_ARGUMENT naming the
/// point and the field otherwise ("trajectory.points[3].velocities[0] is not finite (nan)").
/// Times and joint names are the callers' to check (they know the arm).
absl::Status CheckTrajectoryValues(const v1::JointTrajectory& trajectory);

}  // namespace designate::wire
