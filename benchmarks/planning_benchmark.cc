// Planning benchmark: collision-checked paths for the shared arms among random clutter, several
// OMPL planners on the same scenes in one run. Prints a table; asserts nothing.
//   build/bin/planning_benchmark [scenes per robot, default 50] [long budget s, default 30] [robot]
//
// A scene: 6 boxes of occupied voxels (5 cm voxels, boxes 10-25 cm a side) at random places
// inside the arm's workspace sphere, none within 25 cm of the base; start and goal are random
// collision-free configurations within the limits. Each planner gets 5 s. Random clutter can wall
// the start off from the goal, where no planner can succeed: a scene every planner failed is
// given the long budget again with RRTConnect, PRM and SBL in turn, and a second table says how
// many found a path then, and each planner's success over the scenes known to have one. Then the
// same for scenes whose clutter is placed around a witness path, so that every one has a path
// (RandomWitness).

#include <algorithm>
#include <chrono>
#include <cmath>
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

constexpr int kBoxes = 6;

// One box of 5 cm voxels, 10-25 cm a side, somewhere in the workspace sphere but not within 25
// cm of the base.
std::vector<Eigen::Vector3d> RandomBox(const robot_model::WorkspaceSphere& sphere,
                                       std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.10, 0.25);
  Eigen::Vector3d center;
  do {
    center = sphere.p_BoC_B + sphere.radius * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  } while ((center - sphere.p_BoC_B).norm() > sphere.radius || center.norm() < 0.25 + 0.125);
  const Eigen::Vector3d half = 0.5 * Eigen::Vector3d(size(rng), size(rng), size(rng));
  std::vector<Eigen::Vector3d> voxels;
  for (double x = -half.x(); x <= half.x(); x += 0.05) {
    for (double y = -half.y(); y <= half.y(); y += 0.05) {
      for (double z = -half.z(); z <= half.z(); z += 0.05) {
        voxels.push_back(center + Eigen::Vector3d(x, y, z));
      }
    }
  }
  return voxels;
}

kinematics::Environment RandomClutter(const robot_model::WorkspaceSphere& sphere,
                                      std::mt19937& rng) {
  kinematics::Environment environment;
  environment.resolution_m = 0.05;
  for (int box = 0; box < kBoxes; ++box) {
    const std::vector<Eigen::Vector3d> voxels = RandomBox(sphere, rng);
    environment.voxel_centers_B.insert(environment.voxel_centers_B.end(), voxels.begin(),
                                       voxels.end());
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

// A path known to exist: start, a via configuration and the goal, joined by straight segments in
// joint space, free with the robot alone at every 2 mm of link motion (the planner checks every
// 1 cm). The clutter is then placed where it leaves every sample free.
struct Witness {
  Eigen::VectorXd start, goal;
  std::vector<Eigen::VectorXd> samples;  // in an order that meets a blocking box early.
};

bool AllValid(const kinematics::CollisionChecker& checker, const std::vector<Eigen::VectorXd>& qs) {
  return std::all_of(qs.begin(), qs.end(), [&](const auto& q) { return checker.IsValid(q); });
}

std::optional<Witness> RandomWitness(const kinematics::ArmKinematics& arm,
                                     const kinematics::CollisionChecker& alone, std::mt19937& rng) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const auto start = RandomValid(arm, alone, rng), via = RandomValid(arm, alone, rng),
               goal = RandomValid(arm, alone, rng);
    if (!start || !via || !goal) return std::nullopt;
    std::vector<Eigen::VectorXd> along;
    for (const auto& [a, b] : {std::pair(*start, *via), std::pair(*via, *goal)}) {
      const int steps = std::max(1, static_cast<int>(std::ceil(alone.MotionBound(b - a) / 0.002)));
      for (int k = 0; k <= steps; ++k) along.push_back(a + (b - a) * (double(k) / steps));
    }
    if (!AllValid(alone, along)) continue;
    Witness witness{.start = *start, .goal = *goal, .samples = {}};
    for (size_t stride = 64; stride > 0; stride /= 2) {  // every 64th, then the 32nds between...
      for (size_t i = 0; i < along.size(); i += stride) {
        if (stride == 64 || i % (2 * stride) != 0) witness.samples.push_back(along[i]);
      }
    }
    return witness;
  }
  return std::nullopt;
}

// Six random boxes as RandomClutter places them, each kept only if the witness stays free.
std::optional<kinematics::Environment> ClutterAround(const robot_model::WorkspaceSphere& sphere,
                                                     const testing::LoadedArm& loaded,
                                                     const kinematics::CollisionChecker& alone,
                                                     const Witness& witness, std::mt19937& rng) {
  kinematics::Environment environment;
  environment.resolution_m = 0.05;
  for (int box = 0; box < kBoxes; ++box) {
    bool placed = false;
    for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
      kinematics::Environment trial = environment;
      const std::vector<Eigen::Vector3d> voxels = RandomBox(sphere, rng);
      trial.voxel_centers_B.insert(trial.voxel_centers_B.end(), voxels.begin(), voxels.end());
      auto scene = alone.WithScene(loaded.model.DefaultPositions(), trial);
      if (scene.ok() && AllValid(**scene, witness.samples)) {
        environment = std::move(trial);
        placed = true;
      }
    }
    if (!placed) return std::nullopt;
  }
  return environment;
}

const std::vector<std::string> kPlanners = {"RRTConnect", "BKPIECE1", "RRT"};

struct Solvable {
  std::string robot;
  int scenes = 0, failed_by_all = 0, solved_long = 0;
  std::vector<int> successes;  // per planner, as in the first table.
};

enum class Scenes { kRandom, kAroundAWitness };

// How the path's corners were timed before blending (session 19 and earlier), for comparison:
// rest to rest, each segment a trapezoid a quarter of whose time accelerates and a quarter brakes.
double QuarterRuleSeconds(const kinematics::ArmKinematics& arm,
                          const std::vector<Eigen::VectorXd>& corners, double a_max) {
  constexpr double kAccelerating = 0.25;
  double total = 0;
  for (size_t i = 1; i < corners.size(); ++i) {
    double duration = 0;
    for (int j = 0; j < arm.num_joints(); ++j) {
      const double distance = std::abs(corners[i][j] - corners[i - 1][j]);
      duration = std::max(duration, distance / (arm.velocity_limit()[j] * (1 - kAccelerating)));
      duration =
          std::max(duration, std::sqrt(distance / (a_max * kAccelerating * (1 - kAccelerating))));
    }
    total += duration;
  }
  return total;
}

// A scene every planner failed at 5 s gets `budget_s` more with each of three kinds of search in
// turn, until one finds a path: two trees grown towards each other (RRTConnect), a roadmap of
// random configurations (PRM), and lazily checked trees (SBL), whose strengths in narrow passages
// differ.
const std::vector<std::string> kLongPlanners = {"RRTConnect", "PRM", "SBL"};

bool SolvedGivenLonger(const kinematics::ArmKinematics& arm,
                       const kinematics::CollisionChecker& checker, const Eigen::VectorXd& start,
                       const Eigen::VectorXd& goal, double budget_s) {
  for (const std::string& planner : kLongPlanners) {
    kinematics::PlannerOptions options;
    options.planner = planner;
    options.max_planning_time_s = budget_s;
    const auto result = kinematics::PlanPath(arm, checker, start, goal, options);
    if (result.ok() && result->outcome == kinematics::PlanOutcome::kExact) return true;
  }
  return false;
}

Solvable Benchmark(const testing::ArmCase& arm_case, int scenes, double long_budget_s,
                   Scenes kind) {
  const testing::LoadedArm loaded = testing::LoadArm(arm_case);
  const robot_model::WorkspaceSphere sphere =
      *robot_model::CalcWorkspaceSphere(loaded.model, loaded.chain);
  const std::vector<std::string>& planners = kPlanners;
  std::vector<std::vector<double>> times(planners.size());
  std::vector<int> successes(planners.size(), 0), timeouts(planners.size(), 0);
  std::vector<double> waypoints(planners.size(), 0), durations(planners.size(), 0),
      rest_to_rest(planners.size(), 0), quarter_rule(planners.size(), 0), stops(planners.size(), 0);
  std::mt19937 rng(42);
  int used = 0;
  Solvable solvable;
  const auto alone = kinematics::CollisionChecker::Create(loaded.model, loaded.chain, loaded.arm,
                                                          loaded.model.DefaultPositions(), {});
  if (!alone.ok()) return solvable;
  for (int scene = 0; scene < scenes; ++scene) {
    std::optional<Eigen::VectorXd> start, goal;
    std::optional<kinematics::Environment> clutter;
    if (kind == Scenes::kRandom) {
      clutter = RandomClutter(sphere, rng);
    } else if (const std::optional<Witness> witness = RandomWitness(loaded.arm, **alone, rng)) {
      clutter = ClutterAround(sphere, loaded, **alone, *witness, rng);
      start = witness->start;
      goal = witness->goal;
    }
    if (!clutter) continue;
    auto checker = kinematics::CollisionChecker::Create(loaded.model, loaded.chain, loaded.arm,
                                                        loaded.model.DefaultPositions(), *clutter);
    if (!checker.ok()) continue;
    if (kind == Scenes::kRandom) {
      start = RandomValid(loaded.arm, **checker, rng);
      goal = RandomValid(loaded.arm, **checker, rng);
    }
    if (!start || !goal || !(*checker)->IsValid(*start) || !(*checker)->IsValid(*goal)) continue;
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
        waypoints[p] += result->corners.size();
        durations[p] += result->path.times_s.back();
        rest_to_rest[p] +=
            kinematics::BlendCorners(loaded.arm, **checker, result->corners,
                                     {.acceleration_limit = options.acceleration_limit,
                                      .max_step_m = options.max_step_m,
                                      .stop_at_every_corner = true})
                .path.times_s.back();
        quarter_rule[p] +=
            QuarterRuleSeconds(loaded.arm, result->corners, options.acceleration_limit);
        stops[p] += result->stops;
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
      solvable.solved_long +=
          SolvedGivenLonger(loaded.arm, **checker, *start, *goal, long_budget_s);
    }
  }
  const std::string robot = arm_case.urdf.substr(0, arm_case.urdf.find_first_of("_."));
  for (size_t p = 0; p < planners.size(); ++p) {
    const double n = std::max(1, successes[p]);
    std::printf(
        "| %-8s | %-10s | %6d | %6.1f%% | %9.3f | %9.3f | %9.1f | %7.2f | %12.2f | %12.2f | %5.2f "
        "|\n",
        robot.c_str(), planners[p].c_str(), used, 100.0 * successes[p] / std::max(1, used),
        bench::Quantile(times[p], 0.5), bench::Quantile(times[p], 0.95), waypoints[p] / n,
        durations[p] / n, rest_to_rest[p] / n, quarter_rule[p] / n, stops[p] / n);
  }
  solvable.robot = robot;
  solvable.scenes = used;
  solvable.successes = successes;
  return solvable;
}

// `kind` says what a scene known to have a path is: one a planner found a path in (random
// clutter), or every scene (clutter around a witness path).
void PrintSolvable(const std::vector<Solvable>& rows, const std::vector<std::string>& planners,
                   double long_budget_s, Scenes kind) {
  std::printf(
      "\nScenes every planner failed at 5 s, given %.0f s more with each of RRTConnect, PRM and "
      "SBL until one finds a path; success over the scenes known to have a path (%s)\n\n",
      long_budget_s, kind == Scenes::kRandom ? "found by some planner" : "all: the witness's");
  std::printf("| robot    | scenes | failed by all | path in 3 x %.0f s | known to have a path |",
              long_budget_s);
  for (const std::string& planner : planners) std::printf(" %s |", planner.c_str());
  std::printf("\n|---|---|---|---|---|");
  for (size_t p = 0; p < planners.size(); ++p) std::printf("---|");
  std::printf("\n");
  for (const Solvable& row : rows) {
    const int known =
        kind == Scenes::kRandom ? row.scenes - row.failed_by_all + row.solved_long : row.scenes;
    std::printf("| %-8s | %6d | %13d | %15d | %20d |", row.robot.c_str(), row.scenes,
                row.failed_by_all, row.solved_long, known);
    for (int successes : row.successes) {
      std::printf(" %5.1f%% |", 100.0 * successes / std::max(1, known));
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace designate::benchmarks

namespace designate::benchmarks {
namespace {

// The first table for one kind of scene, each robot's row as it is measured.
std::vector<Solvable> RunAll(const std::string& only, int scenes, double long_budget_s,
                             Scenes kind) {
  // waypoints: the path's corners, start and goal included; path s: the blended trajectory's
  // mean duration, beside the same corners timed rest to rest (the fastest trapezoid per segment)
  // and by the quarter rule used before blending; stops: corners a blended path stops at.
  std::printf(
      "| robot    | planner    | scenes | success | median s  | p95 s     | waypoints | path s  "
      "| rest to rest s | quarter rule s | stops |\n");
  std::printf(
      "|----------|------------|--------|---------|-----------|-----------|-----------|---------"
      "|--------------|--------------|-------|\n");
  std::vector<Solvable> solvable;
  for (const auto& arm_case : testing::SharedArms()) {
    if (!only.empty() && arm_case.urdf.rfind(only, 0) != 0) continue;
    solvable.push_back(Benchmark(arm_case, scenes, long_budget_s, kind));
  }
  return solvable;
}

}  // namespace
}  // namespace designate::benchmarks

int main(int argc, char** argv) {
  using namespace designate::benchmarks;
  const int scenes = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
  const double long_budget_s = argc > 2 ? std::max(1.0, std::atof(argv[2])) : 30.0;
  const std::string only = argc > 3 ? argv[3] : "";  // one robot, e.g. ur5 (for profiling).
  std::printf(
      "Planning among random clutter (6 voxel boxes per scene, 5 s per planner, segments "
      "checked at 1 cm)\n\n");
  const std::vector<Solvable> random = RunAll(only, scenes, long_budget_s, Scenes::kRandom);
  PrintSolvable(random, kPlanners, long_budget_s, Scenes::kRandom);
  std::printf(
      "\nPlanning among clutter placed around a witness path (start, a random via configuration, "
      "goal: the same 6 boxes, each kept only where every 2 mm of the path stays free, so every "
      "scene has a path)\n\n");
  const std::vector<Solvable> witnessed =
      RunAll(only, scenes, long_budget_s, Scenes::kAroundAWitness);
  PrintSolvable(witnessed, kPlanners, long_budget_s, Scenes::kAroundAWitness);
  return 0;
}
