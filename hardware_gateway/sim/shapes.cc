#include "hardware_gateway/sim/shapes.h"

#include <algorithm>
#include <cmath>

namespace designate::hardware {
namespace {

constexpr double kParallel = 1e-12;

struct LocalHit {
  double t = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal_S = Eigen::Vector3d::UnitZ();
  bool found = false;

  void Offer(double candidate, const Eigen::Vector3d& normal, double min_t, double max_t) {
    if (candidate > min_t && candidate < max_t && candidate < t) {
      t = candidate;
      normal_S = normal;
      found = true;
    }
  }
};

LocalHit IntersectBox(const Eigen::Vector3d& half, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d, double min_t, double max_t) {
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  int enter_axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < kParallel) {
      if (std::abs(o[i]) > half[i]) return {};
      continue;
    }
    double t1 = (-half[i] - o[i]) / d[i];
    double t2 = (half[i] - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_enter) {
      t_enter = t1;
      enter_axis = i;
    }
    t_exit = std::min(t_exit, t2);
  }
  LocalHit hit;
  if (enter_axis < 0 || t_enter > t_exit) return hit;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  normal[enter_axis] = d[enter_axis] > 0 ? -1.0 : 1.0;
  hit.Offer(t_enter, normal, min_t, max_t);
  return hit;
}

// Entry into a sphere of radius r centred at c (local frame).
void OfferSphere(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o,
                 const Eigen::Vector3d& d, double min_t, double max_t, LocalHit* hit,
                 double z_beyond = 0.0, int z_side = 0) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - r * r);
  if (disc < 0) return;
  const double t = -b - std::sqrt(disc);
  const Eigen::Vector3d p = o + t * d;
  if (z_side > 0 && p.z() < z_beyond) return;  // capsule cap: only the outer hemisphere.
  if (z_side < 0 && p.z() > -z_beyond) return;
  hit->Offer(t, (p - c) / r, min_t, max_t);
}

// Entry through the side of the infinite cylinder x^2 + y^2 = r^2, kept where |z| <= half_length.
void OfferTube(double r, double half_length, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
               double min_t, double max_t, LocalHit* hit) {
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a < kParallel) return;
  const double b = o.x() * d.x() + o.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  const double disc = b * b - a * c;
  if (disc < 0) return;
  const double t = (-b - std::sqrt(disc)) / a;
  const Eigen::Vector3d p = o + t * d;
  if (std::abs(p.z()) > half_length) return;
  hit->Offer(t, Eigen::Vector3d(p.x() / r, p.y() / r, 0.0), min_t, max_t);
}

LocalHit IntersectCylinder(double r, double half_length, const Eigen::Vector3d& o,
                           const Eigen::Vector3d& d, double min_t, double max_t) {
  LocalHit hit;
  OfferTube(r, half_length, o, d, min_t, max_t, &hit);
  if (std::abs(d.z()) > kParallel) {
    for (const double side : {1.0, -1.0}) {
      if (d.z() * side >= 0) continue;  // leaving through this cap, not entering.
      const double t = (side * half_length - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (p.x() * p.x() + p.y() * p.y() <= r * r)
        hit.Offer(t, Eigen::Vector3d(0, 0, side), min_t, max_t);
    }
  }
  return hit;
}

LocalHit IntersectCapsule(double r, double half_length, const Eigen::Vector3d& o,
                          const Eigen::Vector3d& d, double min_t, double max_t) {
  LocalHit hit;
  OfferTube(r, half_length, o, d, min_t, max_t, &hit);
  OfferSphere(Eigen::Vector3d(0, 0, half_length), r, o, d, min_t, max_t, &hit, half_length, 1);
  OfferSphere(Eigen::Vector3d(0, 0, -half_length), r, o, d, min_t, max_t, &hit, half_length, -1);
  return hit;
}

Rgb Scaled(const Rgb& c, double f) {
  return {static_cast<float>(c.r * f), static_cast<float>(c.g * f), static_cast<float>(c.b * f)};
}

Rgb CheckerboardColor(const Shape& shape, const Eigen::Vector3d& p_S, const Eigen::Vector3d& n_S) {
  if (n_S.z() < 0.5) return {90, 90, 90};  // back and edges.
  const int i = static_cast<int>(std::floor((p_S.x() + shape.size.x() / 2) / shape.square_m)) - 1;
  const int j = static_cast<int>(std::floor((p_S.y() + shape.size.y() / 2) / shape.square_m)) - 1;
  if (i < 0 || j < 0 || i >= shape.cols || j >= shape.rows) return shape.color;
  return (i + j) % 2 == 0 ? Rgb{15, 15, 15} : shape.color;
}

}  // namespace

void SizeCheckerboard(Shape* shape) {
  shape->size = Eigen::Vector3d((shape->cols + 2) * shape->square_m,
                                (shape->rows + 2) * shape->square_m, 0.002);
}

double BoundingRadius(const Shape& shape) {
  switch (shape.kind) {
    case Shape::Kind::kBox:
    case Shape::Kind::kCheckerboard:
      return shape.size.norm() / 2;
    case Shape::Kind::kSphere:
      return shape.radius;
    case Shape::Kind::kCylinder:
      return std::hypot(shape.radius, shape.length / 2);
    case Shape::Kind::kCapsule:
      return shape.radius + shape.length / 2;
  }
  return 0.0;
}

std::optional<RayHit> IntersectShape(const Shape& shape, const Eigen::Vector3d& o_W,
                                     const Eigen::Vector3d& d_W, double min_distance,
                                     double max_distance) {
  return IntersectShape(shape, shape.X_WS.inverse(), o_W, d_W, min_distance, max_distance);
}

std::optional<RayHit> IntersectShape(const Shape& shape, const Eigen::Isometry3d& X_SW,
                                     const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W,
                                     double min_distance, double max_distance) {
  const Eigen::Vector3d o = X_SW * o_W;
  const Eigen::Vector3d d = X_SW.linear() * d_W;
  LocalHit hit;
  switch (shape.kind) {
    case Shape::Kind::kBox:
    case Shape::Kind::kCheckerboard:
      hit = IntersectBox(shape.size / 2, o, d, min_distance, max_distance);
      break;
    case Shape::Kind::kSphere:
      OfferSphere(Eigen::Vector3d::Zero(), shape.radius, o, d, min_distance, max_distance, &hit);
      break;
    case Shape::Kind::kCylinder:
      hit = IntersectCylinder(shape.radius, shape.length / 2, o, d, min_distance, max_distance);
      break;
    case Shape::Kind::kCapsule:
      hit = IntersectCapsule(shape.radius, shape.length / 2, o, d, min_distance, max_distance);
      break;
  }
  if (!hit.found) return std::nullopt;
  RayHit result;
  result.distance = hit.t;
  result.normal_W = shape.X_WS.linear() * hit.normal_S;
  result.color = shape.kind == Shape::Kind::kCheckerboard
                     ? CheckerboardColor(shape, o + hit.t * d, hit.normal_S)
                     : shape.color;
  return result;
}

ShapeSet::ShapeSet(Ground ground, std::vector<Shape> shapes)
    : ground_(ground), shapes_(std::move(shapes)) {
  for (const Shape& shape : shapes_) {
    centers_W_.push_back(shape.X_WS.translation());
    radii_.push_back(BoundingRadius(shape));
    X_SW_.push_back(shape.X_WS.inverse());
    all_.push_back(static_cast<int>(all_.size()));
  }
}

std::vector<int> ShapeSet::ShapesInCone(const Eigen::Vector3d& o_W, const Eigen::Vector3d& axis_W,
                                        double half_angle_rad) const {
  std::vector<int> inside;
  for (size_t i = 0; i < shapes_.size(); ++i) {
    const Eigen::Vector3d v = centers_W_[i] - o_W;
    const double distance = v.norm();
    if (distance <= radii_[i]) {  // the apex is inside the sphere.
      inside.push_back(static_cast<int>(i));
      continue;
    }
    const double off_axis = std::acos(std::clamp(v.dot(axis_W) / distance, -1.0, 1.0));
    if (off_axis <= half_angle_rad + std::asin(radii_[i] / distance)) {
      inside.push_back(static_cast<int>(i));
    }
  }
  return inside;
}

std::optional<RayHit> ShapeSet::Cast(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W,
                                     double min_distance, double max_distance) const {
  return CastAmong(o_W, d_W, min_distance, max_distance, all_);
}

std::optional<RayHit> ShapeSet::CastAmong(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W,
                                          double min_distance, double max_distance,
                                          const std::vector<int>& candidates) const {
  std::optional<RayHit> best;
  double limit = max_distance;
  if (ground_.present && d_W.z() < -kParallel && o_W.z() > ground_.height) {
    const double t = (ground_.height - o_W.z()) / d_W.z();
    if (t > min_distance && t < limit) {
      RayHit hit{.distance = t, .normal_W = Eigen::Vector3d::UnitZ(), .color = ground_.color};
      if (ground_.checker_m > 0) {
        const Eigen::Vector3d p = o_W + t * d_W;
        const long parity = static_cast<long>(std::floor(p.x() / ground_.checker_m)) +
                            static_cast<long>(std::floor(p.y() / ground_.checker_m));
        if (parity % 2 != 0) hit.color = Scaled(ground_.color, 0.85);
      }
      best = hit;
      limit = t;
    }
  }
  for (const int i : candidates) {
    const Eigen::Vector3d v = centers_W_[i] - o_W;
    const double along = v.dot(d_W);
    const double r = radii_[i];
    if (v.squaredNorm() - along * along > r * r) continue;
    if (along + r < min_distance || along - r > limit) continue;
    std::optional<RayHit> hit = IntersectShape(shapes_[i], X_SW_[i], o_W, d_W, min_distance, limit);
    if (hit) {
      hit->shape = i;
      limit = hit->distance;
      best = hit;
    }
  }
  return best;
}

}  // namespace designate::hardware
