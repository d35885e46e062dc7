#include "libs/perception/self_filter.h"

#include "absl/strings/str_cat.h"
#include "libs/robot_model/padded_shape.h"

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
  for (int l = 0; l < static_cast<int>(model->links().size()); ++l) {
    const robot_model::Link& link = model->link(l);
    for (const robot_model::CollisionShape& c : link.collisions) {
      const robot_model::PaddedShape padded =
          robot_model::PadShape(*model, link, c, options.padding_m, options.mesh_capsule_radius_m);
      filter.solids_.push_back({l, padded.shape, padded.X_LG, padded.shape.BoundingRadius()});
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
  return s.shape.SignedDistance(posed.X_SM * p_M) <= 0;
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
