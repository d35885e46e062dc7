// IK benchmark: our solver against KDL's ChainIkSolverPos_LMA and ChainIkSolverPos_NR_JL on the
// same random reachable poses of every shared arm, in one run. Prints a table; asserts nothing.
//   build/bin/ik_benchmark [poses per robot, default 1000] [robot, e.g. kuka] [closed]
// A robot name runs only that arm; "closed" only the closed-form rows (for profiling them).
//
// Success: the returned joints put the tool within 1e-5 m and 1e-4 rad of the target and lie
// within the joint limits. "closed form, all" enumerates every distinct solution through the
// arm's closed form (what the designation pipeline uses), "closed form, first" stops at the
// first; "locked joint, all" (seven-joint arms) keeps the held joint at its current value, on
// targets reachable so, and returns every solution there; "numerical, all" is our damped least
// squares enumeration alone. "KDL LMA x30" is what
// an integrator would do with KDL: LMA from the seed, then from up to 29 random restarts, until
// an answer within the limits. KDL NR_JL runs once from the seed.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <random>
#include <string>
#include <vector>

#include "benchmarks/kdl_chain.h"
#include "benchmarks/stats.h"
#include "libs/geometry/rigid_transform.h"
#include "libs/kinematics/ik_solver.h"
#include "tests/kinematics/robots.h"

namespace designate::benchmarks {
namespace {

using Clock = std::chrono::steady_clock;

struct Outcome {
  bool success = false;
  double micros = 0;
  int solutions = 0;
};

struct Row {
  std::string robot, solver;
  std::vector<Outcome> outcomes;
};

Eigen::Isometry3d FromKdl(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()[r] = F.p[r];
  }
  return X;
}

bool Reaches(const kinematics::ArmKinematics& arm, const Eigen::VectorXd& q,
             const Eigen::Isometry3d& target) {
  if (!arm.WithinLimits(q, 1e-9)) return false;
  const Eigen::Isometry3d X = arm.CalcToolPose(q);
  return (X.translation() - target.translation()).norm() <= 1e-5 &&
         geometry::RotationDistance(X.linear(), target.linear()) <= 1e-4;
}

void Print(const Row& row) {
  std::vector<double> times;
  int successes = 0;
  double solutions = 0;
  for (const Outcome& o : row.outcomes) {
    times.push_back(o.micros);
    successes += o.success;
    solutions += o.solutions;
  }
  std::printf("| %-10s | %-18s | %6.1f%% | %10.0f | %10.0f | %9.2f |\n", row.robot.c_str(),
              row.solver.c_str(), 100.0 * successes / row.outcomes.size(),
              bench::Quantile(times, 0.5), bench::Quantile(times, 0.99),
              solutions / row.outcomes.size());
}

KDL::JntArray ToJnt(const Eigen::VectorXd& q) {
  KDL::JntArray out(q.size());
  for (int i = 0; i < q.size(); ++i) out(i) = q[i];
  return out;
}

Eigen::VectorXd FromJnt(const KDL::JntArray& q) {
  Eigen::VectorXd out(q.rows());
  for (unsigned i = 0; i < q.rows(); ++i) out[i] = q(i);
  return out;
}

template <typename Solve>
Outcome Time(Solve&& solve) {
  const Clock::time_point start = Clock::now();
  Outcome outcome = solve();
  outcome.micros = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  return outcome;
}

void Benchmark(const testing::ArmCase& arm_case, int poses, bool closed_only) {
  const testing::LoadedArm loaded = testing::LoadArm(arm_case);
  const kinematics::ArmKinematics& arm = loaded.arm;
  const kinematics::IkSolver solver(arm);
  absl::StatusOr<KDL::Chain> chain = ToKdlChain(loaded.model, loaded.chain);
  if (!chain.ok()) {
    std::printf("| %-10s | KDL chain: %s |\n", arm_case.urdf.c_str(),
                chain.status().ToString().c_str());
    return;
  }
  KDL::JntArray q_min(arm.num_joints()), q_max(arm.num_joints());
  for (int i = 0; i < arm.num_joints(); ++i) {
    q_min(i) = std::isfinite(arm.lower()[i]) ? arm.lower()[i] : -2 * M_PI;
    q_max(i) = std::isfinite(arm.upper()[i]) ? arm.upper()[i] : 2 * M_PI;
  }
  KDL::ChainFkSolverPos_recursive fk(*chain);
  KDL::ChainIkSolverVel_pinv ik_vel(*chain);
  KDL::ChainIkSolverPos_NR_JL nr_jl(*chain, q_min, q_max, fk, ik_vel, 100, 1e-6);
  KDL::ChainIkSolverPos_LMA lma(*chain, 1e-6, 500);

  const std::string robot = arm_case.urdf.substr(0, arm_case.urdf.find_first_of("_."));
  Row first{robot, "closed form, first", {}}, all{robot, "closed form, all", {}},
      locked{robot, "locked joint, all", {}}, numeric{robot, "numerical, all", {}},
      kdl_lma{robot, "KDL LMA x30", {}}, kdl_nr{robot, "KDL NR_JL", {}};
  const int held = solver.closed_form() != nullptr ? solver.closed_form()->locked_joint() : -1;
  std::vector<std::string> structures;
  structures.push_back(robot + ": " + solver.closed_form_summary());
  std::mt19937 rng(1000);
  double worst_fk_mismatch = 0;
  for (int pose = 0; pose < poses; ++pose) {
    const Eigen::VectorXd q_target = testing::RandomArmPositions(arm, rng);
    const Eigen::VectorXd q_seed = testing::RandomArmPositions(arm, rng);
    const Eigen::Isometry3d target = arm.CalcToolPose(q_target);
    KDL::Frame kdl_target;
    fk.JntToCart(ToJnt(q_target), kdl_target);
    worst_fk_mismatch =
        std::max(worst_fk_mismatch, (FromKdl(kdl_target).matrix() - target.matrix()).norm());

    kinematics::IkRequest request;
    request.X_BTool = target;
    request.q_current = q_seed;
    kinematics::IkOptions options;
    options.mode = kinematics::IkMode::kPose6D;
    options.seed = pose + 1;
    for (Row* row : {&first, &all, &locked, &numeric}) {
      if (closed_only && row == &numeric) continue;
      if (row == &locked && held < 0) continue;
      options.max_solutions = row == &first ? 1 : 0;
      options.use_closed_form = row != &numeric;
      // Locked: the held joint stays where it is (the target is one it can reach from there), and
      // only that value is solved: the arm as a six-joint closed form, every solution.
      kinematics::IkOptions row_options = options;
      kinematics::IkRequest row_request = request;
      if (row == &locked) {
        row_options.locked_joint_samples = 0;
        row_request.q_current[held] = q_target[held];
      }
      // Only the solve is timed; checking every solution it returns (one FK each) is not.
      absl::StatusOr<kinematics::IkResult> result;
      Outcome o = Time([&] {
        result = solver.Solve(row_request, row_options);
        return Outcome{};
      });
      if (result.ok()) {
        o.solutions = static_cast<int>(result->solutions.size());
        o.success = std::all_of(result->solutions.begin(), result->solutions.end(),
                                [&](const auto& s) { return Reaches(arm, s.q, target); });
      }
      row->outcomes.push_back(o);
    }
    if (closed_only) continue;
    std::mt19937 restart_rng(pose + 1);
    kdl_lma.outcomes.push_back(Time([&] {
      KDL::JntArray q_out(arm.num_joints());
      Outcome o;
      Eigen::VectorXd q_start = q_seed;
      for (int attempt = 0; attempt < 30 && !o.success; ++attempt) {
        if (attempt > 0) q_start = testing::RandomArmPositions(arm, restart_rng);
        const int code = lma.CartToJnt(ToJnt(q_start), kdl_target, q_out);
        // LMA ignores limits: an answer counts at the turn of each joint nearest the limits.
        o.success =
            code >= 0 && Reaches(arm, arm.NearestEquivalent(FromJnt(q_out), q_seed), target);
      }
      o.solutions = o.success ? 1 : 0;
      return o;
    }));
    kdl_nr.outcomes.push_back(Time([&] {
      KDL::JntArray q_out(arm.num_joints());
      const int code = nr_jl.CartToJnt(ToJnt(q_seed), kdl_target, q_out);
      Outcome o;
      o.solutions = code >= 0 ? 1 : 0;
      o.success = code >= 0 && Reaches(arm, FromJnt(q_out), target);
      return o;
    }));
  }
  for (const Row* row : {&first, &all, &locked, &numeric, &kdl_lma, &kdl_nr}) {
    if (!row->outcomes.empty()) Print(*row);
  }
  for (const std::string& structure : structures)
    std::printf("|            | %s |\n", structure.c_str());
  if (worst_fk_mismatch > 1e-9) {
    std::printf("|            | warning: KDL and our FK differ by up to %g |\n", worst_fk_mismatch);
  }
}

}  // namespace
}  // namespace designate::benchmarks

int main(int argc, char** argv) {
  const int poses = argc > 1 ? std::max(1, std::atoi(argv[1])) : 1000;
  const std::string only = argc > 2 ? argv[2] : "";
  const bool closed_only = argc > 3 && std::string(argv[3]) == "closed";
  std::printf(
      "IK on %d random reachable poses per robot (6D; success = within 1e-5 m, 1e-4 rad "
      "and the joint limits)\n\n",
      poses);
  std::printf(
      "| robot      | solver             | success | median us  | p99 us     | solutions |\n");
  std::printf(
      "|------------|--------------------|---------|------------|------------|-----------|\n");
  for (const auto& arm_case : designate::testing::SharedArms()) {
    if (!only.empty() && arm_case.urdf.rfind(only, 0) != 0) continue;
    designate::benchmarks::Benchmark(arm_case, poses, closed_only);
  }
  return 0;
}
