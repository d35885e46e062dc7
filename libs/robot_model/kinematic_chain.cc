#include "libs/robot_model/kinematic_chain.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace designate::robot_model {
namespace {

absl::StatusOr<int> FindArgumentLink(const RobotModel& model, absl::string_view name,
                                     absl::string_view role) {
  absl::StatusOr<int> link = model.FindLink(name);
  if (!link.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(role, " link '", name, "' is not a link of robot '", model.name(), "'"));
  }
  return link;
}

}  // namespace

absl::StatusOr<KinematicChain> GetChain(const RobotModel& model, absl::string_view base_link,
                                        absl::string_view tip_link) {
  absl::StatusOr<int> base = FindArgumentLink(model, base_link, "base");
  if (!base.ok()) return base.status();
  absl::StatusOr<int> tip = FindArgumentLink(model, tip_link, "tip");
  if (!tip.ok()) return tip.status();
  KinematicChain chain{*base, *tip, {}, {}};
  int link = *tip;
  while (link != *base) {
    const int joint = model.link(link).parent_joint;
    if (joint < 0) {
      return absl::InvalidArgumentError(absl::StrCat("tip link '", tip_link,
                                                     "' is not below base link '", base_link,
                                                     "' in robot '", model.name(), "'"));
    }
    chain.joints.push_back(joint);
    link = model.joint(joint).parent_link;
  }
  std::reverse(chain.joints.begin(), chain.joints.end());
  for (int joint : chain.joints) {
    if (model.joint(joint).is_movable()) chain.movable_joints.push_back(joint);
  }
  return chain;
}

absl::StatusOr<WorkspaceSphere> CalcWorkspaceSphere(const RobotModel& model,
                                                    const KinematicChain& chain) {
  if (chain.movable_joints.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the chain from '", model.link(chain.base_link).name, "' to '",
        model.link(chain.tip_link).name, "' has no movable joint, so it has no workspace"));
  }
  WorkspaceSphere sphere;
  sphere.lowest_joint = chain.movable_joints.front();
  Eigen::Isometry3d X_BJ = Eigen::Isometry3d::Identity();
  bool past_lowest = false;
  for (int j : chain.joints) {
    const Joint& joint = model.joint(j);
    if (past_lowest) {
      sphere.radius += joint.X_PJ.translation().norm();
    } else {
      // Only fixed joints precede the lowest movable one, so this product is constant.
      X_BJ = X_BJ * joint.X_PJ;
      past_lowest = (j == sphere.lowest_joint);
    }
    if (joint.type == JointType::kPrismatic) {
      sphere.radius += std::max(std::abs(joint.limits.lower), std::abs(joint.limits.upper));
    }
  }
  sphere.p_BoC_B = X_BJ.translation();
  return sphere;
}

}  // namespace designate::robot_model
