#pragma once

// The robot self-filter (the paper's future work, Figure 9): removes the points of a scan that
// lie inside the robot's own links at the scan's joint state. Each link's URDF collision shapes
// are grown by a padding; a mesh (never loaded) becomes a capsule from the link origin to its
// farthest child joint origin: robot_model/padded_shape.h, the geometry collision checking uses.
//
// Frames: points are in the map frame M, a link of the model (the arm base by default); joint
// positions are the model's q. Thread safety: immutable after Create(); Filter() is const.

#include <Eigen/Geometry>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/geometry/primitive_shape.h"
#include "libs/robot_model/robot_model.h"

namespace designate::perception {

struct SelfFilterOptions {
  double padding_m = 0.03;
  double mesh_capsule_radius_m = 0.04;
};

class SelfFilter {
 public:
  /// INVALID_ARGUMENT for a negative padding or radius, or a map frame that is not a link.
  static absl::StatusOr<SelfFilter> Create(const robot_model::RobotModel* model, int map_link,
                                           const SelfFilterOptions& options);

  /// Removes (in place, keeping order) the points inside a padded link at q; returns how many.
  size_t Filter(const Eigen::VectorXd& q, std::vector<Eigen::Vector3f>* p_M) const;

  /// True when p_M is inside a padded link at q.
  bool Inside(const Eigen::VectorXd& q, const Eigen::Vector3d& p_M) const;

 private:
  struct Solid {
    int link;
    geometry::PrimitiveShape shape;  // padded (robot_model/padded_shape.h).
    Eigen::Isometry3d X_LS;
    double bound = 0;  // bounding sphere radius about S's origin.
  };
  struct Posed {
    const Solid* solid;
    Eigen::Isometry3d X_SM;
    Eigen::Vector3d center_M;
  };
  SelfFilter() = default;
  std::vector<Posed> PoseAll(const Eigen::VectorXd& q) const;
  static bool InsideSolid(const Posed& posed, const Eigen::Vector3d& p_M);

  const robot_model::RobotModel* model_ = nullptr;
  int map_link_ = -1;
  std::vector<Solid> solids_;
};

}  // namespace designate::perception
