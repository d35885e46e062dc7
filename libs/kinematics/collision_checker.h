#pragma once

// Collision checking of arm configurations: self-collision between the robot's links (their URDF
// collision geometry) and collision with the environment (occupied voxels of the perception map,
// as cubes). The answers are FCL's exact shape tests; the cheap bounds in front of them only decide
// what FCL never needs to see: two shapes whose bounding spheres are apart, and voxels that are
// certainly clear of a shape or certainly touching it (VoxelBlocks, built once per environment).
//
// Geometry: boxes, cylinders and spheres as the URDF gives them, padded by `padding_m`. A mesh is
// never loaded (files are often missing); it becomes a capsule along the link, from the link
// origin to its child joint's origin (a sphere on a link without children), of radius
// `mesh_capsule_radius_m`.
//
// Pairs never checked: links rigidly attached to each other (no movable joint between them),
// parent and child across one movable joint, pairs whose relative pose the arm cannot change,
// pairs listed in `ignored_pairs`, and pairs that collide in at least 95% of random arm
// configurations (MoveIt's setup assistant calls these "always in collision": the geometry
// overlaps by construction). The environment is checked only against links the arm moves; links
// that do not move with the arm (the base, a cart) sit where the map put them.
//
// Frames: everything in the arm base frame B. The robot's joints outside the arm chain (fingers,
// pan-tilt unit) stay at the positions given to Create().
//
// Thread safety: immutable after Create(); const methods may run concurrently.
// Lifetimes: the checker copies the model, the arm and the environment it is given; nothing it was
// created from needs to outlive it. OMPL and FCL exceptions inside Create become INTERNAL.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/geometry/spec_defaults.h"
#include "libs/kinematics/arm_kinematics.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/robot_model.h"

namespace designate::kinematics {

struct CollisionOptions {
  double padding_m = 0.01;
  double mesh_capsule_radius_m = 0.04;
  std::vector<std::pair<std::string, std::string>> ignored_pairs;  // link names.
  int always_colliding_samples = 200;
  uint32_t seed = 7;

  absl::Status Validate() const;
};

/// Occupied voxels, as axis-aligned cubes centred on p_BoV_B, except those whose centre lies
/// within `allowed_radius_m` of `allowed_center_B` (the zone around the target the end effector
/// must be allowed to approach).
struct Environment {
  std::vector<Eigen::Vector3d> voxel_centers_B;
  double resolution_m = kDefaultVoxelResolutionM;
  Eigen::Vector3d allowed_center_B = Eigen::Vector3d::Zero();
  double allowed_radius_m = 0.0;

  absl::Status Validate() const;
};

/// Why a configuration is not valid: the first colliding pair found ("environment" as link_b
/// for a voxel), or a joint outside its limits.
struct Contact {
  std::string link_a;
  std::string link_b;
  std::string Describe() const;
};

class CollisionChecker {
 public:
  /// `q_model` gives the positions of every model joint (those of the arm are overwritten by
  /// each check). INVALID_ARGUMENT for bad options, environment or positions.
  static absl::StatusOr<std::unique_ptr<CollisionChecker>> Create(
      const robot_model::RobotModel& model, const robot_model::KinematicChain& chain,
      const ArmKinematics& arm, const Eigen::VectorXd& q_model, const Environment& environment,
      const CollisionOptions& options = {});
  ~CollisionChecker();

  /// The same robot (shapes, checked pairs, lever arms: the costly part of Create) in another
  /// scene: other non-arm joint positions and another environment. The checked pairs stay those
  /// found for the original positions. INVALID_ARGUMENT for a bad environment or positions.
  absl::StatusOr<std::unique_ptr<CollisionChecker>> WithScene(const Eigen::VectorXd& q_model,
                                                              const Environment& environment) const;

  /// `environment` without the voxels the arm's links touch at `q` (arm joints). Where the arm is
  /// the map can only hold the arm itself: points the self-filter left (a lidar's mixed pixels
  /// at its edges, accumulated over sweeps). Planning from the arm's start drops them, so the
  /// arm is never stuck by its own shadow; `dropped`, when given, counts them.
  Environment WithoutVoxelsOnTheArm(const Eigen::VectorXd& q, const Environment& environment,
                                    size_t* dropped = nullptr) const;

  /// nullopt when q (arm joints) is within limits and collision-free.
  std::optional<Contact> FindContact(const Eigen::VectorXd& q) const;
  bool IsValid(const Eigen::VectorXd& q) const { return !FindContact(q).has_value(); }

  /// An upper bound on how far any point of any link moves when the arm joints change by dq:
  /// sum over joints of |dq_j| times the joint's lever arm (the farthest a point downstream of it
  /// can be from its axis), plus |dq_j| for prismatic joints.
  double MotionBound(const Eigen::VectorXd& dq) const;

  /// How far from the origin of the arm's first joint any point of the padded geometry that moves
  /// with the arm can be, in any configuration within the limits (m): voxels beyond it can never
  /// touch the arm.
  double GeometryReach() const;

  /// The padding every shape carries, m.
  double padding_m() const;

  /// Self-collision pairs that are checked, by link name (for diagnostics and tests).
  std::vector<std::pair<std::string, std::string>> CheckedPairs() const;

 private:
  struct Impl;
  explicit CollisionChecker(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace designate::kinematics
