#pragma once

#include <CLI/CLI.hpp>

#include "client/cli/common.h"

namespace designate::cli {

/// snapshot, robot-state (the hardware gateway) and calibrate (offline, no server).
void AddGatewayCommands(CLI::App& app, const Common& common, int* result);

}  // namespace designate::cli
