#pragma once

// APPROACH: where a mobile base should stand for its arm to reach a POI it cannot reach from
// where it is, and whether the drive there is free.
//
// Candidates: drives straight ahead or back, with no turn, that bring the POI well inside the
// arm's workspace sphere; and base poses from which the POI lies inside it at a chosen share of
// the horizontal reach, in front of the arm within a bearing, for headings around the one that
// faces the POI. All sorted by drive time (turn, drive, turn at the base's limits,
// geometry/planar_drive.h). The caller checks each in that order against the map (GroundMap)
// and the arm's IK, and takes the first that passes: the nearest by drive time.
//
// The map's verdict on a drive: the footprint, inflated by a margin, swept along the turn, the
// straight and the final turn. A voxel above the ground's clearance and below the robot's height
// in that region blocks it. Unknown ground is not free: every cell of the region must hold a
// point the sensors saw (the ground itself counts), except where the robot stands now.
//
// Frames: O is the odometry frame (z along the ground's normal: the base drives in O's xy plane);
// Base is the base link; SI units.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "libs/geometry/planar_drive.h"

namespace designate::orchestration {

struct ApproachOptions {
  double ground_clearance_m = 0.06;  // points lower above the ground are the ground itself.
  double robot_height_m = 2.0;       // points higher cannot touch the robot.
  double margin_m = 0.08;            // the footprint is inflated by this.
  // Ground this close around the footprint counts as seen: the mast sensors' blind zone at the
  // cart's front (a PTU tilted to its limit still looks past it), which an operator sees on the
  // chassis camera. 0: only what the robot stands on.
  double near_field_m = 0.5;
  // Ground this close around the footprint that a look was aimed at and still holds no point
  // counts as seen too: the 3D sensor cannot see it from where the robot stands (the default
  // rig's PTU, at its 47 deg tilt limit, sees no ground within 1.24 m of the mast). 0: it stays
  // unknown, and a drive over it is refused.
  double blind_zone_m = 1.0;
  double cell_m = 0.1;  // the seen-ground grid's cell.
  // Shares of the horizontal reach to place the POI at, tried in this order at equal cost.
  std::vector<double> reach_fractions = {0.45, 0.6, 0.75};
  double max_bearing_rad = 0.8;  // the POI off the arm's forward axis, at most.
  int bearings = 5;              // bearings from -max to +max.
  int headings = 12;             // base headings around the one facing the POI.
  int max_ik_checks = 40;        // candidates whose IK is tried before giving up.
  // A drive the map blocks may go round through one via point on a grid this fine, this far
  // around the start and the goal.
  double via_step_m = 0.25, via_extent_m = 1.5;
  // Failing that, a search over base poses this far apart (lattice_route.h), in the same region,
  // for at most this many poses.
  double lattice_step_m = 0.1;
  int lattice_max_expansions = 20000;
  // Drives straight ahead (or back) that bring the POI within these shares of the reach.
  double straight_min_fraction = 0.2, straight_max_fraction = 0.9;
  // When no drive is free, the 3D sensor may look at the unseen ground along the best route that
  // unseen ground alone blocks, at most this many times per designation.
  int max_looks = 3;
  absl::Status Validate() const;
};

/// The arm's reach as the approach sees it: the workspace sphere's centre in the base frame.
struct ReachModel {
  Eigen::Vector3d p_BaseC_Base = Eigen::Vector3d::Zero();
  double radius_m = 0;
  /// The arm base frame B in the base frame (the mount).
  Eigen::Isometry3d X_BaseB = Eigen::Isometry3d::Identity();
};

struct ApproachCandidate {
  geometry::Pose2d pose;  // base link in O.
  double drive_time_s = 0, distance_m = 0;
};

/// A drive as legs of turn, straight, turn: through `via` (empty: straight there) to `goal`.
struct ApproachRoute {
  std::vector<geometry::Pose2d> via;
  geometry::Pose2d goal;
  double drive_time_s = 0, distance_m = 0;
};

/// Candidate base poses for reaching p_OPoi_O, nearest by drive time first; none closer than
/// `max_drive_m`. Empty when no base pose brings the POI into the sphere (too high, too low).
std::vector<ApproachCandidate> ApproachCandidates(
    const geometry::Pose2d& now, const Eigen::Vector3d& p_OPoi_O, const ReachModel& reach,
    const geometry::BaseLimits& limits, double max_drive_m, const ApproachOptions& options);

/// The pose of B in O with the base at `pose`.
Eigen::Isometry3d ArmBaseInOdom(const geometry::Pose2d& pose, const Eigen::Isometry3d& X_BaseB);

/// The point of the ground plane (through `ground_point_O`, along `ground_normal_O`) above or
/// below p_O's xy.
Eigen::Vector3d OnGroundPlane(const Eigen::Vector2d& p_O, const Eigen::Vector3d& ground_point_O,
                              const Eigen::Vector3d& ground_normal_O);

/// The corners of `footprint` (in the base frame) with the base at `pose`, on the ground, in O.
std::vector<Eigen::Vector3d> FootprintOnGround(const geometry::Pose2d& pose,
                                               const std::vector<Eigen::Vector2d>& footprint,
                                               const Eigen::Vector3d& ground_point_O,
                                               const Eigen::Vector3d& ground_normal_O);

/// What the map says of the ground around the robot: obstacle points (voxels between the
/// ground's clearance and the robot's height), checked exactly against the swept footprint, and
/// seen cells (any point at all).
class GroundMap {
 public:
  /// `centers_O`: the map's occupied voxel centres in O; the ground plane in O.
  GroundMap(const std::vector<Eigen::Vector3d>& centers_O, const Eigen::Vector3d& ground_point_O,
            const Eigen::Vector3d& ground_normal_O, const ApproachOptions& options);

  /// The cells of the footprint at `pose`, and the near field around it, count as seen; points
  /// within it are the robot's own and are dropped.
  void MarkStanding(const geometry::Pose2d& pose, const std::vector<Eigen::Vector2d>& footprint);

  /// The cells of `looked_at_O` (ground a look was aimed at) that still hold no point and lie
  /// within blind_zone_m of the footprint at `pose` count as seen: the sensor cannot see them from
  /// here. Returns how many.
  int AcceptBlind(const std::vector<Eigen::Vector3d>& looked_at_O, const geometry::Pose2d& pose,
                  const std::vector<Eigen::Vector2d>& footprint);

  struct Verdict {
    enum class Kind { kFree, kBlocked, kUnknown };
    Kind kind = Kind::kFree;
    Eigen::Vector3d where_O = Eigen::Vector3d::Zero();  // the obstacle's voxel, or unseen cell.
    std::string Describe(const std::string& frame) const;
  };
  /// The drive from `from` to `to` (turn, straight, turn) with `footprint` (in the base frame).
  Verdict CheckDrive(const geometry::Pose2d& from, const geometry::Pose2d& to,
                     const std::vector<Eigen::Vector2d>& footprint) const;
  /// The fastest free route to `goal`: straight when that is free, else through one via point
  /// (whose heading points on to the goal), else through as many as the lattice search
  /// (lattice_route.h) needs. None when none is.
  std::optional<ApproachRoute> FreeRoute(const geometry::Pose2d& from, const geometry::Pose2d& goal,
                                         const std::vector<Eigen::Vector2d>& footprint,
                                         const geometry::BaseLimits& limits) const;
  /// True when no obstacle lies within `margin_m` of `shape` (in the base frame) with the base at
  /// `pose`, and every cell it covers, so inflated, has been seen: the map's verdict on one place
  /// rather than a drive.
  bool PlaceFree(const geometry::Pose2d& pose, const std::vector<Eigen::Vector2d>& shape,
                 double margin_m) const;
  /// The centres (on the ground) of the cells no sensor has seen along the route from `from`
  /// (every leg: through each via to the goal).
  std::vector<Eigen::Vector3d> Unseen(const geometry::Pose2d& from, const ApproachRoute& route,
                                      const std::vector<Eigen::Vector2d>& footprint) const;
  /// The same map with unseen ground taken as free, except the cells of `looked_at_O` (ground a
  /// look was aimed at: still unseen, the sensors cannot see it from here): what a route would be
  /// if the sensors looked and found only ground. Its routes say where to look, never where to
  /// drive.
  GroundMap Optimistic(const std::vector<Eigen::Vector3d>& looked_at_O) const;

 private:
  using Cell = std::pair<int, int>;
  Cell CellOf(const Eigen::Vector2d& p) const;
  /// The lowest and highest cells of the polygon's bounding box, widened by `margin_m`.
  std::pair<Cell, Cell> CellRange(const std::vector<Eigen::Vector2d>& polygon,
                                  double margin_m) const;
  Eigen::Vector2d CenterOf(const Cell& cell) const;
  Eigen::Vector3d OnGround(const Eigen::Vector2d& p_O) const;  // on the ground plane.
  /// Every cell any of `polygons` (in O) covers, inflated by `margin_m`.
  std::vector<Cell> Covered(const std::vector<std::vector<Eigen::Vector2d>>& polygons,
                            double margin_m) const;
  /// The footprint at poses along the drive from `from` to `to`, close enough that the margin
  /// covers between them, in drive order (in O).
  std::vector<std::vector<Eigen::Vector2d>> Swept(
      const geometry::Pose2d& from, const geometry::Pose2d& to,
      const std::vector<Eigen::Vector2d>& footprint) const;
  /// The verdict on `polygons` (in O), each inflated by `margin_m`: the first obstacle in their
  /// order, else the first unseen cell, else free.
  Verdict Judge(const std::vector<std::vector<Eigen::Vector2d>>& polygons, double margin_m) const;
  /// The first obstacle point within `margin_m` of one of `polygons`, in their order.
  std::optional<Eigen::Vector3d> FirstObstacle(
      const std::vector<std::vector<Eigen::Vector2d>>& polygons, double margin_m) const;

  ApproachOptions options_;
  Eigen::Vector3d ground_point_O_, ground_normal_O_;
  absl::flat_hash_map<Cell, std::vector<Eigen::Vector3d>> obstacles_;  // by cell.
  absl::flat_hash_set<Cell> seen_;
  bool unseen_is_free_ = false;          // Optimistic(): unseen cells are free,
  absl::flat_hash_set<Cell> unseeable_;  // but for these.
};

}  // namespace designate::orchestration
