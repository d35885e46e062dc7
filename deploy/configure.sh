#!/usr/bin/env bash
# Configures a build directory with the project's one set of flags, so that ./deploy/demo.sh and
# ./tests/run.sh share build/ and the second reuses what the first compiled.
#   deploy/configure.sh DIR [EXTRA CMAKE ARGS...]
# Prints CMake's log only when configuring fails.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir=${1:?usage: configure.sh DIR [CMAKE ARGS...]}; shift
mkdir -p "$dir"
# Line tables only (-g1): backtraces, sanitizer reports and profiles keep their file:line, and the
# template-heavy units compile in two thirds of the time full debug info takes (README, "Build
# time").
# Later arguments win, so `configure.sh build -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g"` gives
# full debug info for a debugger.
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDESIGNATE_WERROR=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" "$@" > "$dir.configure.log" 2>&1 \
  || { cat "$dir.configure.log"; exit 1; }
