#pragma once

// Solid primitives posed in a world frame W and the first hit of a ray against them: the
// geometry the simulated camera renders and the simulated lidar measures. Pure Eigen.
//
// Each primitive has its own frame S (X_WS): a box centred on S with full edge lengths `size`;
// a sphere centred on S; a cylinder and a capsule along S's z axis, centred on S, `length`
// between the cap centres (the capsule adds hemispheres of `radius` beyond them); a checkerboard
// is a thin box whose +z face carries rows x cols black and white squares of `square_m`
// surrounded by a white border one square wide.
//
// A ray only hits surfaces it enters from outside (front faces): a ray that starts inside a
// shape (a camera inside its own housing) passes out of it unseen.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace designate::hardware {

struct Rgb {
  float r = 0, g = 0, b = 0;  // 0..255.
};

struct Shape {
  enum class Kind { kBox, kSphere, kCylinder, kCapsule, kCheckerboard };
  Kind kind = Kind::kBox;
  std::string name;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // m, box and checkerboard full edges.
  double radius = 0.0;                             // m, sphere, cylinder, capsule.
  double length = 0.0;                             // m, cylinder and capsule, along z.
  int rows = 0, cols = 0;                          // checkerboard squares.
  double square_m = 0.0;                           // checkerboard square edge.
  Rgb color{200, 200, 200};
  int link = -1;  // robot link index for the robot's own shapes; -1 for the scene.
};

/// Fills a checkerboard's size from rows, cols and square_m (border included, 2 mm thick).
void SizeCheckerboard(Shape* shape);

/// Radius of a sphere about S's origin that holds the whole shape.
double BoundingRadius(const Shape& shape);

struct RayHit {
  double distance = 0.0;                                // m along the unit direction.
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // outward unit normal at the hit.
  Rgb color;
  int shape = -1;  // index into the shape list; -1 for the ground.
};

/// The entry distance of a ray (unit direction d_W from o_W) into `shape`, with the outward
/// normal there, when it is in (min_distance, max_distance).
std::optional<RayHit> IntersectShape(const Shape& shape, const Eigen::Vector3d& o_W,
                                     const Eigen::Vector3d& d_W, double min_distance,
                                     double max_distance);
/// The same, with the shape's inverse pose X_SW given: ShapeSet computes it once per shape, not
/// once per ray.
std::optional<RayHit> IntersectShape(const Shape& shape, const Eigen::Isometry3d& X_SW,
                                     const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W,
                                     double min_distance, double max_distance);

/// A horizontal ground plane z = height in W, optionally chequered for depth cues.
struct Ground {
  bool present = true;
  double height = 0.0;  // m.
  Rgb color{118, 112, 98};
  double checker_m = 0.5;  // 0: plain.
};

/// Shapes with precomputed bounding spheres, plus the ground: what a ray is cast against.
class ShapeSet {
 public:
  ShapeSet() = default;
  ShapeSet(Ground ground, std::vector<Shape> shapes);

  /// The nearest hit in (min_distance, max_distance), or none.
  std::optional<RayHit> Cast(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W,
                             double min_distance, double max_distance) const;

  /// The shapes whose bounding spheres meet the cone from o_W around the unit axis_W with the
  /// given half-angle: the only shapes a ray from o_W inside the cone can hit. A camera casts a
  /// tile of pixels against these instead of every shape.
  std::vector<int> ShapesInCone(const Eigen::Vector3d& o_W, const Eigen::Vector3d& axis_W,
                                double half_angle_rad) const;

  /// Cast against the ground and `candidates` only (indices into shapes()): the same hit as
  /// Cast for a ray that only the candidates' bounding spheres can hold.
  std::optional<RayHit> CastAmong(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W,
                                  double min_distance, double max_distance,
                                  const std::vector<int>& candidates) const;

  const std::vector<Shape>& shapes() const { return shapes_; }
  const Ground& ground() const { return ground_; }

 private:
  Ground ground_;
  std::vector<Shape> shapes_;
  std::vector<Eigen::Vector3d> centers_W_;
  std::vector<double> radii_;
  std::vector<Eigen::Isometry3d> X_SW_;  // each shape's inverse pose.
  std::vector<int> all_;                 // 0 .. shapes_.size() - 1.
};

}  // namespace designate::hardware
