#include "libs/geometry/sensor_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace designate::geometry {

const char* SensorKindName(SensorKind kind) {
  switch (kind) {
    case SensorKind::kSwept2d:
      return "swept_2d";
    case SensorKind::kFixed3d:
      return "fixed_3d";
    case SensorKind::kPointed3d:
      return "pointed_3d";
    case SensorKind::kContinuous3d:
      return "continuous_3d";
  }
  return "unknown";
}

bool ParseSensorKind(const std::string& name, SensorKind* kind) {
  for (SensorKind k : {SensorKind::kSwept2d, SensorKind::kFixed3d, SensorKind::kPointed3d,
                       SensorKind::kContinuous3d}) {
    if (name == SensorKindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

bool FieldOfView::Valid() const {
  constexpr double kEps = 1e-9;
  for (double v : {horizontal_min_rad, horizontal_max_rad, vertical_min_rad, vertical_max_rad,
                   min_range_m, max_range_m}) {
    if (!std::isfinite(v)) return false;
  }
  return horizontal_min_rad < horizontal_max_rad && horizontal_min_rad >= -M_PI - kEps &&
         horizontal_max_rad <= M_PI + kEps && vertical_min_rad < vertical_max_rad &&
         vertical_min_rad >= -M_PI / 2 - kEps && vertical_max_rad <= M_PI / 2 + kEps &&
         min_range_m >= 0 && min_range_m < max_range_m;
}

bool FieldOfView::Contains(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return false;
  const double range = p.norm();
  if (range < min_range_m || range > max_range_m) return false;
  double horizontal, vertical;
  if (axes == Axes::kOptical) {
    if (p.z() <= 0) return false;
    horizontal = std::atan2(p.x(), p.z());
    vertical = std::atan2(p.y(), p.z());
  } else {
    horizontal = std::atan2(p.y(), p.x());
    vertical = std::atan2(p.z(), std::hypot(p.x(), p.y()));
  }
  constexpr double kEps = 1e-12;
  return horizontal >= horizontal_min_rad - kEps && horizontal <= horizontal_max_rad + kEps &&
         vertical >= vertical_min_rad - kEps && vertical <= vertical_max_rad + kEps;
}

Eigen::Vector3d FieldOfView::Boresight() const {
  const double h = 0.5 * (horizontal_min_rad + horizontal_max_rad);
  const double v = 0.5 * (vertical_min_rad + vertical_max_rad);
  if (axes == Axes::kOptical) return Eigen::Vector3d(std::tan(h), std::tan(v), 1).normalized();
  return Eigen::Vector3d(std::cos(v) * std::cos(h), std::cos(v) * std::sin(h), std::sin(v));
}

std::string FieldOfView::Describe() const {
  char text[96];
  std::snprintf(text, sizeof(text), "%.1f x %.1f deg, %.2f-%.2f m",
                (horizontal_max_rad - horizontal_min_rad) * 180 / M_PI,
                (vertical_max_rad - vertical_min_rad) * 180 / M_PI, min_range_m, max_range_m);
  return text;
}

bool SegmentInView(const FieldOfView& view, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   int samples) {
  samples = std::max(samples, 2);
  for (int i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) / (samples - 1);
    if (!view.Contains(a + s * (b - a))) return false;
  }
  return true;
}

FieldOfView EnclosingView(const std::vector<Eigen::Vector3f>& points) {
  FieldOfView view;
  if (points.empty()) return view;
  bool optical = true;
  for (const Eigen::Vector3f& p : points) {
    if (!(p.z() > 0) || std::hypot(p.x(), p.y()) > std::tan(80 * M_PI / 180) * p.z()) {
      optical = false;
      break;
    }
  }
  view.axes = optical ? FieldOfView::Axes::kOptical : FieldOfView::Axes::kForwardX;
  view.horizontal_min_rad = view.vertical_min_rad = view.min_range_m = 1e9;
  view.horizontal_max_rad = view.vertical_max_rad = view.max_range_m = -1e9;
  for (const Eigen::Vector3f& f : points) {
    const Eigen::Vector3d p = f.cast<double>();
    const double h = optical ? std::atan2(p.x(), p.z()) : std::atan2(p.y(), p.x());
    const double v =
        optical ? std::atan2(p.y(), p.z()) : std::atan2(p.z(), std::hypot(p.x(), p.y()));
    view.horizontal_min_rad = std::min(view.horizontal_min_rad, h);
    view.horizontal_max_rad = std::max(view.horizontal_max_rad, h);
    view.vertical_min_rad = std::min(view.vertical_min_rad, v);
    view.vertical_max_rad = std::max(view.vertical_max_rad, v);
    view.min_range_m = std::min(view.min_range_m, p.norm());
    view.max_range_m = std::max(view.max_range_m, p.norm());
  }
  view.min_range_m = std::max(0.0, view.min_range_m);
  if (view.max_range_m <= view.min_range_m) view.max_range_m = view.min_range_m + 1e-3;
  if (view.horizontal_max_rad <= view.horizontal_min_rad) view.horizontal_max_rad += 1e-6;
  if (view.vertical_max_rad <= view.vertical_min_rad) view.vertical_max_rad += 1e-6;
  return view;
}

}  // namespace designate::geometry
