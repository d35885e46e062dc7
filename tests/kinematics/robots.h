#pragma once

// The shared robots' arm chains, loaded for kinematics tests and benchmarks.

#include <numbers>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "libs/kinematics/arm_kinematics.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/urdf_parser.h"
#include "tests/support/shared_data.h"

namespace designate::testing {

struct ArmCase {
  std::string urdf;  // file in ../shared/robots
  std::string base;
  std::string tip;
};

inline std::vector<ArmCase> SharedArms() {
  return {{"ur5.urdf", "base_link", "tool0"},
          {"kinova_jaco_j2n6s300.urdf", "j2n6s300_link_base", "j2n6s300_end_effector"},
          {"franka_panda_franka_description.urdf", "panda_link0", "panda_link8"},
          {"kuka_iiwa14_drake_primitive_collision.urdf", "base", "iiwa_link_ee"}};
}

/// How gtest names a case in test listings (instead of dumping its bytes).
inline void PrintTo(const ArmCase& arm_case, std::ostream* os) { *os << arm_case.urdf; }

struct LoadedArm {
  robot_model::RobotModel model;
  robot_model::KinematicChain chain;
  kinematics::ArmKinematics arm;
};

inline LoadedArm LoadArm(const ArmCase& arm_case) {
  robot_model::RobotModel model = *robot_model::LoadUrdfFile(SharedRobot(arm_case.urdf));
  robot_model::KinematicChain chain = *robot_model::GetChain(model, arm_case.base, arm_case.tip);
  kinematics::ArmKinematics arm =
      *kinematics::ArmKinematics::Create(model, chain, Eigen::Isometry3d::Identity());
  return {std::move(model), std::move(chain), std::move(arm)};
}

/// Uniform within the limits; continuous joints in [-pi, pi).
inline Eigen::VectorXd RandomArmPositions(const kinematics::ArmKinematics& arm, std::mt19937& rng) {
  return arm.RandomPositions(rng);
}

}  // namespace designate::testing
