// Writes requests_fuzz's seed corpus: every bad-input case (tests/services/bad_input_cases.h)
// whose RPC the fuzz target calls, and a few valid requests that reach deeper (a cloud that
// lands in the map, a cast into it, a path between two arm states), each as the RPC's index in
// kFuzzedRpcs followed by the request's text.
//   build/bin/request_seeds tests/fuzz/corpus/requests
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzzed_rpcs.h"
#include "tests/services/bad_input_cases.h"

namespace {

struct Seed {
  std::string name, rpc, request;
};

std::vector<Seed> ValidSeeds() {
  using designate::testing::ArmState;
  using designate::testing::Cloud;
  using designate::testing::Point6;
  using designate::testing::Trajectory;
  const std::string home = "-2.4 1.2 2.3 0 -1.5 0";
  // A point at (1, 0, 0.5) in lidar_link: the bytes of three little-endian floats.
  const std::string point = R"(\000\000\200?\000\000\000\000\000\000\000?)";
  return {
      {"ValidCloud", "Perception.InsertCloud",
       Cloud("", point + point + point) + "---" + Cloud("", point)},
      {"ValidCast", "Perception.CastRay",
       "ray {origin {x: 0 y: 0 z: 1} direction {x: 1 y: 0 z: 0}} min_points: 1"},
      {"ValidPlan", "Kinematics.PlanPath",
       "start {" + ArmState(home) + "} goal {" + ArmState("-2.0 1.0 2.0 0 -1.2 0.3") +
           "} voxels {resolution_m: 0.05 centers {x: 0.5 y: 0 z: 0.5}} max_planning_time_s: 0.1"},
      {"ValidIk", "Kinematics.SolveIk",
       "poi {x: 0.6 y: 0.1 z: 0.2} current {" + ArmState(home) + "}"},
      {"ValidExecute", "HardwareGateway.ExecuteTrajectory",
       "trajectory { " + Trajectory(Point6(home, 1'000'000'000)) + "}"},
      {"ValidAim", "HardwareGateway.Aim", "angles {pan: 0.2 tilt: 0.3}"},
      {"ValidGoal", "Kinematics.ComputeGoalPose", "poi {x: 0.6 y: 0 z: 0.1}"},
  };
}

std::string FileName(const std::string& name) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out + ".txt";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: request_seeds DIRECTORY\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  std::vector<Seed> seeds = ValidSeeds();
  for (const designate::testing::BadInput& c : designate::testing::BadInputCases()) {
    seeds.push_back({c.name, c.rpc, c.request});
  }
  int written = 0;
  for (const Seed& seed : seeds) {
    const int index = designate::testing::FuzzedRpcIndex(seed.rpc);
    if (index < 0) continue;  // an RPC the fuzz target leaves out.
    std::ofstream out(dir / FileName(seed.name), std::ios::binary);
    out << static_cast<char>(index) << seed.request;
    ++written;
  }
  std::printf("wrote %d seeds to %s\n", written, dir.c_str());
  return written > 0 ? 0 : 1;
}
