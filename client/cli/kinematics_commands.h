#pragma once

#include <CLI/CLI.hpp>

#include "client/cli/common.h"

namespace designate::cli {

/// load-robot, workspace and reach: the kinematics service from the command line.
void AddKinematicsCommands(CLI::App& app, const Common& common, int* result);

}  // namespace designate::cli
