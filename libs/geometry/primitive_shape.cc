#include "libs/geometry/primitive_shape.h"

#include <algorithm>
#include <cmath>

namespace designate::geometry {
namespace {

/// Signed distance to a box of half size h centred at the origin (any number of dimensions).
template <typename Vector>
double BoxDistance(const Vector& p, const Vector& h) {
  const Vector q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

/// A shape with a radius about an axis of `length` (a cylinder's, or a capsule's between its caps).
PrimitiveShape Axial(PrimitiveShape::Kind kind, double radius, double length) {
  PrimitiveShape shape;
  shape.kind = kind;
  shape.radius = radius;
  shape.half_length = 0.5 * length;
  return shape;
}

}  // namespace

PrimitiveShape PrimitiveShape::Box(const Eigen::Vector3d& size) {
  PrimitiveShape shape;
  shape.kind = Kind::kBox;
  shape.half_size = 0.5 * size;
  return shape;
}

PrimitiveShape PrimitiveShape::Cylinder(double radius, double length) {
  return Axial(Kind::kCylinder, radius, length);
}

PrimitiveShape PrimitiveShape::Sphere(double radius) {
  PrimitiveShape shape;
  shape.kind = Kind::kSphere;
  shape.radius = radius;
  return shape;
}

PrimitiveShape PrimitiveShape::Capsule(double radius, double length) {
  return Axial(Kind::kCapsule, radius, length);
}

double PrimitiveShape::SignedDistance(const Eigen::Vector3d& p) const {
  switch (kind) {
    case Kind::kBox:
      return BoxDistance(p, half_size);
    case Kind::kCylinder:
      return BoxDistance(Eigen::Vector2d(std::sqrt(p.x() * p.x() + p.y() * p.y()), p.z()),
                         Eigen::Vector2d(radius, half_length));
    case Kind::kSphere:
      return p.norm() - radius;
    case Kind::kCapsule: {
      const double z = std::clamp(p.z(), -half_length, half_length);
      return (p - Eigen::Vector3d(0, 0, z)).norm() - radius;
    }
  }
  return 0.0;
}

double PrimitiveShape::BoundingRadius() const {
  switch (kind) {
    case Kind::kBox:
      return half_size.norm();
    case Kind::kCylinder:
      return std::hypot(radius, half_length);
    case Kind::kSphere:
      return radius;
    case Kind::kCapsule:
      return half_length + radius;
  }
  return 0.0;
}

}  // namespace designate::geometry
