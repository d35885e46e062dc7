#include "libs/kinematics/path_timing.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "libs/kinematics/path_planner.h"

namespace designate::kinematics {
namespace {

// Times shorter than this apart are one point of the trajectory.
constexpr double kSameTimeS = 1e-9;

// One run of corners between two stops, timed: segment k runs from corners[first + k] at the
// constant velocity v[k] for T[k] seconds between the centres of its end blends; blend i (at
// corners[first + i], i = 0..m for m segments) lasts blend[i] seconds centred on the moment the
// two segments' lines meet there. The run starts at rest at its first corner and ends at rest at
// its last: the end blends join a segment to zero velocity, along the segment.
struct RunTiming {
  std::vector<double> T;
  std::vector<Eigen::VectorXd> v;
  std::vector<double> blend;
};

// The shortest blend that turns `v_in` into `v_out` within the acceleration limit.
double BlendDuration(const Eigen::VectorXd& v_in, const Eigen::VectorXd& v_out, double a_max) {
  return (v_out - v_in).cwiseAbs().maxCoeff() / a_max;
}

void Velocities(const std::vector<Eigen::VectorXd>& corners, size_t first, double a_max,
                RunTiming* run) {
  const size_t m = run->T.size();
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(corners[first].size());
  for (size_t k = 0; k < m; ++k) {
    run->v[k] = (corners[first + k + 1] - corners[first + k]) / run->T[k];
  }
  for (size_t i = 0; i <= m; ++i) {
    run->blend[i] = BlendDuration(i == 0 ? rest : run->v[i - 1], i == m ? rest : run->v[i], a_max);
  }
}

// Segments at the joints' velocity limits, then lengthened where two blends would overlap
// (slower segments need shorter blends), until none do. A lengthened segment only slows, so
// every blend stays bounded while the segments grow; nullopt if that takes over kMaxRounds
// rounds (a single segment needs none).
std::optional<RunTiming> TimeRun(const ArmKinematics& arm,
                                 const std::vector<Eigen::VectorXd>& corners, size_t first,
                                 size_t last, double a_max) {
  constexpr int kMaxRounds = 10000;
  const size_t m = last - first;
  RunTiming run{std::vector<double>(m), std::vector<Eigen::VectorXd>(m),
                std::vector<double>(m + 1)};
  for (size_t k = 0; k < m; ++k) {
    const Eigen::VectorXd step = (corners[first + k + 1] - corners[first + k]).cwiseAbs();
    run.T[k] = std::max(kSameTimeS, step.cwiseQuotient(arm.velocity_limit()).maxCoeff());
    // Alone, from rest to rest, a segment takes at least this: its two blends then just meet.
    if (m == 1) run.T[k] = std::max(run.T[k], std::sqrt(step.maxCoeff() / a_max));
  }
  for (int round = 0; round < kMaxRounds; ++round) {
    Velocities(corners, first, a_max, &run);
    bool overlapping = false;
    for (size_t k = 0; k < m; ++k) {
      const double needed = 0.5 * (run.blend[k] + run.blend[k + 1]);
      if (needed <= run.T[k] * (1 + 1e-12)) continue;
      overlapping = true;
      run.T[k] *= std::max(1.001, std::sqrt(needed / run.T[k]));
    }
    if (!overlapping) return run;
  }
  return std::nullopt;
}

// Drops the points after the first `size`.
void Truncate(TimedPath* path, size_t size) {
  path->waypoints.resize(size);
  path->times_s.resize(size);
  path->velocities.resize(size);
}

void Append(TimedPath* path, const Eigen::VectorXd& q, double t, const Eigen::VectorXd& v) {
  if (!path->times_s.empty() && t <= path->times_s.back() + kSameTimeS) return;
  path->waypoints.push_back(q);
  path->times_s.push_back(t);
  path->velocities.push_back(v);
}

// Blend i of a run as samples from its start to its end: position and velocity of the parabola
// at evenly spaced times, close enough that the chords between samples stay within
// `max_chord_error` of it (a chord of a parabola of acceleration a over h is off by a h^2 / 8).
void SampleBlend(const Eigen::VectorXd& corner, const Eigen::VectorXd& v_in,
                 const Eigen::VectorXd& v_out, double duration, double center_s,
                 double max_chord_error, TimedPath* out) {
  if (duration <= kSameTimeS) {
    Append(out, corner, center_s, v_out);
    return;
  }
  const Eigen::VectorXd a = (v_out - v_in) / duration;
  const double a_max = a.cwiseAbs().maxCoeff();
  const double h_max = a_max > 0 ? std::sqrt(8 * max_chord_error / a_max) : duration;
  const int steps = std::max(2, static_cast<int>(std::ceil(duration / h_max)));
  const Eigen::VectorXd entry = corner - 0.5 * duration * v_in;
  for (int s = 0; s <= steps; ++s) {
    const double u = duration * s / steps;
    Append(out, entry + u * v_in + 0.5 * u * u * a, center_s - 0.5 * duration + u, v_in + u * a);
  }
}

// The run's trajectory from `t0_s` (when it starts at rest at its first corner): every blend's
// samples, the end blends' along their segments. The run's points are then checked as a
// polyline, chords and straight parts alike, by the function CheckPath uses: a chord along a
// segment checks other states of it than the planner did, and the padded geometry may touch at
// one of those. Returns an interior corner to stop at (the one whose blend is nearest in time to
// the first invalid chord), or 0 when the run is free. A run of one segment whose samples fail is
// sent as the planner's segment alone, its two corners.
size_t SampleRun(const std::vector<Eigen::VectorXd>& corners, size_t first, const RunTiming& run,
                 double t0_s, const CollisionChecker& checker, const BlendOptions& options,
                 TimedPath* out) {
  const size_t m = run.T.size();
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(corners[first].size());
  const size_t run_start = out->waypoints.size() - 1;  // the run's first corner, at rest.
  std::vector<double> centers_s(m + 1);
  centers_s[0] = t0_s + 0.5 * run.blend[0];
  for (size_t i = 1; i <= m; ++i) centers_s[i] = centers_s[i - 1] + run.T[i - 1];
  for (size_t i = 0; i <= m; ++i) {
    SampleBlend(corners[first + i], i == 0 ? rest : run.v[i - 1], i == m ? rest : run.v[i],
                run.blend[i], centers_s[i], options.max_chord_error, out);
  }
  const std::vector<Eigen::VectorXd> polyline(out->waypoints.begin() + run_start,
                                              out->waypoints.end());
  const auto invalid = FindInvalidWaypoint(checker, polyline, options.max_step_m);
  if (!invalid) return 0;
  if (m == 1) {
    const double end_s = out->times_s.back();
    Truncate(out, run_start + 1);
    Append(out, corners[first + 1], end_s, rest);
    return 0;
  }
  const double t = out->times_s[run_start + invalid->first];
  size_t nearest = 1;
  for (size_t i = 2; i < m; ++i) {
    if (std::abs(centers_s[i] - t) < std::abs(centers_s[nearest] - t)) nearest = i;
  }
  return first + nearest;
}

}  // namespace

BlendedPath BlendCorners(const ArmKinematics& arm, const CollisionChecker& checker,
                         const std::vector<Eigen::VectorXd>& corners, const BlendOptions& options) {
  BlendedPath result;
  if (corners.empty()) return result;
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(corners.front().size());
  Append(&result.path, corners.front(), 0.0, rest);
  if (corners.size() == 1) return result;
  std::vector<size_t> stops;  // sorted; the arm is at rest at each.
  for (size_t i = 0; i < corners.size(); ++i) {
    if (i == 0 || i + 1 == corners.size() || options.stop_at_every_corner) stops.push_back(i);
  }
  result.stops = static_cast<int>(stops.size()) - 2;
  size_t run = 0;  // stops[run] is where the run being timed starts.
  while (run + 1 < stops.size()) {
    const size_t first = stops[run], last = stops[run + 1];
    const std::optional<RunTiming> timing =
        TimeRun(arm, corners, first, last, options.acceleration_limit);
    const size_t kept = result.path.waypoints.size();  // up to the run's first corner.
    // A run with no timing stops at its first interior corner (and so, run by run, at all).
    const size_t blocked = timing ? SampleRun(corners, first, *timing, result.path.times_s.back(),
                                              checker, options, &result.path)
                                  : first + 1;
    if (blocked != 0) {  // stop there, and time this run again as two.
      Truncate(&result.path, kept);
      stops.insert(stops.begin() + static_cast<std::ptrdiff_t>(run) + 1, blocked);
      ++result.stops;
      continue;
    }
    ++run;
  }
  return result;
}

}  // namespace designate::kinematics
