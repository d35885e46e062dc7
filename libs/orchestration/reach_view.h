#pragma once

// What the arm can reach in a camera's view, for an OCU to shade before the operator clicks.
//
// A grid over the image; each cell is classed by the surface its centre's ray meets: the map's
// first occupied voxel along the ray (the paper cast, as a click's REFINE sees it), else the
// ground plane. A surface point the arm has an IK solution for, the default standoff off it
// (the goal pose a designation would compute), is reachable now; one within the base's longest
// drive plus the arm's horizontal reach at the point's height is reachable after an approach
// (the drive itself is not checked against the map: a designation's APPROACH does that, and
// names what blocks it); the rest is beyond. Rays that meet neither map nor ground (above the
// horizon) have no surface.
//
// The view is a hint, not a promise: the map holds what the sensors saw, and a cell the map has
// not seen is classed by the ground behind the object in it. A click's designation decides.
//
// Frames: B is the arm base frame, M the map's (B, or the odometry frame with a base); SI units.

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/orchestration/designation.h"

namespace designate::orchestration {

struct ReachViewOptions {
  int columns = 32, rows = 24;
  double standoff_m = 0;  // 0: the designation's default.
  // Rays farther than this to the ground count as meeting none (the far field, the horizon).
  double max_range_m = 50.0;
  absl::Status Validate() const;
};

/// The grid's limits: a finer grid costs a ray cast (and maybe an IK solve) per cell.
inline constexpr int kMaxReachColumns = 160, kMaxReachRows = 120;

enum class Reach { kNoSurface, kNow, kAfterApproach, kBeyond };
const char* ReachName(Reach reach);

struct ReachView {
  std::string camera_id;
  int width = 0, height = 0;  // the image, pixels.
  int columns = 0, rows = 0;
  int64_t stamp_ns = 0;      // the joint state the camera's pose was taken at.
  std::vector<Reach> cells;  // row-major, columns x rows.
  int cells_on_map = 0, reachable_now = 0, after_approach = 0, ik_checks = 0;
  Reach at(int column, int row) const { return cells[static_cast<size_t>(row * columns + column)]; }
};

/// The reach of camera `camera_id` (empty: the first) now. Moves nothing. Errors: the ports'
/// (NOT_FOUND for an unknown camera), INVALID_ARGUMENT for options out of range, CANCELLED once
/// `cancelled` is true.
absl::StatusOr<ReachView> ComputeReachView(const std::string& camera_id, const RobotContext& robot,
                                           const ReachViewOptions& options,
                                           const DesignationOptions& designation,
                                           const DesignationPorts& ports,
                                           const CancelFn& cancelled);

}  // namespace designate::orchestration
