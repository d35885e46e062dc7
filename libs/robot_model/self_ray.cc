#include "libs/robot_model/self_ray.h"

#include <vector>

#include "libs/robot_model/padded_shape.h"

namespace designate::robot_model {

std::optional<SelfRayHit> FirstSelfHit(const RobotModel& model, const Eigen::VectorXd& q,
                                       const Eigen::Vector3d& p_RoO_R, const Eigen::Vector3d& u_R,
                                       const SelfRayOptions& options) {
  const std::vector<Eigen::Isometry3d> X_RL = model.CalcLinkPoses(q);
  std::optional<SelfRayHit> first;
  for (size_t l = 0; l < model.links().size(); ++l) {
    const Link& link = model.links()[l];
    for (const CollisionShape& collision : link.collisions) {
      const PaddedShape padded =
          PadShape(model, link, collision, options.padding_m, options.mesh_capsule_radius_m);
      const Eigen::Isometry3d X_GR = (X_RL[l] * padded.X_LG).inverse();
      const double reach = first ? first->distance_m : options.max_distance_m;
      const std::optional<double> t =
          padded.shape.RayEntry(X_GR * p_RoO_R, X_GR.linear() * u_R, reach);
      if (!t || (first && *t >= first->distance_m)) continue;
      first = SelfRayHit{.link = static_cast<int>(l), .link_name = link.name, .distance_m = *t};
    }
  }
  return first;
}

}  // namespace designate::robot_model
