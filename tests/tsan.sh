#!/usr/bin/env bash
# ThreadSanitizer over the multi-threaded suites: services (the four services in process, the
# stop, approach and watch tests), hardware (drivers, emulators, the conformance suite) and
# orchestration (the session keeper, leases). Builds them with Debian's clang-14 into build-tsan
# and runs each; any data race TSan reports fails it (halt_on_error). Prints one line per suite.
#   tests/tsan.sh [GTEST_FILTER]        (DESIGNATE_TSAN_SUITES="a_test b_test" for fewer suites)
# Not part of ./tests/run.sh: a cold build and run take long on two cores (docs/status.md says
# how long); run it after changing anything threads share.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir="$root/build-tsan"
filter=${1:-*}
read -r -a suites <<< "${DESIGNATE_TSAN_SUITES:-orchestration_test services_test hardware_test real_devices_test conformance_test}"
if [[ ! -f $dir/CMakeCache.txt ]]; then
  mkdir -p "$dir"
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$dir" -DDESIGNATE_TSAN=ON \
    -DDESIGNATE_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" > "$dir.configure.log" 2>&1 \
    || { tail -20 "$dir.configure.log"; exit 1; }
fi
start=$SECONDS
cmake --build "$dir" -j"$(nproc)" --target "${suites[@]}"
echo "== build-tsan: built in $((SECONDS - start)) s =="
status=0
for suite in "${suites[@]}"; do
  log="$dir/$suite.tsan.log"
  t0=$SECONDS
  # second_deadlock_stack: both stacks of a lock-order inversion; tests/tsan.supp: reports
  # wholly inside other projects' libraries.
  if (cd "$dir" && TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$root/tests/tsan.supp" \
        "$dir/bin/$suite" --gtest_filter="$filter" > "$log" 2>&1); then
    echo "tsan: $suite clean ($(grep -c '^\[       OK \]' "$log") tests, $((SECONDS - t0)) s)"
  else
    status=1
    echo "tsan: $suite FAILED ($((SECONDS - t0)) s): $log"
    grep -m1 -A30 "WARNING: ThreadSanitizer" "$log" || tail -20 "$log"
  fi
done
exit $status
