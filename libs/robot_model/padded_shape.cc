#include "libs/robot_model/padded_shape.h"

namespace designate::robot_model {
namespace {

using geometry::PrimitiveShape;

/// The capsule that stands in for a mesh: link origin to its farthest child joint origin.
PaddedShape MeshCapsule(const RobotModel& model, const Link& link, double radius) {
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  for (int j : link.child_joints) {
    const Eigen::Vector3d p = model.joint(j).X_PJ.translation();
    if (p.norm() > end.norm()) end = p;
  }
  if (end.norm() < 1e-6) return {PrimitiveShape::Sphere(radius), Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  X_LG.translation() = 0.5 * end;
  X_LG.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), end).toRotationMatrix();
  return {PrimitiveShape::Capsule(radius, end.norm()), X_LG};
}

}  // namespace

PaddedShape PadShape(const RobotModel& model, const Link& link, const CollisionShape& shape,
                     double padding_m, double mesh_capsule_radius_m) {
  const double pad = padding_m;
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return {PrimitiveShape::Box(shape.box_size.array() + 2 * pad), shape.X_LG};
    case CollisionShape::Kind::kCylinder:
      return {PrimitiveShape::Cylinder(shape.radius + pad, shape.length + 2 * pad), shape.X_LG};
    case CollisionShape::Kind::kSphere:
      return {PrimitiveShape::Sphere(shape.radius + pad), shape.X_LG};
    case CollisionShape::Kind::kMesh:
      break;
  }
  return MeshCapsule(model, link, mesh_capsule_radius_m + pad);
}

}  // namespace designate::robot_model
