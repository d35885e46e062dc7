#include "libs/perception/self_filter.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace designate::perception {

absl::StatusOr<SelfFilter> SelfFilter::Create(const robot_model::RobotModel* model, int map_link,
                                              const SelfFilterOptions& options) {
  if (!(options.padding_m >= 0) || !(options.mesh_capsule_radius_m > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("self-filter padding must be >= 0 and the mesh capsule radius > 0, got ",
                     options.padding_m, " and ", options.mesh_capsule_radius_m));
  }
  if (map_link < 0 || map_link >= static_cast<int>(model->links().size())) {
    return absl::InvalidArgumentError(
        absl::StrCat("map link index ", map_link, " is not a link of the model"));
  }
  SelfFilter filter;
  filter.model_ = model;
  filter.map_link_ = map_link;
  const double pad = options.padding_m;
  for (int l = 0; l < static_cast<int>(model->links().size()); ++l) {
    const robot_model::Link& link = model->link(l);
    for (const robot_model::CollisionShape& c : link.collisions) {
      Solid s{
          .kind = Solid::Kind::kBox, .link = l, .X_LS = c.X_LG, .half = Eigen::Vector3d::Zero()};
      switch (c.kind) {
        case robot_model::CollisionShape::Kind::kBox:
          s.half = c.box_size / 2 + Eigen::Vector3d::Constant(pad);
          s.bound = s.half.norm();
          break;
        case robot_model::CollisionShape::Kind::kCylinder:
          s.kind = Solid::Kind::kCylinder;
          s.radius = c.radius + pad;
          s.half_length = c.length / 2 + pad;
          s.bound = std::hypot(s.radius, s.half_length);
          break;
        case robot_model::CollisionShape::Kind::kSphere:
          s.kind = Solid::Kind::kSphere;
          s.radius = c.radius + pad;
          s.bound = s.radius;
          break;
        case robot_model::CollisionShape::Kind::kMesh: {
          Eigen::Vector3d end = Eigen::Vector3d::Zero();
          for (int joint : link.child_joints) {
            const Eigen::Vector3d p = model->joint(joint).X_PJ.translation();
            if (p.norm() > end.norm()) end = p;
          }
          s.kind = Solid::Kind::kCapsule;
          s.radius = options.mesh_capsule_radius_m + pad;
          s.half_length = end.norm() / 2;
          s.X_LS = Eigen::Isometry3d::Identity();
          if (end.norm() > 1e-9) {
            s.X_LS.linear() =
                Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), end.normalized())
                    .toRotationMatrix();
          }
          s.X_LS.translation() = end / 2;
          s.bound = s.radius + s.half_length;
          break;
        }
      }
      filter.solids_.push_back(s);
    }
  }
  return filter;
}

std::vector<SelfFilter::Posed> SelfFilter::PoseAll(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Isometry3d> X_WL = model_->CalcLinkPoses(q);
  const Eigen::Isometry3d X_MW = X_WL[map_link_].inverse();
  std::vector<Posed> posed;
  posed.reserve(solids_.size());
  for (const Solid& s : solids_) {
    const Eigen::Isometry3d X_MS = X_MW * X_WL[s.link] * s.X_LS;
    posed.push_back({&s, X_MS.inverse(), X_MS.translation()});
  }
  return posed;
}

bool SelfFilter::InsideSolid(const Posed& posed, const Eigen::Vector3d& p_M) {
  const Solid& s = *posed.solid;
  if ((p_M - posed.center_M).squaredNorm() > s.bound * s.bound) return false;
  const Eigen::Vector3d p = posed.X_SM * p_M;
  switch (s.kind) {
    case Solid::Kind::kBox:
      return (p.cwiseAbs().array() <= s.half.array()).all();
    case Solid::Kind::kCylinder:
      return std::abs(p.z()) <= s.half_length && p.head<2>().squaredNorm() <= s.radius * s.radius;
    case Solid::Kind::kSphere:
      return p.squaredNorm() <= s.radius * s.radius;
    case Solid::Kind::kCapsule: {
      const double z = std::clamp(p.z(), -s.half_length, s.half_length);
      return (p - Eigen::Vector3d(0, 0, z)).squaredNorm() <= s.radius * s.radius;
    }
  }
  return false;
}

bool SelfFilter::Inside(const Eigen::VectorXd& q, const Eigen::Vector3d& p_M) const {
  for (const Posed& posed : PoseAll(q)) {
    if (InsideSolid(posed, p_M)) return true;
  }
  return false;
}

size_t SelfFilter::Filter(const Eigen::VectorXd& q, std::vector<Eigen::Vector3f>* p_M) const {
  const std::vector<Posed> posed = PoseAll(q);
  // The box around every solid's bounding sphere: most of a scan lies outside it, and costs one
  // test instead of one per solid.
  Eigen::AlignedBox3f around;
  for (const Posed& solid : posed) {
    // 0.1 mm more, so that float rounding never leaves out a point the solid's test would take.
    const Eigen::Vector3d reach = Eigen::Vector3d::Constant(solid.solid->bound + 1e-4);
    around.extend((solid.center_M - reach).cast<float>());
    around.extend((solid.center_M + reach).cast<float>());
  }
  const size_t before = p_M->size();
  std::erase_if(*p_M, [&](const Eigen::Vector3f& p) {
    if (!around.contains(p)) return false;
    const Eigen::Vector3d point = p.cast<double>();
    for (const Posed& solid : posed) {
      if (InsideSolid(solid, point)) return true;
    }
    return false;
  });
  return before - p_M->size();
}

}  // namespace designate::perception
