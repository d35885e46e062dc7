// Planning benchmark: collision-checked paths for the shared arms among random clutter, several
// OMPL planners on the same scenes in one run. Prints a table; asserts nothing.
//   build/bin/planning_benchmark [scenes per robot, default 50] [long budget s, default 30] [robot]
//
// A scene: 6 boxes of occupied voxels (5 cm voxels, boxes 10-25 cm a side) at random places
// inside the arm's workspace sphere, none within 25 cm of the base; start and goal are random
// collision-free configurations within the limits. Each planner gets 5 s. Random clutter can wall
// the start off from the goal, where no planner can succeed: a scene every planner failed is
// given to RRTConnect again with the long budget, and a second table says how many found a path
// then, and each planner's success over the scenes known to have one.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "benchmarks/stats.h"
#include "libs/kinematics/path_planner.h"
#include "tests/kinematics/robots.h"

namespace designate::benchmarks {
namespace {

kinematics::Environment RandomClutter(const robot_model::WorkspaceSphere& sphere,
                                      std::mt19937& rng) {
  kinematics::Environment environment;
  environment.resolution_m = 0.05;
  std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.10, 0.25);
  for (int box = 0; box < 6; ++box) {
    Eigen::Vector3d center;
    do {
      center = sphere.p_BoC_B + sphere.radius * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    } while ((center - sphere.p_BoC_B).norm() > sphere.radius || center.norm() < 0.25 + 0.125);
    const Eigen::Vector3d half = 0.5 * Eigen::Vector3d(size(rng), size(rng), size(rng));
    for (double x = -half.x(); x <= half.x(); x += 0.05) {
      for (double y = -half.y(); y <= half.y(); y += 0.05) {
        for (double z = -half.z(); z <= half.z(); z += 0.05) {
          environment.voxel_centers_B.push_back(center + Eigen::Vector3d(x, y, z));
        }
      }
    }
  }
  return environment;
}

std::optional<Eigen::VectorXd> RandomValid(const kinematics::ArmKinematics& arm,
                                           const kinematics::CollisionChecker& checker,
                                           std::mt19937& rng) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const Eigen::VectorXd q = testing::RandomArmPositions(arm, rng);
    if (checker.IsValid(q)) return q;
  }
  return std::nullopt;
}

const std::vector<std::string> kPlanners = {"RRTConnect", "BKPIECE1", "RRT"};

struct Solvable {
  std::string robot;
  int scenes = 0, failed_by_all = 0, solved_long = 0;
  std::vector<int> successes;  // per planner, as in the first table.
};

Solvable Benchmark(const testing::ArmCase& arm_case, int scenes, double long_budget_s) {
  const testing::LoadedArm loaded = testing::LoadArm(arm_case);
  const robot_model::WorkspaceSphere sphere =
      *robot_model::CalcWorkspaceSphere(loaded.model, loaded.chain);
  const std::vector<std::string>& planners = kPlanners;
  std::vector<std::vector<double>> times(planners.size());
  std::vector<int> successes(planners.size(), 0), timeouts(planners.size(), 0);
  std::vector<double> waypoints(planners.size(), 0), durations(planners.size(), 0);
  std::mt19937 rng(42);
  int used = 0;
  Solvable solvable;
  for (int scene = 0; scene < scenes; ++scene) {
    const kinematics::Environment clutter = RandomClutter(sphere, rng);
    auto checker = kinematics::CollisionChecker::Create(loaded.model, loaded.chain, loaded.arm,
                                                        loaded.model.DefaultPositions(), clutter);
    if (!checker.ok()) continue;
    const auto start = RandomValid(loaded.arm, **checker, rng);
    const auto goal = RandomValid(loaded.arm, **checker, rng);
    if (!start || !goal) continue;
    ++used;
    bool any = false;
    for (size_t p = 0; p < planners.size(); ++p) {
      kinematics::PlannerOptions options;
      options.planner = planners[p];
      options.max_planning_time_s = 5.0;
      const auto began = std::chrono::steady_clock::now();
      absl::StatusOr<kinematics::PlanResult> result =
          kinematics::PlanPath(loaded.arm, **checker, *start, *goal, options);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      if (result.ok() && result->outcome == kinematics::PlanOutcome::kExact) {
        any = true;
        ++successes[p];
        times[p].push_back(seconds);
        waypoints[p] += result->path.waypoints.size();
        durations[p] += result->path.times_s.back();
      } else {
        ++timeouts[p];
        if (std::getenv("DESIGNATE_PLAN_DEBUG") != nullptr) {
          std::fprintf(stderr, "%s %s scene %d: %s\n", arm_case.urdf.c_str(), planners[p].c_str(),
                       scene,
                       result.ok() ? (std::string(kinematics::PlanOutcomeName(result->outcome)) +
                                      " " + result->message)
                                         .c_str()
                                   : result.status().ToString().c_str());
        }
      }
    }
    if (!any) {
      ++solvable.failed_by_all;
      kinematics::PlannerOptions options;
      options.max_planning_time_s = long_budget_s;
      const auto result = kinematics::PlanPath(loaded.arm, **checker, *start, *goal, options);
      solvable.solved_long += result.ok() && result->outcome == kinematics::PlanOutcome::kExact;
    }
  }
  const std::string robot = arm_case.urdf.substr(0, arm_case.urdf.find_first_of("_."));
  for (size_t p = 0; p < planners.size(); ++p) {
    const double n = std::max(1, successes[p]);
    std::printf("| %-8s | %-10s | %6d | %6.1f%% | %9.3f | %9.3f | %9.1f | %10.2f |\n",
                robot.c_str(), planners[p].c_str(), used, 100.0 * successes[p] / std::max(1, used),
                bench::Quantile(times[p], 0.5), bench::Quantile(times[p], 0.95), waypoints[p] / n,
                durations[p] / n);
  }
  solvable.robot = robot;
  solvable.scenes = used;
  solvable.successes = successes;
  return solvable;
}

void PrintSolvable(const std::vector<Solvable>& rows, const std::vector<std::string>& planners,
                   double long_budget_s) {
  std::printf(
      "\nScenes every planner failed at 5 s, given to RRTConnect for %.0f s; success over the "
      "scenes known to have a path (found by some planner)\n\n",
      long_budget_s);
  std::printf("| robot    | scenes | failed by all | path in %.0f s | known to have a path |",
              long_budget_s);
  for (const std::string& planner : planners) std::printf(" %s |", planner.c_str());
  std::printf("\n|---|---|---|---|---|");
  for (size_t p = 0; p < planners.size(); ++p) std::printf("---|");
  std::printf("\n");
  for (const Solvable& row : rows) {
    const int known = row.scenes - row.failed_by_all + row.solved_long;
    std::printf("| %-8s | %6d | %13d | %11d | %20d |", row.robot.c_str(), row.scenes,
                row.failed_by_all, row.solved_long, known);
    for (int successes : row.successes) {
      std::printf(" %5.1f%% |", 100.0 * successes / std::max(1, known));
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace designate::benchmarks

int main(int argc, char** argv) {
  const int scenes = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
  const double long_budget_s = argc > 2 ? std::max(1.0, std::atof(argv[2])) : 30.0;
  const std::string only = argc > 3 ? argv[3] : "";  // one robot, e.g. ur5 (for profiling).
  std::printf(
      "Planning among random clutter (6 voxel boxes per scene, 5 s per planner, segments "
      "checked at 1 cm)\n\n");
  std::printf(
      "| robot    | planner    | scenes | success | median s  | p95 s     | waypoints | path s     "
      "|\n");
  std::printf(
      "|----------|------------|--------|---------|-----------|-----------|-----------|------------"
      "|\n");
  std::vector<designate::benchmarks::Solvable> solvable;
  for (const auto& arm_case : designate::testing::SharedArms()) {
    if (!only.empty() && arm_case.urdf.rfind(only, 0) != 0) continue;
    solvable.push_back(designate::benchmarks::Benchmark(arm_case, scenes, long_budget_s));
  }
  designate::benchmarks::PrintSolvable(solvable, designate::benchmarks::kPlanners, long_budget_s);
  return 0;
}
