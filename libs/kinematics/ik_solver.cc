#include "libs/kinematics/ik_solver.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "absl/strings/str_cat.h"
#include "libs/geometry/angles.h"
#include "libs/geometry/rigid_transform.h"
#include "libs/kinematics/goal_pose.h"

namespace designate::kinematics {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// Residual e (target minus current) and, with J given, the residual's Jacobian rows adjusted
/// for the mode: 6D uses the rotation vector of R_target R^T; 5D the X axis difference x_d - x.
struct Residual {
  Vector6d e;
  double position_error = 0;
  double orientation_error = 0;  // rad: rotation angle (6D) or X axis angle (5D).
};

Residual CalcResidual(const Eigen::Isometry3d& X_target, const Eigen::Isometry3d& X, IkMode mode,
                      Jacobian* J) {
  Residual r;
  r.e.head<3>() = X_target.translation() - X.translation();
  r.position_error = r.e.head<3>().norm();
  if (mode == IkMode::kPose6D) {
    const Eigen::AngleAxisd error(X_target.linear() * X.linear().transpose());
    r.e.tail<3>() = error.angle() * error.axis();
    r.orientation_error = std::abs(error.angle());
  } else {
    const Eigen::Vector3d x = X.linear().col(0), x_target = X_target.linear().col(0);
    r.e.tail<3>() = x_target - x;
    r.orientation_error = std::atan2(x.cross(x_target).norm(), x.dot(x_target));
    if (J != nullptr) J->bottomRows<3>() = -Skew(x) * J->bottomRows<3>();
  }
  return r;
}

}  // namespace

IkSolver::IkSolver(ArmKinematics arm) : arm_(std::move(arm)) {
  absl::StatusOr<ClosedFormIk> closed_form = ClosedFormIk::Create(arm_);
  if (closed_form.ok()) {
    closed_form_summary_ = absl::StrCat("closed form: ", closed_form->description());
    closed_form_ = std::make_shared<const ClosedFormIk>(*std::move(closed_form));
  } else {
    closed_form_summary_ = absl::StrCat("numerical only: ", closed_form.status().message());
  }
}

const char* IkModeName(IkMode mode) {
  switch (mode) {
    case IkMode::kAuto:
      return "AUTO";
    case IkMode::kPose6D:
      return "6D";
    case IkMode::kPositionDirection5D:
      return "5D";
  }
  return "?";
}

absl::Status IkOptions::Validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(pitch_tolerance_rad)) {
    return absl::InvalidArgumentError(
        absl::StrCat("pitch_tolerance_rad must be > 0, got ", pitch_tolerance_rad));
  }
  if (!positive(position_tolerance_m) || !positive(orientation_tolerance_rad)) {
    return absl::InvalidArgumentError("position and orientation tolerances must be > 0");
  }
  if (max_iterations < 1 || max_restarts < 1 || stall_restarts < 1 || max_solutions < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "iteration and restart counts must be >= 1 and max_solutions >= 0, got max_iterations ",
        max_iterations, ", max_restarts ", max_restarts, ", stall_restarts ", stall_restarts,
        ", max_solutions ", max_solutions));
  }
  if (locked_joint_samples < 0 || locked_joint_samples > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("locked_joint_samples must be in [0, 1000], got ", locked_joint_samples));
  }
  if (!positive(distinct_tolerance) || !positive(spread_distance)) {
    return absl::InvalidArgumentError("distinct_tolerance and spread_distance must be > 0");
  }
  return absl::OkStatus();
}

/// What the best failed attempts got to, for the OUT_OF_RANGE message.
struct IkSolver::Attempt {
  double position_error = std::numeric_limits<double>::infinity();
  double orientation_error = std::numeric_limits<double>::infinity();
  int missed_pitch = 0;  // 5D solutions culled for their pitch.
  double smallest_pitch_miss = std::numeric_limits<double>::infinity();  // rad.
  bool pitch_unreachable = false;  // 5D: no tool orientation with the target's X has the pitch.
  int outside_limits = 0;          // converged, but outside the joint limits at every turn.
  int closed_form_solves = 0;      // modes the closed form was asked for.
  int closed_form_candidates = 0;
};

bool IkSolver::Converge(const IkRequest& request, const IkOptions& options, IkMode mode,
                        Eigen::VectorXd* q, Attempt* closest) const {
  const int n = arm_.num_joints();
  Eigen::Isometry3d X;
  Jacobian J(6, n);
  arm_.CalcToolPoseAndJacobian(*q, &X, &J);
  Residual r = CalcResidual(request.X_BTool, X, mode, &J);
  Eigen::MatrixXd A(n, n), damped(n, n);
  Eigen::VectorXd g(n), candidate(n);
  double lambda = 1e-3;
  // Residual norms of the last iterations: a run that has not halved its error in kWindow steps
  // is in a local minimum or sliding along a limit, and a fresh restart is cheaper.
  constexpr int kWindow = 10;
  std::array<double, kWindow> history;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const double error = r.e.norm();
    if (iteration >= kWindow && error > 0.5 * history[iteration % kWindow]) return false;
    history[iteration % kWindow] = error;
    if (r.position_error + r.orientation_error <
        closest->position_error + closest->orientation_error) {
      closest->position_error = r.position_error;
      closest->orientation_error = r.orientation_error;
    }
    if (r.position_error <= options.position_tolerance_m &&
        r.orientation_error <= options.orientation_tolerance_rad) {
      return true;
    }
    A.noalias() = J.transpose() * J;
    g.noalias() = J.transpose() * r.e;
    bool improved = false;
    while (!improved && lambda < 1e8) {
      damped = A;
      damped.diagonal().array() += lambda;
      candidate = *q + damped.ldlt().solve(g);
      for (int i = 0; i < n; ++i) {
        candidate[i] = arm_.is_continuous(i)
                           ? geometry::WrapToPi(candidate[i])
                           : std::clamp(candidate[i], arm_.lower()[i], arm_.upper()[i]);
      }
      // Only the pose for a trial step; the Jacobian once a step is taken.
      const Residual trial =
          CalcResidual(request.X_BTool, arm_.CalcToolPose(candidate), mode, nullptr);
      if (trial.e.squaredNorm() < r.e.squaredNorm()) {
        q->swap(candidate);
        arm_.CalcToolPoseAndJacobian(*q, &X, &J);
        r = CalcResidual(request.X_BTool, X, mode, &J);
        lambda = std::max(lambda * 0.1, 1e-9);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) return false;  // stuck in a local minimum or against a limit.
  }
  return r.position_error <= options.position_tolerance_m &&
         r.orientation_error <= options.orientation_tolerance_rad;
}

/// The distinct in-limit solutions found so far, each at the turn nearest q_current.
class IkSolver::SolutionSet {
 public:
  SolutionSet(const IkSolver& solver, const IkRequest& request, const IkOptions& options,
              IkMode mode, Attempt* closest)
      : arm_(solver.arm_),
        request_(request),
        options_(options),
        mode_(mode),
        closest_(closest),
        continuum_(mode == IkMode::kPose6D ? arm_.num_joints() > 6 : arm_.num_joints() > 5) {}

  /// Keeps q when the set is not full and q is within limits, within the pitch tolerance (5D)
  /// and new; true if kept. `at_nearest_turn`: the caller already turned q to the turn nearest
  /// q_current and found it within the limits.
  bool Add(Eigen::VectorXd q, bool at_nearest_turn = false) {
    if (full()) return false;
    if (!at_nearest_turn) q = arm_.NearestEquivalent(q, request_.q_current);
    if (!arm_.WithinLimits(q)) {
      ++closest_->outside_limits;
      return false;
    }
    if (mode_ == IkMode::kPositionDirection5D) {
      const double pitch_miss = std::abs(
          geometry::WrapToPi(PitchOf(arm_.CalcToolPose(q).linear()) - request_.desired_pitch_rad));
      if (pitch_miss > options_.pitch_tolerance_rad) {
        ++closest_->missed_pitch;
        closest_->smallest_pitch_miss = std::min(closest_->smallest_pitch_miss, pitch_miss);
        return false;
      }
    }
    const bool known = std::any_of(found_.begin(), found_.end(), [&](const Eigen::VectorXd& f) {
      return continuum_ ? arm_.Distance(f, q) < options_.spread_distance
                        : arm_.SameConfiguration(f, q, options_.distinct_tolerance);
    });
    if (known) return false;
    found_.push_back(std::move(q));
    return true;
  }

  bool empty() const { return found_.empty(); }

  bool full() const {
    return options_.max_solutions > 0 && static_cast<int>(found_.size()) >= options_.max_solutions;
  }

  /// The solutions, nearest to q_current first.
  std::vector<IkSolution> Sorted() const {
    std::vector<IkSolution> out;
    for (const Eigen::VectorXd& q : found_) {
      out.push_back({q, arm_.Distance(request_.q_current, q)});
    }
    std::sort(out.begin(), out.end(),
              [](const IkSolution& a, const IkSolution& b) { return a.distance < b.distance; });
    return out;
  }

 private:
  const ArmKinematics& arm_;
  const IkRequest& request_;
  const IkOptions& options_;
  IkMode mode_;
  Attempt* closest_;
  bool continuum_;
  std::vector<Eigen::VectorXd> found_;
};

bool IkSolver::SolveClosedForm(const IkRequest& request, const IkOptions& options, IkMode mode,
                               Attempt* closest, SolutionSet* set) const {
  // 6D: the target itself. 5D: the target turned about its own X axis, every 2.5 degrees, where
  // the turned pose's pitch is within the tolerance (the tool's X axis and position stay).
  std::vector<Eigen::Isometry3d> targets;
  if (mode == IkMode::kPose6D) {
    targets.push_back(request.X_BTool);
  } else {
    constexpr int kTurns = 144;
    for (int i = 0; i < kTurns; ++i) {
      const double turn = (i % 2 == 0 ? 1 : -1) * ((i + 1) / 2) * (2 * std::numbers::pi / kTurns);
      Eigen::Isometry3d X = request.X_BTool;
      X.linear() = X.linear() * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitX());
      const double miss =
          std::abs(geometry::WrapToPi(PitchOf(X.linear()) - request.desired_pitch_rad));
      if (miss <= options.pitch_tolerance_rad) {
        targets.push_back(X);
      } else {
        closest->smallest_pitch_miss = std::min(closest->smallest_pitch_miss, miss);
      }
    }
    // No turn about X gives the pitch (an X axis near vertical keeps Z near level).
    closest->pitch_unreachable = targets.empty();
  }
  // A held joint: the current value, then locked_joint_samples values across its range; when
  // those find nothing, eight times as many before the numerical search takes over.
  const int k = closed_form_->locked_joint();
  std::vector<std::vector<double>> passes = {{0.0}};
  if (k >= 0) {
    const double lo = std::isfinite(arm_.lower()[k]) ? arm_.lower()[k] : -std::numbers::pi;
    const double hi = std::isfinite(arm_.upper()[k]) ? arm_.upper()[k] : std::numbers::pi;
    auto spread = [&](int count) {
      std::vector<double> values;
      for (int i = 0; i < count; ++i) values.push_back(lo + (i + 0.5) * (hi - lo) / count);
      return values;
    };
    passes = {spread(options.locked_joint_samples), spread(8 * options.locked_joint_samples)};
    passes[0].insert(passes[0].begin(), request.q_current[k]);
  }
  ++closest->closed_form_solves;
  std::vector<Eigen::VectorXd> candidates;
  for (const std::vector<double>& held : passes) {
    if (!set->empty()) break;
    for (const Eigen::Isometry3d& X_BTool : targets) {
      IkRequest target = request;
      target.X_BTool = X_BTool;
      for (double value : held) {
        if (set->full() || std::chrono::steady_clock::now() >= request.deadline) return false;
        candidates.clear();
        closed_form_->Solve(X_BTool, value, &candidates);
        closest->closed_form_candidates += static_cast<int>(candidates.size());
        for (Eigen::VectorXd& q : candidates) {
          // Limits first: they are cheap and most candidates of a tightly limited arm fail them.
          q = arm_.NearestEquivalent(q, request.q_current);
          if (!arm_.WithinLimits(q, 1e-6)) {
            ++closest->outside_limits;
            continue;
          }
          // Exact up to rounding; the polish settles a search's near double roots.
          const Residual r = CalcResidual(X_BTool, arm_.CalcToolPose(q), IkMode::kPose6D, nullptr);
          const bool exact = r.position_error <= options.position_tolerance_m &&
                             r.orientation_error <= options.orientation_tolerance_rad;
          if (exact) {
            set->Add(std::move(q), /*at_nearest_turn=*/true);
          } else if (Converge(target, options, IkMode::kPose6D, &q, closest)) {
            set->Add(std::move(q));  // the polish may have moved it.
          }
        }
      }
    }
  }
  return closed_form_->exhaustive();
}

IkResult IkSolver::SolveMode(const IkRequest& request, const IkOptions& options, IkMode mode,
                             Attempt* closest) const {
  IkResult result;
  result.mode_used = mode;
  SolutionSet set(*this, request, options, mode, closest);
  if (closed_form_ != nullptr && options.use_closed_form) {
    if (std::chrono::steady_clock::now() >= request.deadline) {
      result.complete = false;
      return result;
    }
    const bool exhaustive = SolveClosedForm(request, options, mode, closest, &set);
    result.solutions = set.Sorted();
    result.closed_form = !result.solutions.empty();
    if (!result.solutions.empty() || exhaustive) return result;
  }
  std::mt19937 rng(options.seed);  // seeding it costs about as much as a closed-form solve.
  int stalled = 0;
  while (result.restarts < options.max_restarts && stalled < options.stall_restarts &&
         !set.full()) {
    if (std::chrono::steady_clock::now() >= request.deadline) {
      result.complete = false;
      break;
    }
    Eigen::VectorXd q = result.restarts == 0 ? request.q_current : arm_.RandomPositions(rng);
    ++result.restarts;
    ++stalled;
    if (!Converge(request, options, mode, &q, closest)) continue;
    if (set.Add(std::move(q))) stalled = 0;
  }
  result.solutions = set.Sorted();
  return result;
}

absl::StatusOr<IkResult> IkSolver::Solve(const IkRequest& request, const IkOptions& options) const {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  if (request.q_current.size() != arm_.num_joints() || !request.q_current.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "current joints must be ", arm_.num_joints(), " finite values, got ",
        request.q_current.size(), request.q_current.allFinite() ? "" : " with NaN or infinity"));
  }
  if (!geometry::IsFinite(request.X_BTool) || !std::isfinite(request.desired_pitch_rad)) {
    return absl::InvalidArgumentError("IK target pose or pitch is not finite");
  }
  Attempt closest_6d, closest_5d;
  IkResult result;
  int restarts = 0;
  for (IkMode mode : {IkMode::kPose6D, IkMode::kPositionDirection5D}) {
    if (options.mode != IkMode::kAuto && options.mode != mode) continue;
    result = SolveMode(request, options, mode, mode == IkMode::kPose6D ? &closest_6d : &closest_5d);
    restarts += result.restarts;
    if (!result.solutions.empty()) break;
  }
  result.restarts = restarts;
  if (!result.solutions.empty()) return result;
  if (!result.complete) {
    return absl::DeadlineExceededError(
        absl::StrCat("IK found no solution before the deadline (", restarts, " restarts)"));
  }
  std::string detail;
  if (closest_6d.closed_form_solves + closest_5d.closed_form_solves > 0) {
    const int candidates = closest_6d.closed_form_candidates + closest_5d.closed_form_candidates;
    const int outside = closest_6d.outside_limits + closest_5d.outside_limits;
    absl::StrAppend(&detail, "; closed form (", closed_form_->description(), "): ",
                    candidates == 0 ? "the arm's geometry cannot reach the target"
                                    : absl::StrCat(candidates, " candidate solutions, ", outside,
                                                   " of them outside the joint limits"));
  }
  if (std::isfinite(closest_6d.position_error)) {
    absl::StrAppend(&detail, "; 6D: the closest attempt was ", closest_6d.position_error, " m and ",
                    closest_6d.orientation_error, " rad from the target pose");
  }
  if (closest_5d.pitch_unreachable) {
    absl::StrAppend(&detail,
                    "; 5D: no tool orientation with the target's X axis has the desired pitch (the "
                    "closest misses it by ",
                    closest_5d.smallest_pitch_miss, " rad, tolerance ", options.pitch_tolerance_rad,
                    ")");
  } else if (closest_5d.missed_pitch > 0) {
    absl::StrAppend(&detail, "; 5D: ", closest_5d.missed_pitch,
                    " solutions reached the position and X axis but missed the pitch by at least ",
                    closest_5d.smallest_pitch_miss, " rad (tolerance ", options.pitch_tolerance_rad,
                    ")");
  } else if (std::isfinite(closest_5d.position_error)) {
    absl::StrAppend(&detail, "; 5D: the closest attempt was ", closest_5d.position_error, " m and ",
                    closest_5d.orientation_error, " rad (X axis) from the target");
  }
  return absl::OutOfRangeError(absl::StrCat("no IK solution within joint limits (mode ",
                                            IkModeName(options.mode), ", ", restarts, " restarts)",
                                            detail));
}

}  // namespace designate::kinematics
