#pragma once

// Builds the kinematics service from the configuration's optional `kinematics` section, which
// preloads an arm at start-up:
//
//   kinematics:
//     urdf_file: /path/to/robot.urdf
//     base_link: j2n6s300_link_base   # default: the URDF's root link
//     tip_link: j2n6s300_end_effector
//     pitch_method: 2                 # the end effector's: 1 fixed pitch, 2 aiming point
//     pitch_value: 0.5                # method 1: pitch offset, rad; method 2: aiming height, m
//
// A bad section or URDF: INVALID_ARGUMENT or NOT_FOUND naming it.

#include <yaml-cpp/yaml.h>

#include <string>

#include "absl/status/statusor.h"
#include "services/chassis/server.h"

namespace designate::kinematics_service {

/// A relative urdf_file resolves against `base_dir` (the config file's folder), as every other
/// section's paths do.
absl::StatusOr<chassis::NamedService> BuildKinematicsService(const YAML::Node& document,
                                                             const std::string& base_dir = "");

}  // namespace designate::kinematics_service
