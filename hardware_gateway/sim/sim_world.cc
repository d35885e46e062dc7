#include "hardware_gateway/sim/sim_world.h"

namespace designate::hardware {
namespace {

using robot_model::CollisionShape;
using robot_model::Link;
using robot_model::RobotModel;

constexpr Rgb kRobotColors[] = {{84, 92, 60}, {60, 62, 58}};

// A capsule standing in for a mesh: from the link origin to its farthest child joint origin.
std::optional<Shape> MeshCapsule(const RobotModel& model, const Link& link, double radius) {
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  for (int joint : link.child_joints) {
    const Eigen::Vector3d p = model.joint(joint).X_PJ.translation();
    if (p.norm() > end.norm()) end = p;
  }
  Shape shape;
  shape.kind = Shape::Kind::kCapsule;
  shape.radius = radius;
  shape.length = end.norm();
  if (shape.length < 1e-6) {
    shape.kind = Shape::Kind::kSphere;
    return shape;
  }
  const Eigen::Vector3d axis = end / shape.length;
  shape.X_WS.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  shape.X_WS.translation() = end / 2;
  return shape;
}

std::optional<Shape> FromCollision(const RobotModel& model, const Link& link,
                                   const CollisionShape& c, double mesh_radius) {
  Shape shape;
  shape.X_WS = c.X_LG;
  switch (c.kind) {
    case CollisionShape::Kind::kBox:
      shape.kind = Shape::Kind::kBox;
      shape.size = c.box_size;
      break;
    case CollisionShape::Kind::kCylinder:
      shape.kind = Shape::Kind::kCylinder;
      shape.radius = c.radius;
      shape.length = c.length;
      break;
    case CollisionShape::Kind::kSphere:
      shape.kind = Shape::Kind::kSphere;
      shape.radius = c.radius;
      break;
    case CollisionShape::Kind::kMesh:
      return MeshCapsule(model, link, mesh_radius);
  }
  return shape;
}

}  // namespace

SimWorld::SimWorld(Scene scene, const RobotModel* model, const JointStateStore* joints,
                   double mesh_capsule_radius_m)
    : scene_(std::move(scene)), model_(model), joints_(joints) {
  for (int l = 0; l < static_cast<int>(model->links().size()); ++l) {
    const Link& link = model->link(l);
    for (const CollisionShape& collision : link.collisions) {
      std::optional<Shape> shape = FromCollision(*model, link, collision, mesh_capsule_radius_m);
      if (!shape) continue;
      shape->link = l;
      shape->name = link.name;
      shape->color = kRobotColors[l % 2];
      robot_shapes_L_.push_back(*shape);
    }
  }
}

ShapeSet SimWorld::At(const Eigen::VectorXd& q) const {
  std::vector<Shape> shapes = scene_.objects;
  const std::vector<Eigen::Isometry3d> X_WL = model_->CalcLinkPoses(q);
  for (Shape shape : robot_shapes_L_) {
    shape.X_WS = X_WL[shape.link] * shape.X_WS;
    shapes.push_back(shape);
  }
  return ShapeSet(scene_.ground, std::move(shapes));
}

}  // namespace designate::hardware
