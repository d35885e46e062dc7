#pragma once

// A link's URDF collision shape as the checks use it: grown by a padding on every side, a mesh
// (never loaded: files are often missing) standing in as a capsule from the link origin to its
// farthest child joint origin (a sphere on a link without children). Collision checking
// (kinematics) and the self-filter (perception) both build their geometry here, so the robot they
// keep clear of and the robot they cut out of a scan are one shape.

#include <Eigen/Geometry>

#include "libs/geometry/primitive_shape.h"
#include "libs/robot_model/robot_model.h"

namespace designate::robot_model {

struct PaddedShape {
  geometry::PrimitiveShape shape;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // the shape's frame in its link's.
};

/// `shape` is one of `link`'s collisions. Lengths in metres, padding >= 0, radius > 0.
PaddedShape PadShape(const RobotModel& model, const Link& link, const CollisionShape& shape,
                     double padding_m, double mesh_capsule_radius_m);

}  // namespace designate::robot_model
