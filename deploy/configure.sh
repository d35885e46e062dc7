#!/usr/bin/env bash
# Configures a build directory with the project's one set of flags, so that ./deploy/demo.sh and
# ./tests/run.sh share build/ and the second reuses what the first compiled.
#   deploy/configure.sh DIR [EXTRA CMAKE ARGS...]
# Prints CMake's log only when configuring fails.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir=${1:?usage: configure.sh DIR [CMAKE ARGS...]}; shift
mkdir -p "$dir"
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDESIGNATE_WERROR=ON "$@" > "$dir.configure.log" 2>&1 \
  || { cat "$dir.configure.log"; exit 1; }
