#pragma once

// Whether a camera ray meets the robot itself: the first link whose collision shape (as
// PadShape builds it, the same shapes the self-filter and the collision checker use) the ray
// enters. A pixel that shows the robot's own arm or mast must be refused as such, not
// designated on whatever lies hidden behind it.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "libs/robot_model/robot_model.h"

namespace designate::robot_model {

struct SelfRayOptions {
  double padding_m = 0.0;               // grown on every side (0: the shapes as the URDF has them).
  double mesh_capsule_radius_m = 0.04;  // a mesh's stand-in capsule (padded_shape.h).
  double max_distance_m = 50.0;         // along the ray.
};

struct SelfRayHit {
  int link = -1;  // index into model.links().
  std::string link_name;
  double distance_m = 0;  // from the ray's origin.
};

/// The first link the ray from p_RoO_R along u_R (unit) meets, in the root link's frame R with
/// the robot at q (num_positions() entries). Shapes that hold the ray's origin are passed over
/// (a camera inside its own housing sees out of it). nullopt when the ray meets none.
std::optional<SelfRayHit> FirstSelfHit(const RobotModel& model, const Eigen::VectorXd& q,
                                       const Eigen::Vector3d& p_RoO_R, const Eigen::Vector3d& u_R,
                                       const SelfRayOptions& options = {});

}  // namespace designate::robot_model
