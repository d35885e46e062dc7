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

std::optional<double> PrimitiveShape::RayEntry(const Eigen::Vector3d& p_GoO_G,
                                               const Eigen::Vector3d& u_G,
                                               double max_distance_m) const {
  if (!p_GoO_G.allFinite() || !u_G.allFinite() || SignedDistance(p_GoO_G) <= 0) {
    return std::nullopt;
  }
  // Only the part of the ray inside the bounding sphere can meet the shape.
  const double r = BoundingRadius();
  const double b = p_GoO_G.dot(u_G);
  const double discriminant = b * b - (p_GoO_G.squaredNorm() - r * r);
  if (discriminant < 0) return std::nullopt;
  const double root = std::sqrt(discriminant);
  const double end = std::min(-b + root, max_distance_m);
  constexpr double kSurfaceM = 1e-5;
  constexpr int kMaxSteps = 1000;
  double t = std::max(0.0, -b - root);
  for (int step = 0; step < kMaxSteps && t <= end; ++step) {
    const double d = SignedDistance(p_GoO_G + t * u_G);
    if (d < kSurfaceM) return t;
    t += d;  // the exact distance: no surface is nearer than d in any direction.
  }
  return std::nullopt;
}

}  // namespace designate::geometry
