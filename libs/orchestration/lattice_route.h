#pragma once

// A route for the base round obstacles with as many via points as it takes, for when no route
// through one via point is free (GroundMap::FreeRoute tries that first).
//
// The search runs over a lattice of base poses: a grid `lattice_step_m` apart over the bounding
// box of the start and the goal grown by `via_extent_m`, with eight headings. From a lattice pose
// the base drives one cell forward along its heading or turns 45 degrees in place; every move is
// checked against the map exactly (GroundMap::CheckDrive: the swept footprint, unknown ground not
// free), and so are the links from the start onto the lattice and from the lattice to the goal.
// A* by drive time at the base's top speeds, the straight-line time as the heuristic, stops after
// `lattice_max_expansions` poses. The lattice path is then shortened: from each via point, drive
// as far along the path as one free turn-straight-turn drive reaches. Each leg of the result is
// free by the same check the drive itself is held to.
//
// Frames: O, the odometry frame (the base drives in its xy plane); SI units.

#include <optional>
#include <vector>

#include "libs/orchestration/approach.h"

namespace designate::orchestration {

/// The route from `from` to `goal`; none when the lattice holds no free way within its region
/// and its budget.
std::optional<ApproachRoute> LatticeRoute(const GroundMap& ground, const geometry::Pose2d& from,
                                          const geometry::Pose2d& goal,
                                          const std::vector<Eigen::Vector2d>& footprint,
                                          const geometry::BaseLimits& limits,
                                          const ApproachOptions& options);

}  // namespace designate::orchestration
