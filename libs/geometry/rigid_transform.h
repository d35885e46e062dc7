#pragma once

// Rigid transforms in Drake's monogram notation: X_AB is the pose of frame B in frame A, so that
// p_AoQ_A = X_AB * p_BoQ_B and X_AC = X_AB * X_BC. Eigen::Isometry3d is the storage type; these
// helpers build, check and compare them. Units: metres and radians.

#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace designate::geometry {

/// X_PC from a URDF-style origin: translation xyz (m) and fixed-axis roll, pitch, yaw (rad),
/// R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Isometry3d MakeTransform(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

/// X from a translation and a quaternion (normalised here).
Eigen::Isometry3d MakeTransform(const Eigen::Vector3d& translation,
                                const Eigen::Quaterniond& rotation);

/// X_AC = X_AB * X_BC, computed on the rotation and translation alone (Eigen's product of two
/// Isometry3d multiplies the whole 4x4 storage through a temporary; this is about 1.6x faster,
/// which the collision checker's forward kinematics notices).
inline Eigen::Isometry3d Compose(const Eigen::Isometry3d& X_AB, const Eigen::Isometry3d& X_BC) {
  Eigen::Isometry3d X_AC;
  X_AC.linear().noalias() = X_AB.linear() * X_BC.linear();
  X_AC.translation().noalias() = X_AB.linear() * X_BC.translation();
  X_AC.translation() += X_AB.translation();
  X_AC.makeAffine();
  return X_AC;
}

/// True when every entry of the transform's matrix is finite.
bool IsFinite(const Eigen::Isometry3d& X);

/// OK, or INVALID_ARGUMENT naming `what` when any component of v is NaN or infinite.
absl::Status CheckFinite(const Eigen::Vector3d& v, absl::string_view what);

/// Angle (rad) of the rotation that takes R_a to R_b.
double RotationDistance(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace designate::geometry
