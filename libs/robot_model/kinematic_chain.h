#pragma once

// A serial chain of a RobotModel from a base link B down to a tip link T: the arm of the SPEC.

#include <Eigen/Geometry>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "libs/robot_model/robot_model.h"

namespace designate::robot_model {

struct KinematicChain {
  int base_link = -1;
  int tip_link = -1;
  std::vector<int> joints;          // every joint from B to T (fixed ones too), base first.
  std::vector<int> movable_joints;  // the non-fixed ones among them, base first.
};

/// The chain from `base_link` down to `tip_link`. Unknown link names, or a tip that is not below
/// the base: INVALID_ARGUMENT with the reason (the names are the caller's arguments).
absl::StatusOr<KinematicChain> GetChain(const RobotModel& model, absl::string_view base_link,
                                        absl::string_view tip_link);

/// The arm's workspace sphere of the SPEC ("Estimating the POI"): the centre is the origin of the
/// chain's lowest movable joint, and the radius the arm's maximum reach, the sum of the lengths of
/// the joint-origin translations from there to the tip, plus the stroke of any prismatic joint
/// (max |limit|) from the lowest joint on. Expressed in the base link frame B; constant, because no
/// movable joint precedes the lowest one.
struct WorkspaceSphere {
  Eigen::Vector3d p_BoC_B = Eigen::Vector3d::Zero();  // centre, metres.
  double radius = 0.0;                                // metres.
  int lowest_joint = -1;                              // index into RobotModel::joints().
};

/// FAILED_PRECONDITION when the chain has no movable joint.
absl::StatusOr<WorkspaceSphere> CalcWorkspaceSphere(const RobotModel& model,
                                                    const KinematicChain& chain);

}  // namespace designate::robot_model
