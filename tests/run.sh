#!/usr/bin/env bash
# README command 2: set up, build, run every test, end with ctest's summary.
#   ./tests/run.sh
# Environment: DESIGNATE_BUILD_DIR (default build), DESIGNATE_SANITIZE=1 to first run the tests
# in a separate address/undefined-behaviour sanitizer build (CI does). That build keeps assert()
# and Eigen's own checks on (no NDEBUG); DESIGNATE_CHECK is on in every build.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

./deploy/install-deps.sh

jobs=$(nproc 2>/dev/null || echo 2)
build_and_test() {
  local dir=$1; shift
  local start=$SECONDS
  ./deploy/configure.sh "$dir" "$@"
  cmake --build "$dir" -j"$jobs"
  local built=$SECONDS
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" --timeout 600
  echo "== $dir: built in $((built - start)) s, tested in $((SECONDS - built)) s =="
}

if [[ ${DESIGNATE_SANITIZE:-0} == 1 ]]; then
  echo "== tests under address and undefined-behaviour sanitizers (build-asan) =="
  mkdir -p build-asan
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    build_and_test build-asan -DDESIGNATE_SANITIZE=ON -DDESIGNATE_BUILD_BENCHMARKS=OFF \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1"
  echo "== tests in the release build =="
fi

dir=${DESIGNATE_BUILD_DIR:-build}
mkdir -p "$dir"
build_and_test "$dir"
