#include "libs/kinematics/path_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <mutex>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "libs/geometry/guarded.h"

namespace designate::kinematics {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::map<std::string, PlannerFactory>& Planners() {
  static const auto* planners = new std::map<std::string, PlannerFactory>{
      {"RRTConnect", [](const auto& si) { return std::make_shared<og::RRTConnect>(si); }},
      {"RRT", [](const auto& si) { return std::make_shared<og::RRT>(si); }},
      {"RRTstar", [](const auto& si) { return std::make_shared<og::RRTstar>(si); }},
      {"PRM", [](const auto& si) { return std::make_shared<og::PRM>(si); }},
      {"KPIECE1", [](const auto& si) { return std::make_shared<og::KPIECE1>(si); }},
      {"BKPIECE1", [](const auto& si) { return std::make_shared<og::BKPIECE1>(si); }},
      {"LBKPIECE1", [](const auto& si) { return std::make_shared<og::LBKPIECE1>(si); }},
      {"EST", [](const auto& si) { return std::make_shared<og::EST>(si); }},
      {"SBL", [](const auto& si) { return std::make_shared<og::SBL>(si); }},
  };
  return *planners;
}

Eigen::VectorXd ToEigen(const ob::State* state, int n) {
  const double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Map<const Eigen::VectorXd>(values, n);
}

/// States on the segment from a to b (b included, a not), spaced so no link point moves more than
/// max_step_m between two of them.
int StepsOn(const CollisionChecker& checker, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
            double max_step_m) {
  return std::max(1, static_cast<int>(std::ceil(checker.MotionBound(b - a) / max_step_m)));
}

/// The first state on the segment from a to b (a excluded) that is invalid, walking from a, and
/// the fraction of the segment before it. For planners that extend to the last valid state.
std::optional<Contact> FindFirstContactOnSegment(const CollisionChecker& checker,
                                                 const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                                 double max_step_m, double* last_valid_fraction) {
  const int steps = StepsOn(checker, a, b, max_step_m);
  for (int k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    if (std::optional<Contact> contact = checker.FindContact(a + t * (b - a))) {
      *last_valid_fraction = static_cast<double>(k - 1) / steps;
      return contact;
    }
  }
  return std::nullopt;
}

/// Some invalid state on the segment from a to b (a excluded), checking b and then the midpoints
/// of ever finer halves: the same states as walking from a, but a segment through an obstacle is
/// usually refused after a few checks instead of after all those before the obstacle.
std::optional<Contact> FindContactOnSegment(const CollisionChecker& checker,
                                            const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                            double max_step_m) {
  const int steps = StepsOn(checker, a, b, max_step_m);
  if (std::optional<Contact> contact = checker.FindContact(b)) return contact;
  std::deque<std::pair<int, int>> halves = {{0, steps}};
  while (!halves.empty()) {
    const auto [low, high] = halves.front();
    halves.pop_front();
    if (high - low < 2) continue;
    const int middle = (low + high) / 2;
    const double t = static_cast<double>(middle) / steps;
    if (std::optional<Contact> contact = checker.FindContact(a + t * (b - a))) return contact;
    halves.push_back({low, middle});
    halves.push_back({middle, high});
  }
  return std::nullopt;
}

/// The segments one plan has found free, by their end states (exactly: the same ends give the
/// same checked states), so a segment the search or a shortcut checked is not checked again when
/// the simplified path is checked whole. Not thread-safe: one plan's, like its OMPL setup.
class FreeSegments {
 public:
  FreeSegments(const CollisionChecker& checker, int n, double max_step_m)
      : checker_(checker), n_(n), max_step_m_(max_step_m) {}

  /// Whether the segment from a to b (a excluded) is free at max_step_m.
  bool IsFree(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    std::vector<double> key = KeyOf(a, b);
    if (free_.contains(key)) return true;
    if (FindContactOnSegment(checker_, a, b, max_step_m_)) return false;
    Remember(std::move(key));
    return true;
  }

  /// IsFree, walking from a when it must check: when the segment is not free,
  /// `*last_valid_fraction` is the share of it before the first invalid state (for planners that
  /// extend to the last valid state).
  bool IsFreeFromStart(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                       double* last_valid_fraction) {
    std::vector<double> key = KeyOf(a, b);
    if (free_.contains(key)) return true;
    if (FindFirstContactOnSegment(checker_, a, b, max_step_m_, last_valid_fraction)) return false;
    Remember(std::move(key));
    return true;
  }

  /// Whether every segment of the path is free (its first state is the plan's start, checked).
  bool PathIsFree(const og::PathGeometric& path) {
    for (std::size_t i = 1; i < path.getStateCount(); ++i) {
      if (!IsFree(ToEigen(path.getState(i - 1), n_), ToEigen(path.getState(i), n_))) return false;
    }
    return true;
  }

 private:
  // A long search checks a motion for every extension it tries: beyond this many segments
  // (about 20 MB for seven joints) no more are remembered; later ones are only checked.
  static constexpr std::size_t kMaxRemembered = 1 << 17;

  static std::vector<double> KeyOf(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    std::vector<double> key(a.data(), a.data() + a.size());
    key.insert(key.end(), b.data(), b.data() + b.size());
    return key;
  }

  void Remember(std::vector<double> key) {
    if (free_.size() < kMaxRemembered) free_.insert(std::move(key));
  }

  const CollisionChecker& checker_;
  int n_;
  double max_step_m_;
  absl::flat_hash_set<std::vector<double>> free_;
};

class DenseMotionValidator final : public ob::MotionValidator {
 public:
  DenseMotionValidator(const ob::SpaceInformationPtr& si, FreeSegments* free_segments, int n)
      : ob::MotionValidator(si), free_segments_(free_segments), n_(n) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    return free_segments_->IsFree(ToEigen(s1, n_), ToEigen(s2, n_));
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    double fraction = 1.0;
    const bool valid = free_segments_->IsFreeFromStart(ToEigen(s1, n_), ToEigen(s2, n_), &fraction);
    if (!valid) {
      if (last_valid.first != nullptr) {
        si_->getStateSpace()->interpolate(s1, s2, fraction, last_valid.first);
      }
      last_valid.second = fraction;
    }
    return valid;
  }

 private:
  FreeSegments* free_segments_;
  int n_;
};

/// A joint-space problem from q_start to q_goal with our validity and segment checks.
std::unique_ptr<og::SimpleSetup> MakeSetup(
    const ArmKinematics& arm, const CollisionChecker& checker, const Eigen::VectorXd& q_start,
    const Eigen::VectorXd& q_goal, const PlannerOptions& options, FreeSegments* free_segments) {
  const int n = arm.num_joints();
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int i = 0; i < n; ++i) {
    // A continuous joint may turn a full turn either way from where it starts.
    bounds.setLow(i, arm.is_continuous(i) ? q_start[i] - 2 * M_PI : arm.lower()[i]);
    bounds.setHigh(i, arm.is_continuous(i) ? q_start[i] + 2 * M_PI : arm.upper()[i]);
  }
  space->setBounds(bounds);
  auto setup = std::make_unique<og::SimpleSetup>(space);
  const ob::SpaceInformationPtr& si = setup->getSpaceInformation();
  setup->setStateValidityChecker(
      [&checker, n](const ob::State* state) { return checker.IsValid(ToEigen(state, n)); });
  si->setMotionValidator(std::make_shared<DenseMotionValidator>(si, free_segments, n));
  setup->setPlanner(Planners().at(options.planner)(si));
  if (!options.refine_until_budget) {
    // Every finite cost satisfies an infinite threshold: an anytime planner ends at its first path.
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    setup->setOptimizationObjective(objective);
  }
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < n; ++i) {
    start[i] = q_start[i];
    goal[i] = q_goal[i];
  }
  setup->setStartAndGoalStates(start, goal);
  return setup;
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool SameStates(const ob::SpaceInformation& si, const og::PathGeometric& a,
                const og::PathGeometric& b) {
  if (a.getStateCount() != b.getStateCount()) return false;
  for (std::size_t i = 0; i < a.getStateCount(); ++i) {
    if (!si.equalStates(a.getState(i), b.getState(i))) return false;
  }
  return true;
}

/// Shortens the path by rounds of vertex reduction and shortcutting while a round gains at least
/// kWorthwhileGain of its length, within `budget_s`. (OMPL's own simplify keeps going while any
/// round changes anything, which on a cluttered scene spends the whole budget on millimetres.)
/// A round whose path fails `passes` (our dense check of the whole path) is undone: a shortcut
/// starts at a state between two checked ones, and the pieces it leaves of the old segments are
/// then sampled afresh, where the padded geometry may touch.
/// True when the path left has passed `passes` (so it need not be checked again).
bool Simplify(const ob::SpaceInformationPtr& si, og::PathGeometric* path,
              const ob::PlannerTerminationCondition& ptc,
              const std::function<bool(const og::PathGeometric&)>& passes) {
  constexpr double kWorthwhileGain = 0.01;
  constexpr int kMaxRounds = 10;
  og::PathSimplifier simplifier(si);
  double length = path->length();
  bool checked = false;
  for (int round = 0; round < kMaxRounds && !ptc; ++round) {
    const og::PathGeometric before = *path;
    simplifier.reduceVertices(*path);
    if (!ptc) simplifier.shortcutPath(*path);
    if (checked && SameStates(*si, *path, before)) break;  // nothing gained; checked already.
    if (!passes(*path)) {
      *path = before;  // the previous round's path, which passed, or OMPL's.
      break;
    }
    checked = true;
    const double shorter = path->length();
    if (length - shorter < kWorthwhileGain * length) break;
    length = shorter;
  }
  return checked;
}

/// OMPL's condition for a search or a simplification: `budget_s` spent, or the caller cancelled.
ob::PlannerTerminationCondition Until(double budget_s, const PlanTermination& termination) {
  const ob::PlannerTerminationCondition timed = ob::timedPlannerTerminationCondition(budget_s);
  if (!termination.cancelled) return timed;
  return ob::plannerOrTerminationCondition(
      timed, ob::PlannerTerminationCondition(termination.cancelled, PlanTermination::kCancelPollS));
}

/// The path q_start, via..., q_goal in OMPL's terms.
og::PathGeometric PathThrough(const ob::SpaceInformationPtr& si, const Eigen::VectorXd& q_start,
                              const std::vector<Eigen::VectorXd>& via,
                              const Eigen::VectorXd& q_goal) {
  og::PathGeometric path(si);
  ob::State* state = si->allocState();
  auto append = [&](const Eigen::VectorXd& q) {
    double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int i = 0; i < q.size(); ++i) values[i] = q[i];
    path.append(state);  // copies the state.
  };
  append(q_start);
  for (const Eigen::VectorXd& q : via) append(q);
  append(q_goal);
  si->freeState(state);
  return path;
}

/// The first hint whose path, q_start then the hint's waypoints then q_goal, is free: its index
/// (and the path in `*path`), or -1. A hint of the wrong size or not finite is passed over; one
/// outside the limits fails its check.
int FirstFreeHint(const ob::SpaceInformationPtr& si,
                  const std::vector<std::vector<Eigen::VectorXd>>& hints,
                  const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                  FreeSegments* free_segments, og::PathGeometric* path) {
  for (size_t h = 0; h < hints.size(); ++h) {
    const std::vector<Eigen::VectorXd>& via = hints[h];
    const bool usable = !via.empty() && std::all_of(via.begin(), via.end(), [&](const auto& q) {
      return q.size() == q_start.size() && q.allFinite();
    });
    if (!usable) continue;
    og::PathGeometric through = PathThrough(si, q_start, via, q_goal);
    if (free_segments->PathIsFree(through)) {
      *path = std::move(through);
      return static_cast<int>(h);
    }
  }
  return -1;
}

void QuietOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

}  // namespace

absl::Status PlannerOptions::Validate() const {
  if (!Planners().contains(planner)) {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown planner '", planner,
                     "' (RRTConnect, RRT, RRTstar, PRM, KPIECE1, BKPIECE1, LBKPIECE1, EST, SBL)"));
  }
  if (!std::isfinite(max_planning_time_s) || max_planning_time_s <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_planning_time_s must be > 0, got ", max_planning_time_s));
  }
  if (!std::isfinite(max_step_m) || max_step_m <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("max_step_m must be > 0, got ", max_step_m));
  }
  if (!std::isfinite(acceleration_limit) || acceleration_limit <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("acceleration_limit must be > 0, got ", acceleration_limit));
  }
  return absl::OkStatus();
}

std::optional<std::pair<int, Contact>> FindInvalidWaypoint(const CollisionChecker& checker,
                                                           const std::vector<Eigen::VectorXd>& path,
                                                           double max_step_m) {
  for (size_t i = 0; i < path.size(); ++i) {
    std::optional<Contact> contact =
        i == 0 ? checker.FindContact(path[0])
               : FindContactOnSegment(checker, path[i - 1], path[i], max_step_m);
    if (contact) return std::make_pair(static_cast<int>(i), *contact);
  }
  return std::nullopt;
}

namespace {
// Joint distance (rad or m) under which two waypoints count as one.
constexpr double kRepeatTolerance = 1e-9;
}  // namespace

static absl::StatusOr<PlanResult> PlanPathUnguarded(const ArmKinematics& arm,
                                                    const CollisionChecker& checker,
                                                    const Eigen::VectorXd& q_start,
                                                    const Eigen::VectorXd& q_goal,
                                                    const PlannerOptions& options,
                                                    const PlanTermination& termination) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  const int n = arm.num_joints();
  if (q_start.size() != n || q_goal.size() != n || !q_start.allFinite() || !q_goal.allFinite()) {
    return absl::InvalidArgumentError(
        absl::StrCat("start and goal must be ", n, " finite joint positions"));
  }
  if (options.max_step_m > 2 * checker.padding_m() + 1e-12) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_step_m ", options.max_step_m, " exceeds twice the collision padding (",
        checker.padding_m(), " m): the geometry between checked states would not be covered"));
  }
  PlanResult result;
  if (std::optional<Contact> contact = checker.FindContact(q_start)) {
    result.outcome = PlanOutcome::kInvalidStart;
    result.message = absl::StrCat("start is not valid: ", contact->Describe());
    return result;
  }
  if (std::optional<Contact> contact = checker.FindContact(q_goal)) {
    result.outcome = PlanOutcome::kInvalidGoal;
    result.message = absl::StrCat("goal is not valid: ", contact->Describe());
    return result;
  }
  const double budget_s =
      std::min(options.max_planning_time_s,
               std::chrono::duration<double>(termination.deadline - Clock::now()).count());
  const Clock::time_point started = Clock::now();
  result.deadline_bound = budget_s < options.max_planning_time_s;
  result.cancelled = termination.Cancelled();
  if (budget_s <= 0 || result.cancelled) {
    result.outcome = PlanOutcome::kTimeout;
    return result;
  }
  std::vector<Eigen::VectorXd> waypoints;
  bool checked = false;  // the simplified path passed the whole-path check.
  if (!FindContactOnSegment(checker, q_start, q_goal, options.max_step_m)) {
    waypoints = {q_start, q_goal};  // the straight joint-space segment is free: nothing to search.
    result.direct = true;
  } else {
    QuietOmpl();
    FreeSegments free_segments(checker, n, options.max_step_m);
    std::unique_ptr<og::SimpleSetup> setup =
        MakeSetup(arm, checker, q_start, q_goal, options, &free_segments);
    const ob::SpaceInformationPtr& si = setup->getSpaceInformation();
    auto hinted = std::make_shared<og::PathGeometric>(si);
    result.via_hint =
        FirstFreeHint(si, options.via_hints, q_start, q_goal, &free_segments, hinted.get());
    if (result.via_hint >= 0) {
      setup->getProblemDefinition()->addSolutionPath(hinted);
    } else {
      const ob::PlannerStatus status = setup->solve(Until(budget_s, termination));
      result.cancelled = termination.Cancelled();
      if (status != ob::PlannerStatus::EXACT_SOLUTION || result.cancelled) {
        result.outcome = status == ob::PlannerStatus::APPROXIMATE_SOLUTION && !result.cancelled
                             ? PlanOutcome::kApproximate
                             : PlanOutcome::kTimeout;
        result.message =
            absl::StrCat("no exact path within ", budget_s, " s (OMPL: ", status.asString(), ")");
        result.planning_time_s = SecondsSince(started);
        return result;
      }
    }
    og::PathGeometric& path = setup->getSolutionPath();
    if (options.simplify) {
      auto passes = [&](const og::PathGeometric& candidate) {
        return free_segments.PathIsFree(candidate);
      };
      checked = Simplify(si, &path, Until(budget_s - SecondsSince(started), termination), passes);
      if (termination.Cancelled()) {
        result.outcome = PlanOutcome::kTimeout;
        result.cancelled = true;
        result.planning_time_s = SecondsSince(started);
        return result;
      }
    }
    for (const ob::State* state : path.getStates()) {
      waypoints.push_back(ToEigen(state, n));
    }
  }
  // A path may repeat a state (OMPL's repeats the start when the goal holds it; the direct one
  // when start and goal are one): repeated waypoints would take no time, and a trajectory's times
  // must increase, so a repeat is dropped.
  for (Eigen::VectorXd& q : waypoints) {
    const bool repeat = !result.corners.empty() &&
                        (q - result.corners.back()).cwiseAbs().maxCoeff() < kRepeatTolerance;
    if (!repeat) result.corners.push_back(std::move(q));
  }
  // OMPL's path is checked again whole, unless the simplifier's last round just did (the direct
  // one was just checked, by the same function). Dropping repeats changes no segment.
  if (auto invalid = result.direct || checked
                         ? std::nullopt
                         : FindInvalidWaypoint(checker, result.corners, options.max_step_m)) {
    return absl::InternalError(absl::StrCat("the planned path failed its final check at waypoint ",
                                            invalid->first, ": ", invalid->second.Describe()));
  }
  BlendedPath timed = BlendCorners(arm, checker, result.corners,
                                   {.acceleration_limit = options.acceleration_limit,
                                    .max_step_m = options.max_step_m,
                                    .stop_at_every_corner = !options.blend_corners});
  result.path = std::move(timed.path);
  result.stops = timed.stops;
  result.outcome = PlanOutcome::kExact;
  result.planning_time_s = SecondsSince(started);
  return result;
}

absl::StatusOr<PlanResult> PlanPath(const ArmKinematics& arm, const CollisionChecker& checker,
                                    const Eigen::VectorXd& q_start, const Eigen::VectorXd& q_goal,
                                    const PlannerOptions& options,
                                    const PlanTermination& termination) {
  return geometry::Guarded("OMPL", [&] {
    return PlanPathUnguarded(arm, checker, q_start, q_goal, options, termination);
  });
}

}  // namespace designate::kinematics
