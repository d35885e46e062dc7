#pragma once

#include <CLI/CLI.hpp>

#include "client/cli/common.h"

namespace designate::cli {

/// record: a camera frame and a 3D sensor's points as one organised colour PCD (the gateway).
void AddRecordCommand(CLI::App& app, const Common& common, int* result);

}  // namespace designate::cli
