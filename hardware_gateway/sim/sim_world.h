#pragma once

// The simulated world: a scene plus the robot's own links posed at a joint state, as shapes a
// ray can be cast against. The robot's links use their URDF collision geometry; a mesh (never
// loaded) becomes a capsule from the link origin to its farthest child joint, as in collision
// checking. Thread safe: immutable after construction; Snapshot() reads the joint store.

#include <Eigen/Core>
#include <vector>

#include "hardware_gateway/joint_state_store.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/shapes.h"
#include "libs/robot_model/robot_model.h"

namespace designate::hardware {

class SimWorld {
 public:
  SimWorld(Scene scene, const robot_model::RobotModel* model, const JointStateStore* joints,
           double mesh_capsule_radius_m = 0.04);

  const Scene& scene() const { return scene_; }
  const robot_model::RobotModel& model() const { return *model_; }
  const JointStateStore& joints() const { return *joints_; }

  /// Scene and robot at joint positions q (the model's q order). Scene objects come first, in
  /// scene order, so a hit's shape index below scene().objects.size() is a scene object.
  ShapeSet At(const Eigen::VectorXd& q) const;

 private:
  Scene scene_;
  const robot_model::RobotModel* model_;
  const JointStateStore* joints_;
  std::vector<Shape> robot_shapes_L_;  // each in its link's frame (X_WS holds X_LS).
};

}  // namespace designate::hardware
