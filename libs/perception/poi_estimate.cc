#include "libs/perception/poi_estimate.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "libs/geometry/rigid_transform.h"

namespace designate::perception {
namespace {

constexpr double kParallel = 1e-12;

absl::Status Validate(const PoiEstimateInput& in) {
  for (const auto& [v, name] :
       {std::pair{&in.L0, "ray origin"}, std::pair{&in.u, "ray direction"},
        std::pair{&in.sphere_center, "sphere centre"}, std::pair{&in.ground_point, "ground point"},
        std::pair{&in.ground_normal, "ground normal"}}) {
    if (absl::Status s = geometry::CheckFinite(*v, name); !s.ok()) return s;
  }
  if (in.u.norm() < 1e-12) return absl::InvalidArgumentError("ray direction is zero");
  if (in.ground_normal.norm() < 1e-12) return absl::InvalidArgumentError("ground normal is zero");
  if (!std::isfinite(in.sphere_radius) || in.sphere_radius <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("workspace radius must be positive, got ", in.sphere_radius));
  }
  return absl::OkStatus();
}

}  // namespace

const char* PoiSourceName(PoiEstimate::Source source) {
  switch (source) {
    case PoiEstimate::Source::kSphere:
      return "SPHERE";
    case PoiEstimate::Source::kGround:
      return "GROUND";
    case PoiEstimate::Source::kReachFallback:
      return "REACH_FALLBACK";
  }
  return "?";
}

absl::StatusOr<PoiEstimate> EstimatePoi(const PoiEstimateInput& input) {
  if (absl::Status s = Validate(input); !s.ok()) return s;
  const Eigen::Vector3d u = input.u.normalized(), n = input.ground_normal.normalized();
  const Eigen::Vector3d to_camera = input.L0 - input.sphere_center;  // L0 - c
  const double r = input.sphere_radius;
  PoiEstimate estimate;

  // Ray/sphere (Eqs. 3-5).
  const double b = u.dot(to_camera);
  const double k = to_camera.squaredNorm() - r * r;
  const double discriminant = b * b - k;
  std::optional<double> s_s;
  if (discriminant >= 0) {
    const double root = std::sqrt(discriminant);
    if (-b + root > 0) {
      s_s = -b + root;
      estimate.segment_valid = true;
      estimate.segment_near = std::max(0.0, -b - root);
      estimate.segment_far = -b + root;
    }
  }
  // Ray/ground (Eqs. 6-8).
  std::optional<double> s_p;
  const double n_dot_u = n.dot(u);
  if (std::abs(n_dot_u) > kParallel) {
    const double s = -n.dot(input.L0 - input.ground_point) / n_dot_u;
    if (s > 0) s_p = s;
  }
  // Choice.
  using Source = PoiEstimate::Source;
  if (s_s && s_p) {
    estimate.source = *s_p < *s_s ? Source::kGround : Source::kSphere;
    estimate.s = std::min(*s_s, *s_p);
  } else if (s_s) {
    estimate.source = Source::kSphere;
    estimate.s = *s_s;
  } else if (s_p && *s_p <= to_camera.norm() + r) {
    estimate.source = Source::kGround;
    estimate.s = *s_p;
  } else {
    estimate.source = Source::kReachFallback;
    estimate.s = r;
  }
  if (estimate.segment_valid) {
    const double clamped = std::clamp(estimate.s, estimate.segment_near, estimate.segment_far);
    estimate.clamped = clamped != estimate.s;
    estimate.s = clamped;
  }
  estimate.point = input.L0 + estimate.s * u;
  return estimate;
}

}  // namespace designate::perception
