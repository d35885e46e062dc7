#include "libs/orchestration/approach.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "libs/orchestration/lattice_route.h"

namespace designate::orchestration {
namespace {

using geometry::Pose2d;

Eigen::Vector2d Rotate(double yaw, const Eigen::Vector2d& v) { return Eigen::Rotation2Dd(yaw) * v; }

double YawOf(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d x = X.linear().col(0);
  return std::atan2(x.y(), x.x());
}

// Crossing-number test: true when `p` lies inside `polygon` (any simple polygon).
bool Inside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

double SquaredDistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).squaredNorm();
}

bool WithinMargin(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p,
                  double margin) {
  if (Inside(polygon, p)) return true;
  if (margin < 0) return false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    if (SquaredDistanceToSegment(p, polygon[j], polygon[i]) <= margin * margin) return true;
  }
  return false;
}

std::vector<Eigen::Vector2d> FootprintAt(const Pose2d& pose,
                                         const std::vector<Eigen::Vector2d>& footprint) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(footprint.size());
  for (const Eigen::Vector2d& corner : footprint) out.push_back(geometry::ToOdom(pose, corner));
  return out;
}

}  // namespace

absl::Status ApproachOptions::Validate() const {
  const bool ok = ground_clearance_m >= 0 && robot_height_m > ground_clearance_m && margin_m >= 0 &&
                  near_field_m >= 0 && cell_m > 0 && !reach_fractions.empty() &&
                  std::all_of(reach_fractions.begin(), reach_fractions.end(),
                              [](double f) { return f > 0 && f < 1; }) &&
                  max_bearing_rad >= 0 && max_bearing_rad <= M_PI && bearings >= 1 &&
                  headings >= 1 && max_ik_checks >= 1 && straight_min_fraction >= 0 &&
                  straight_max_fraction > straight_min_fraction && straight_max_fraction < 1 &&
                  via_step_m > 0 && via_extent_m >= 0 && lattice_step_m > 0 &&
                  lattice_max_expansions >= 0 && max_looks >= 0 && blind_zone_m >= 0;
  if (!ok) return absl::InvalidArgumentError("approach options are out of range");
  return absl::OkStatus();
}

Eigen::Isometry3d ArmBaseInOdom(const Pose2d& pose, const Eigen::Isometry3d& X_BaseB) {
  Eigen::Isometry3d X_OBase = Eigen::Isometry3d::Identity();
  X_OBase.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_OBase.translation() = Eigen::Vector3d(pose.x, pose.y, 0.0);
  return X_OBase * X_BaseB;
}

Eigen::Vector3d OnGroundPlane(const Eigen::Vector2d& p_O, const Eigen::Vector3d& ground_point_O,
                              const Eigen::Vector3d& ground_normal_O) {
  const Eigen::Vector3d& n = ground_normal_O;
  const Eigen::Vector3d& g = ground_point_O;
  const double z = std::abs(n.z()) < 1e-6
                       ? g.z()
                       : g.z() - (n.x() * (p_O.x() - g.x()) + n.y() * (p_O.y() - g.y())) / n.z();
  return {p_O.x(), p_O.y(), z};
}

std::vector<Eigen::Vector3d> FootprintOnGround(const Pose2d& pose,
                                               const std::vector<Eigen::Vector2d>& footprint,
                                               const Eigen::Vector3d& ground_point_O,
                                               const Eigen::Vector3d& ground_normal_O) {
  const Eigen::Rotation2Dd R_OBase(pose.yaw);
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(footprint.size());
  for (const Eigen::Vector2d& c_Base : footprint) {
    corners.push_back(OnGroundPlane(Eigen::Vector2d(pose.x, pose.y) + R_OBase * c_Base,
                                    ground_point_O, ground_normal_O));
  }
  return corners;
}

std::vector<ApproachCandidate> ApproachCandidates(
    const Pose2d& now, const Eigen::Vector3d& p_OPoi_O, const ReachModel& reach,
    const geometry::BaseLimits& limits, double max_drive_m, const ApproachOptions& options) {
  std::vector<ApproachCandidate> candidates;
  const double dz = p_OPoi_O.z() - reach.p_BaseC_Base.z();
  if (!(reach.radius_m > std::abs(dz))) return candidates;
  const double horizontal_reach = std::sqrt(reach.radius_m * reach.radius_m - dz * dz);
  const Eigen::Vector2d poi = p_OPoi_O.head<2>();
  const Eigen::Vector2d c_Base = reach.p_BaseC_Base.head<2>();
  const Eigen::Vector2d to_poi = poi - Eigen::Vector2d(now.x, now.y);
  const double face = to_poi.norm() > 1e-6 ? std::atan2(to_poi.y(), to_poi.x()) : now.yaw;
  const double mount_yaw = YawOf(reach.X_BaseB);
  struct Ranked {
    ApproachCandidate candidate;
    int fraction_rank;
  };
  std::vector<Ranked> ranked;
  for (int h = 0; h < options.headings; ++h) {
    const double heading = face - mount_yaw + 2 * M_PI * h / options.headings;
    for (int b = 0; b < options.bearings; ++b) {
      const double bearing =
          options.bearings == 1
              ? 0.0
              : -options.max_bearing_rad + 2 * options.max_bearing_rad * b / (options.bearings - 1);
      for (size_t f = 0; f < options.reach_fractions.size(); ++f) {
        const double d = options.reach_fractions[f] * horizontal_reach;
        const double direction = heading + mount_yaw + bearing;
        const Eigen::Vector2d centre =
            poi - d * Eigen::Vector2d(std::cos(direction), std::sin(direction));
        const Eigen::Vector2d base = centre - Rotate(heading, c_Base);
        const Pose2d pose{base.x(), base.y(), std::remainder(heading, 2 * M_PI)};
        const geometry::PlanarDrive drive(now, pose, limits);
        if (drive.distance_m() > max_drive_m) continue;
        ranked.push_back({{pose, drive.duration_s(), drive.distance_m()}, static_cast<int>(f)});
      }
    }
  }
  // Straight ahead or back with no turn at all: the cheapest drive, and one that sweeps only the
  // ground ahead (what the sensors see), never the unseen ground around the cart's sides.
  const Eigen::Vector2d forward(std::cos(now.yaw), std::sin(now.yaw));
  const double step = 0.05;
  for (double s = -max_drive_m; s <= max_drive_m; s += step) {
    const Pose2d pose{now.x + s * forward.x(), now.y + s * forward.y(), now.yaw};
    const Eigen::Vector2d centre = Eigen::Vector2d(pose.x, pose.y) + Rotate(pose.yaw, c_Base);
    const double d = (poi - centre).norm();
    if (d > options.straight_max_fraction * horizontal_reach ||
        d < options.straight_min_fraction * horizontal_reach) {
      continue;
    }
    const geometry::PlanarDrive drive(now, pose, limits);
    ranked.push_back({{pose, drive.duration_s(), drive.distance_m()}, 0});
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    if (a.candidate.drive_time_s != b.candidate.drive_time_s)
      return a.candidate.drive_time_s < b.candidate.drive_time_s;
    return a.fraction_rank < b.fraction_rank;
  });
  for (const Ranked& r : ranked) candidates.push_back(r.candidate);
  return candidates;
}

GroundMap::GroundMap(const std::vector<Eigen::Vector3d>& centers_O,
                     const Eigen::Vector3d& ground_point_O, const Eigen::Vector3d& ground_normal_O,
                     const ApproachOptions& options)
    : options_(options),
      ground_point_O_(ground_point_O),
      ground_normal_O_(ground_normal_O.normalized()) {
  const Eigen::Vector3d& n = ground_normal_O_;
  for (const Eigen::Vector3d& p : centers_O) {
    const Cell cell = CellOf(p.head<2>());
    seen_.insert(cell);
    const double height = n.dot(p - ground_point_O);
    if (height > options_.ground_clearance_m && height < options_.robot_height_m)
      obstacles_[cell].push_back(p);
  }
}

GroundMap::Cell GroundMap::CellOf(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor(p.x() / options_.cell_m)),
          static_cast<int>(std::floor(p.y() / options_.cell_m))};
}

Eigen::Vector3d GroundMap::OnGround(const Eigen::Vector2d& p) const {
  return OnGroundPlane(p, ground_point_O_, ground_normal_O_);
}

std::pair<GroundMap::Cell, GroundMap::Cell> GroundMap::CellRange(
    const std::vector<Eigen::Vector2d>& polygon, double margin_m) const {
  Eigen::Vector2d lo = polygon.front(), hi = polygon.front();
  for (const Eigen::Vector2d& p : polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {CellOf(lo - Eigen::Vector2d::Constant(margin_m)),
          CellOf(hi + Eigen::Vector2d::Constant(margin_m))};
}

Eigen::Vector2d GroundMap::CenterOf(const Cell& cell) const {
  return {(cell.first + 0.5) * options_.cell_m, (cell.second + 0.5) * options_.cell_m};
}

std::vector<GroundMap::Cell> GroundMap::Covered(
    const std::vector<std::vector<Eigen::Vector2d>>& polygons, double margin_m) const {
  std::vector<Cell> cells;
  absl::flat_hash_set<Cell> added;
  // A cell is covered when its centre lies within the margin plus half a cell's diagonal of a
  // polygon: every point of it the footprint could touch.
  const double reach = margin_m + options_.cell_m * M_SQRT1_2;
  for (const std::vector<Eigen::Vector2d>& polygon : polygons) {
    const auto [a, b] = CellRange(polygon, reach);
    for (int i = a.first; i <= b.first; ++i) {
      for (int j = a.second; j <= b.second; ++j) {
        const Cell cell{i, j};
        if (added.contains(cell) || !WithinMargin(polygon, CenterOf(cell), reach)) continue;
        added.insert(cell);
        cells.push_back(cell);
      }
    }
  }
  return cells;
}

void GroundMap::MarkStanding(const Pose2d& pose, const std::vector<Eigen::Vector2d>& footprint) {
  const std::vector<Eigen::Vector2d> standing = FootprintAt(pose, footprint);
  for (const Cell& cell : Covered({standing}, options_.margin_m + options_.near_field_m)) {
    seen_.insert(cell);
  }
  // Points where the robot stands are the robot itself (what the self-filter left of it: its
  // mast, seen by a sensor on it), never an obstacle to it.
  for (auto& [cell, points] : obstacles_) {
    std::erase_if(points, [&](const Eigen::Vector3d& p) {
      return WithinMargin(standing, p.head<2>(), options_.margin_m);
    });
  }
}

int GroundMap::AcceptBlind(const std::vector<Eigen::Vector3d>& looked_at_O, const Pose2d& pose,
                           const std::vector<Eigen::Vector2d>& footprint) {
  if (options_.blind_zone_m <= 0 || looked_at_O.empty()) return 0;
  const std::vector<Eigen::Vector2d> standing = FootprintAt(pose, footprint);
  const double reach = options_.margin_m + options_.blind_zone_m;
  int accepted = 0;
  for (const Eigen::Vector3d& p : looked_at_O) {
    const Cell cell = CellOf(p.head<2>());
    if (seen_.contains(cell) || !WithinMargin(standing, CenterOf(cell), reach)) continue;
    seen_.insert(cell);
    ++accepted;
  }
  return accepted;
}

std::string GroundMap::Verdict::Describe(const std::string& frame) const {
  switch (kind) {
    case Kind::kFree:
      return "free";
    case Kind::kBlocked:
      return absl::StrFormat("an obstacle in the map at (%.2f, %.2f, %.2f) m in %s", where_O.x(),
                             where_O.y(), where_O.z(), frame);
    case Kind::kUnknown:
      return absl::StrFormat("ground no sensor has seen at (%.2f, %.2f) m in %s", where_O.x(),
                             where_O.y(), frame);
  }
  return "";
}

std::vector<std::vector<Eigen::Vector2d>> GroundMap::Swept(
    const Pose2d& from, const Pose2d& to, const std::vector<Eigen::Vector2d>& footprint) const {
  const geometry::BaseLimits unit;  // any limits: only the path matters here.
  const geometry::PlanarDrive drive(from, to, unit);
  double radius = 0;
  for (const Eigen::Vector2d& corner : footprint) radius = std::max(radius, corner.norm());
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double heading = std::hypot(dx, dy) < 1e-3 ? from.yaw : std::atan2(dy, dx);
  const double turned = std::abs(std::remainder(heading - from.yaw, 2 * M_PI)) +
                        std::abs(std::remainder(to.yaw - heading, 2 * M_PI));
  // Poses half the margin (or a cell) apart, so the margin also covers between them.
  const double step = std::max(1e-3, std::min(options_.cell_m, options_.margin_m + 1e-3) / 2);
  // Uniform in time: a trapezoid's peak speed is at most twice its mean, hence the 2.
  const int samples =
      2 +
      static_cast<int>(std::ceil(2 * (drive.distance_m() + turned * std::max(radius, 0.1)) / step));
  std::vector<std::vector<Eigen::Vector2d>> polygons;
  polygons.reserve(samples);
  for (int k = 0; k < samples; ++k) {
    const double t = drive.duration_s() * k / (samples - 1);
    polygons.push_back(FootprintAt(drive.At(t).pose, footprint));
  }
  return polygons;
}

std::optional<Eigen::Vector3d> GroundMap::FirstObstacle(
    const std::vector<std::vector<Eigen::Vector2d>>& polygons, double margin_m) const {
  for (const std::vector<Eigen::Vector2d>& polygon : polygons) {
    const auto [a, b] = CellRange(polygon, margin_m);
    for (int i = a.first; i <= b.first; ++i) {
      for (int j = a.second; j <= b.second; ++j) {
        const auto it = obstacles_.find({i, j});
        if (it == obstacles_.end()) continue;
        for (const Eigen::Vector3d& p : it->second) {
          if (WithinMargin(polygon, p.head<2>(), margin_m)) return p;
        }
      }
    }
  }
  return std::nullopt;
}

GroundMap::Verdict GroundMap::Judge(const std::vector<std::vector<Eigen::Vector2d>>& polygons,
                                    double margin_m) const {
  if (std::optional<Eigen::Vector3d> obstacle = FirstObstacle(polygons, margin_m))
    return {.kind = Verdict::Kind::kBlocked, .where_O = *obstacle};
  for (const Cell& cell : Covered(polygons, margin_m)) {
    if (!seen_.contains(cell) && (!unseen_is_free_ || unseeable_.contains(cell)))
      return {.kind = Verdict::Kind::kUnknown, .where_O = OnGround(CenterOf(cell))};
  }
  return {.kind = Verdict::Kind::kFree};
}

GroundMap::Verdict GroundMap::CheckDrive(const Pose2d& from, const Pose2d& to,
                                         const std::vector<Eigen::Vector2d>& footprint) const {
  return Judge(Swept(from, to, footprint), options_.margin_m);
}

bool GroundMap::PlaceFree(const Pose2d& pose, const std::vector<Eigen::Vector2d>& shape,
                          double margin_m) const {
  return Judge({FootprintAt(pose, shape)}, margin_m).kind == Verdict::Kind::kFree;
}

std::optional<ApproachRoute> GroundMap::FreeRoute(const Pose2d& from, const Pose2d& goal,
                                                  const std::vector<Eigen::Vector2d>& footprint,
                                                  const geometry::BaseLimits& limits) const {
  const geometry::PlanarDrive direct(from, goal, limits);
  if (CheckDrive(from, goal, footprint).kind == Verdict::Kind::kFree)
    return ApproachRoute{{}, goal, direct.duration_s(), direct.distance_m()};
  struct Via {
    Pose2d pose;
    double time_s, distance_m;
  };
  std::vector<Via> vias;
  const double step = options_.via_step_m, extent = options_.via_extent_m;
  const Eigen::Vector2d lo = Eigen::Vector2d(std::min(from.x, goal.x), std::min(from.y, goal.y)) -
                             Eigen::Vector2d::Constant(extent);
  const Eigen::Vector2d hi = Eigen::Vector2d(std::max(from.x, goal.x), std::max(from.y, goal.y)) +
                             Eigen::Vector2d::Constant(extent);
  for (double x = lo.x(); x <= hi.x(); x += step) {
    for (double y = lo.y(); y <= hi.y(); y += step) {
      const double on = std::atan2(goal.y - y, goal.x - x);
      const Pose2d via{x, y, on};
      const geometry::PlanarDrive first(from, via, limits), second(via, goal, limits);
      vias.push_back({via, first.duration_s() + second.duration_s(),
                      first.distance_m() + second.distance_m()});
    }
  }
  std::sort(vias.begin(), vias.end(),
            [](const Via& a, const Via& b) { return a.time_s < b.time_s; });
  for (const Via& via : vias) {
    if (CheckDrive(from, via.pose, footprint).kind != Verdict::Kind::kFree) continue;
    if (CheckDrive(via.pose, goal, footprint).kind != Verdict::Kind::kFree) continue;
    return ApproachRoute{{via.pose}, goal, via.time_s, via.distance_m};
  }
  return LatticeRoute(*this, from, goal, footprint, limits, options_);
}

std::vector<Eigen::Vector3d> GroundMap::Unseen(
    const Pose2d& from, const ApproachRoute& route,
    const std::vector<Eigen::Vector2d>& footprint) const {
  std::vector<Pose2d> legs = route.via;  // each leg's end, the goal last.
  legs.push_back(route.goal);
  std::vector<std::vector<Eigen::Vector2d>> swept;
  Pose2d leg_start = from;
  for (const Pose2d& leg_end : legs) {
    for (auto& polygon : Swept(leg_start, leg_end, footprint)) swept.push_back(std::move(polygon));
    leg_start = leg_end;
  }
  std::vector<Eigen::Vector3d> unseen;
  for (const Cell& cell : Covered(swept, options_.margin_m)) {
    if (seen_.contains(cell)) continue;
    unseen.push_back(OnGround(CenterOf(cell)));
  }
  return unseen;
}

GroundMap GroundMap::Optimistic(const std::vector<Eigen::Vector3d>& looked_at_O) const {
  GroundMap optimistic = *this;
  optimistic.unseen_is_free_ = true;
  for (const Eigen::Vector3d& p : looked_at_O) optimistic.unseeable_.insert(CellOf(p.head<2>()));
  return optimistic;
}

}  // namespace designate::orchestration
