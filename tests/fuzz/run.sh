#!/usr/bin/env bash
# Runs every fuzz target under libFuzzer (Debian's clang-14 and libclang-rt-14-dev), each for
# RUNS executions (default 1,000,000) starting from its seed corpus, and prints a table of the
# executions done and what was found. A crash leaves its input in build-fuzz/findings/NAME/.
#   tests/fuzz/run.sh [RUNS] [TARGET...]
# Not part of ./tests/run.sh: CI replays each corpus there (ctest fuzz_corpus_*) instead.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
runs=${1:-1000000}; shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(urdf scip2 ptu camera_info cloud pcd_header rig_yaml requests)
dir="$root/build-fuzz"
if [[ ! -f $dir/CMakeCache.txt ]]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$dir" -DDESIGNATE_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$dir.configure.log" 2>&1 \
    || { tail -20 "$dir.configure.log"; exit 1; }
fi
cmake --build "$dir" -j"$(nproc)" --target "${targets[@]/%/_fuzz}"
printf '| target | executions | corpus kept | result |\n|---|---|---|---|\n'
status=0
for t in "${targets[@]}"; do
  work="$dir/corpus/$t" findings="$dir/findings/$t"
  mkdir -p "$work" "$findings"
  cp -n "$root/tests/fuzz/corpus/$t/"* "$work/" 2>/dev/null || true
  log="$dir/$t.log"
  result=ok
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$dir/bin/${t}_fuzz" -runs="$runs" -max_len=65536 -rss_limit_mb=4096 \
      -artifact_prefix="$findings/" "$work" > "$log" 2>&1 || { result="FOUND: see $findings"; status=1; }
  done_runs=$(grep -o 'Done [0-9]* runs' "$log" | awk '{print $2}' | tail -1)
  printf '| %s | %s | %s | %s |\n' "$t" "${done_runs:-?}" "$(ls "$work" | wc -l)" "$result"
done
exit $status
