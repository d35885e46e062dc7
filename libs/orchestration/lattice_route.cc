#include "libs/orchestration/lattice_route.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <utility>

namespace designate::orchestration {
namespace {

using geometry::Pose2d;

constexpr int kHeadings = 8;  // 45 degrees apart; heading h points along (kDx[h], kDy[h]).
constexpr int kDx[kHeadings] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[kHeadings] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kFrom = -2;          // the parent of a pose linked straight from the start.
constexpr double kMaxPoses = 8e6;  // about 110 MB of search state.

// Lattice pose (i, j, h) is at origin + step * (i, j) with yaw h * 45 degrees.
class Lattice {
 public:
  Lattice(const Eigen::Vector2d& origin, double step, int nx, int ny)
      : origin_(origin), step_(step), nx_(nx), ny_(ny) {}
  int size() const { return nx_ * ny_ * kHeadings; }
  bool Contains(int i, int j) const { return i >= 0 && j >= 0 && i < nx_ && j < ny_; }
  int Index(int i, int j, int h) const { return (j * nx_ + i) * kHeadings + h; }
  int I(int index) const { return index / kHeadings % nx_; }
  int J(int index) const { return index / kHeadings / nx_; }
  int H(int index) const { return index % kHeadings; }
  Pose2d PoseOf(int index) const {
    return {origin_.x() + step_ * I(index), origin_.y() + step_ * J(index),
            std::remainder(H(index) * M_PI / 4, 2 * M_PI)};
  }

 private:
  Eigen::Vector2d origin_;
  double step_;
  int nx_, ny_;
};

}  // namespace

std::optional<ApproachRoute> LatticeRoute(const GroundMap& ground, const Pose2d& from,
                                          const Pose2d& goal,
                                          const std::vector<Eigen::Vector2d>& footprint,
                                          const geometry::BaseLimits& limits,
                                          const ApproachOptions& options) {
  const double step = options.lattice_step_m;
  const Eigen::Vector2d a(from.x, from.y), b(goal.x, goal.y);
  const Eigen::Vector2d lo = a.cwiseMin(b) - Eigen::Vector2d::Constant(options.via_extent_m);
  const Eigen::Vector2d hi = a.cwiseMax(b) + Eigen::Vector2d::Constant(options.via_extent_m);
  const double nx = std::ceil((hi.x() - lo.x()) / step) + 1;
  const double ny = std::ceil((hi.y() - lo.y()) / step) + 1;
  // A region too large to hold (a drive of hundreds of metres at 0.1 m): no lattice route.
  if (!(nx * ny * kHeadings <= kMaxPoses)) return std::nullopt;
  const Lattice lattice(lo, step, static_cast<int>(nx), static_cast<int>(ny));
  const auto free = [&](const Pose2d& p, const Pose2d& q) {
    return ground.CheckDrive(p, q, footprint).kind == GroundMap::Verdict::Kind::kFree;
  };
  // A lattice move is free without a drive's check when the places it joins are free with room
  // to spare: a forward move's poses lie within half the move (at most half a cell's diagonal)
  // of one of its ends, so each end is checked with the margin grown by that much; a turn in
  // place sweeps nothing outside the footprint's circumscribed disc, checked at each position.
  const double grown_margin = options.margin_m + step * M_SQRT1_2;
  double radius = 0;
  for (const Eigen::Vector2d& corner : footprint) radius = std::max(radius, corner.norm());
  std::vector<Eigen::Vector2d> disc;  // a 16-gon round the circumscribed circle.
  for (int k = 0; k < 16; ++k) {
    disc.push_back(radius / std::cos(M_PI / 16) *
                   Eigen::Vector2d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8)));
  }
  std::vector<int8_t> pose_free(lattice.size(), -1), turn_free(lattice.size() / kHeadings, -1);
  const auto may_stand = [&](int index) {
    if (pose_free[index] < 0)
      pose_free[index] = ground.PlaceFree(lattice.PoseOf(index), footprint, grown_margin);
    return pose_free[index] == 1;
  };
  const auto may_turn = [&](int index) {
    int8_t& known = turn_free[index / kHeadings];
    if (known < 0) known = ground.PlaceFree(lattice.PoseOf(index), disc, options.margin_m);
    return known == 1;
  };
  const double speed = limits.max_speed_mps, yaw_rate = limits.max_yaw_rate_rps;
  const auto heuristic = [&](const Pose2d& p) {
    return std::hypot(goal.x - p.x, goal.y - p.y) / speed;
  };

  std::vector<double> cost(lattice.size(), std::numeric_limits<double>::infinity());
  std::vector<int> parent(lattice.size(), -1);
  std::vector<bool> settled(lattice.size(), false);
  using Entry = std::pair<double, int>;  // (cost + heuristic, index)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const auto relax = [&](int index, double c, int from_index) {
    cost[index] = c;
    parent[index] = from_index;
    open.push({c + heuristic(lattice.PoseOf(index)), index});
  };
  // Onto the lattice: the grid points round the start, at the two headings either side of its yaw.
  const int i0 = static_cast<int>(std::floor((from.x - lo.x()) / step));
  const int j0 = static_cast<int>(std::floor((from.y - lo.y()) / step));
  const int h0 =
      static_cast<int>(std::floor(std::remainder(from.yaw, 2 * M_PI) / (M_PI / 4) + 8)) % 8;
  for (int i = i0; i <= i0 + 1; ++i) {
    for (int j = j0; j <= j0 + 1; ++j) {
      for (int h : {h0, (h0 + 1) % kHeadings}) {
        if (!lattice.Contains(i, j)) continue;
        const int index = lattice.Index(i, j, h);
        const Pose2d p = lattice.PoseOf(index);
        if (free(from, p)) relax(index, geometry::PlanarDrive(from, p, limits).duration_s(), kFrom);
      }
    }
  }
  int found = -1;
  for (int expansions = 0; !open.empty() && expansions < options.lattice_max_expansions;) {
    const int index = open.top().second;
    open.pop();
    if (settled[index]) continue;
    settled[index] = true;
    ++expansions;
    const Pose2d p = lattice.PoseOf(index);
    if (std::hypot(goal.x - p.x, goal.y - p.y) <= 1.5 * step && free(p, goal)) {
      found = index;
      break;
    }
    const int i = lattice.I(index), j = lattice.J(index), h = lattice.H(index);
    const int ahead =
        lattice.Contains(i + kDx[h], j + kDy[h]) ? lattice.Index(i + kDx[h], j + kDy[h], h) : -1;
    const double turn_s = M_PI / 4 / yaw_rate;
    const std::pair<int, double> moves[] = {
        {ahead, step * std::hypot(kDx[h], kDy[h]) / speed},
        {lattice.Index(i, j, (h + 1) % kHeadings), turn_s},
        {lattice.Index(i, j, (h + kHeadings - 1) % kHeadings), turn_s}};
    // Near the start the base may stand closer to an obstacle than the grown margin allows:
    // there a move the quick checks refuse gets the drive's own check.
    const bool near_start = std::hypot(p.x - from.x, p.y - from.y) < radius;
    const bool here_free = may_stand(index);
    for (const auto& [next, move_cost] : moves) {
      if (next < 0 || settled[next] || cost[index] + move_cost >= cost[next]) continue;
      const bool move_free = next == ahead ? here_free && may_stand(next) : may_turn(index);
      if (move_free || (near_start && free(p, lattice.PoseOf(next))))
        relax(next, cost[index] + move_cost, index);
    }
  }
  if (found < 0) return std::nullopt;

  // The lattice path, from the start to the goal; each step a free move.
  std::vector<Pose2d> path = {goal};
  for (int index = found; index != kFrom; index = parent[index])
    path.push_back(lattice.PoseOf(index));
  path.push_back(from);
  std::reverse(path.begin(), path.end());
  // Shortened: from each via, the farthest pose in a row that one free drive reaches.
  ApproachRoute route{.goal = goal};
  Pose2d at = from;
  for (size_t k = 0; k + 1 < path.size();) {
    size_t next = k + 1;  // free: a lattice move, or a link checked above.
    while (next + 1 < path.size() && free(at, path[next + 1])) ++next;
    const geometry::PlanarDrive leg(at, path[next], limits);
    route.drive_time_s += leg.duration_s();
    route.distance_m += leg.distance_m();
    at = path[next];
    if (next + 1 < path.size()) route.via.push_back(at);
    k = next;
  }
  return route;
}

}  // namespace designate::orchestration
