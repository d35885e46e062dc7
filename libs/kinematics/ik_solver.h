#pragma once

// Inverse kinematics for any serial arm loaded at runtime (SPEC "Inverse kinematics"): a 6D pose
// mode, a 5D mode (tool position plus the X_E direction, pitch about X_E free) whose solutions
// are kept only within a pitch tolerance of the desired pitch, and AUTO (6D, then 5D when 6D has
// no solution). All distinct solutions within joint limits are enumerated, then ordered by the
// SPEC's joint distance to the current configuration.
//
// Method: damped least squares (Levenberg-Marquardt, Nocedal & Wright, "Numerical Optimization",
// ch. 10) on the pose error, projected onto the joint limits, from the current configuration and
// then from seeded random restarts. Enumeration stops when `stall_restarts` restarts in a row
// found nothing new, at `max_restarts`, or at the deadline. Solutions are distinct when they differ
// by more than `distinct_tolerance` (whole turns of a revolute joint are the same configuration;
// each solution is reported at the turn nearest the current joints). Where the task leaves
// freedom (a 7-DoF arm in 6D, any arm in 5D) solutions form a continuum, and a kept solution must
// differ from every other by `spread_distance`, giving a finite, spread sample of the self-motion.
//
// Closed forms: where the arm has one (closed_form_ik.h), it gives the solutions and the damped
// least squares only polishes them to the tolerances; a seven-joint arm is solved with its held
// joint at the current value and at `locked_joint_samples` values across its range, a 5D target
// as 6D targets turned about the tool's X axis, every 2.5 degrees within the pitch tolerance. An
// exhaustive closed form that finds nothing is the answer (OUT_OF_RANGE); otherwise the numerical
// enumeration runs as before.
//
// Thread safety: Solve() is const and keeps its state local; one solver may serve many threads.

#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "libs/kinematics/arm_kinematics.h"
#include "libs/kinematics/closed_form_ik.h"

namespace designate::kinematics {

enum class IkMode { kAuto, kPose6D, kPositionDirection5D };

const char* IkModeName(IkMode mode);  // "AUTO", "6D", "5D"

struct IkOptions {
  IkMode mode = IkMode::kAuto;
  double pitch_tolerance_rad = 10.0 * 3.14159265358979323846 / 180.0;  // 5D culling.
  double position_tolerance_m = 1e-6;
  double orientation_tolerance_rad = 1e-6;
  int max_iterations = 100;  // per restart.
  int max_restarts = 400;
  int stall_restarts = 100;          // stop after this many restarts in a row found nothing new.
  int max_solutions = 0;             // stop once this many are found; 0 = all.
  double distinct_tolerance = 1e-3;  // rad or m, per joint.
  double spread_distance = 0.25;     // SPEC distance between samples of a continuum.
  uint32_t seed = 1;                 // random restarts are reproducible.
  bool use_closed_form = true;       // false: the numerical enumeration alone.
  int locked_joint_samples = 8;      // seven joints: values of the held joint besides the current.

  /// INVALID_ARGUMENT naming the first bad option.
  absl::Status Validate() const;
};

struct IkRequest {
  Eigen::Isometry3d X_BTool = Eigen::Isometry3d::Identity();  // target tool pose in B.
  double desired_pitch_rad = 0.0;  // 5D: solutions farther than the tolerance are culled.
  Eigen::VectorXd q_current;       // arm joints now, in ArmKinematics order.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct IkSolution {
  Eigen::VectorXd q;    // within limits, at the turn nearest q_current.
  double distance = 0;  // SPEC distance from q_current.
};

struct IkResult {
  std::vector<IkSolution> solutions;  // nearest to q_current first; never empty on success.
  IkMode mode_used = IkMode::kPose6D;
  int restarts = 0;          // seeds tried, over all modes.
  bool complete = true;      // false when the deadline cut the enumeration short.
  bool closed_form = false;  // the solutions came from the arm's closed form.
};

class IkSolver {
 public:
  /// Looks for the arm's closed form (a few microseconds to classify, a fraction of a
  /// millisecond to check).
  explicit IkSolver(ArmKinematics arm);

  const ArmKinematics& arm() const { return arm_; }
  /// The arm's closed form, or null.
  const ClosedFormIk* closed_form() const { return closed_form_.get(); }
  /// What the closed form is, or why the arm has none: for logs and LoadRobot replies.
  const std::string& closed_form_summary() const { return closed_form_summary_; }

  /// INVALID_ARGUMENT for bad options, a q_current of the wrong size or with NaN, a target that
  /// is not finite. OUT_OF_RANGE when no solution exists, saying how far the closest attempt was.
  /// DEADLINE_EXCEEDED when the deadline passed before any solution was found.
  absl::StatusOr<IkResult> Solve(const IkRequest& request, const IkOptions& options = {}) const;

 private:
  struct Attempt;
  class SolutionSet;
  /// Closed-form solutions into *set; true when the closed form is exhaustive for this mode.
  bool SolveClosedForm(const IkRequest& request, const IkOptions& options, IkMode mode,
                       Attempt* closest, SolutionSet* set) const;
  IkResult SolveMode(const IkRequest& request, const IkOptions& options, IkMode mode,
                     Attempt* closest) const;
  bool Converge(const IkRequest& request, const IkOptions& options, IkMode mode, Eigen::VectorXd* q,
                Attempt* closest) const;

  ArmKinematics arm_;
  std::shared_ptr<const ClosedFormIk> closed_form_;  // shared: IkSolver stays cheap to copy.
  std::string closed_form_summary_;
};

}  // namespace designate::kinematics
