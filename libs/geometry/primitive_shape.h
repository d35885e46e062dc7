#pragma once

// The four shapes collision checking and the self-filter build from a URDF (box, cylinder, sphere,
// capsule; a mesh becomes a capsule: robot_model/padded_shape.h), with what fast checks need: the
// signed distance from a point to the shape, the radius of the sphere about its centre that
// holds it, and where a ray first enters it.
//
// Frame G is the shape's own: centred on its origin, a cylinder's and a capsule's axis along z (as
// FCL's shapes are). Lengths in metres. The distances are exact (a cylinder's is its rectangle's
// in the plane through the axis and the point).

#include <Eigen/Core>
#include <optional>

namespace designate::geometry {

struct PrimitiveShape {
  enum class Kind { kBox, kCylinder, kSphere, kCapsule };
  Kind kind = Kind::kSphere;
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  // kBox.
  double radius = 0.0;                                  // kCylinder, kSphere, kCapsule.
  double half_length = 0.0;  // kCylinder, kCapsule: half the axis (a capsule's without its caps).

  static PrimitiveShape Box(const Eigen::Vector3d& size);
  static PrimitiveShape Cylinder(double radius, double length);
  static PrimitiveShape Sphere(double radius);
  static PrimitiveShape Capsule(double radius, double length);

  /// Negative inside, zero on the surface, positive outside.
  double SignedDistance(const Eigen::Vector3d& p_GoP_G) const;

  /// The farthest point of the shape from its centre, m.
  double BoundingRadius() const;

  /// The distance t in [0, max_distance_m] at which the ray p_GoO_G + t u_G (u_G unit) first
  /// meets the surface, within 1e-5 m; nullopt when it misses, or when O lies inside the shape
  /// (a camera inside its own housing sees out of it). Sphere tracing on the exact signed
  /// distance: a ray that only grazes the surface within about half a degree may be a miss.
  std::optional<double> RayEntry(const Eigen::Vector3d& p_GoO_G, const Eigen::Vector3d& u_G,
                                 double max_distance_m) const;
};

}  // namespace designate::geometry
