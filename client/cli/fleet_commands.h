#pragma once

// designate-cli's fleet command: `robots`, every robot of the --fleet file with its health, its
// cameras and who controls its arm.

#include <CLI/CLI.hpp>

#include "client/cli/common.h"

namespace designate::cli {

void AddFleetCommands(CLI::App& app, const Common& common, int* result);

}  // namespace designate::cli
