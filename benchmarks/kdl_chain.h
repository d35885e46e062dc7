#pragma once

// The same arm chain as a KDL::Chain, for comparing against KDL's IK solvers (benchmark only).

#include <kdl/chain.hpp>

#include "absl/status/statusor.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/robot_model.h"

namespace designate::benchmarks {

/// One KDL segment per URDF joint of the chain (fixed, revolute, continuous). Prismatic and mimic
/// joints: UNIMPLEMENTED (none of the benchmarked arms has them).
absl::StatusOr<KDL::Chain> ToKdlChain(const robot_model::RobotModel& model,
                                      const robot_model::KinematicChain& chain);

}  // namespace designate::benchmarks
