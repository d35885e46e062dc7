#!/usr/bin/env bash
# Clang's thread-safety analysis (-Wthread-safety) over every translation unit of ours that
# declares or uses a lock-annotated member: a member marked ABSL_GUARDED_BY read or written
# without its mutex held, a function marked ABSL_EXCLUSIVE_LOCKS_REQUIRED called without it, or a
# lock taken twice, fails. The main build is GCC, which ignores the annotations; this check
# parses the same files with clang-14 (the fuzz build's compiler) and the build's own flags
# (compile_commands.json), syntax only.
# Usage: thread_safety_test.sh SOURCE_ROOT BUILD_DIR
#        thread_safety_test.sh --self-test    shows the check fails on a planted violation
set -u
clang=$(command -v clang++-14 || command -v clang++ || true)
[[ -n $clang ]] || { echo "FAIL: clang++-14 is not installed (deploy/install-deps.sh installs it)"; exit 1; }
flags=(-fsyntax-only -Wno-everything -Wthread-safety -Wthread-safety-beta -Werror=thread-safety)

if [[ ${1:-} == --self-test ]]; then
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  cat > "$work/bad.cc" <<'CC'
#include "libs/common/mutex.h"
class Counter {
 public:
  void Add() { ++count_; }  // no lock held.
  int Get() {
    designate::MutexLock lock(&mutex_);
    return count_;
  }
 private:
  designate::Mutex mutex_;
  int count_ ABSL_GUARDED_BY(mutex_) = 0;
};
int main() { Counter c; c.Add(); return c.Get(); }
CC
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  if "$clang" -std=c++20 -I"$here" "${flags[@]}" "$work/bad.cc" 2> "$work/err.txt"; then
    echo "FAIL: an unguarded write was not flagged"; exit 1
  fi
  grep -q "writing variable 'count_' requires holding mutex" "$work/err.txt" || { cat "$work/err.txt"; echo "FAIL: unexpected error"; exit 1; }
  [[ $(grep -c "error:" "$work/err.txt") == 1 ]] || { cat "$work/err.txt"; echo "FAIL: the guarded read was flagged too"; exit 1; }
  echo "thread-safety self-test: the planted unguarded write was flagged"
  exit 0
fi

root=${1:?usage: thread_safety_test.sh SOURCE_ROOT BUILD_DIR | --self-test}
build=${2:?usage: thread_safety_test.sh SOURCE_ROOT BUILD_DIR}
db="$build/compile_commands.json"
[[ -f $db ]] || { echo "FAIL: no $db (configure the build first)"; exit 1; }
cd "$root"
# Headers that carry annotations, and the sources that include one or carry them themselves.
mapfile -t annotated < <(grep -rlE 'ABSL_(GUARDED_BY|EXCLUSIVE_LOCKS_REQUIRED|LOCKS_EXCLUDED|ACQUIRED_BEFORE)' \
  --include='*.h' libs services hardware_gateway client proto)
pattern=$(printf '%s\n' "${annotated[@]}" | sed 's/[.]/[.]/g' | paste -sd'|')
mapfile -t sources < <(
  { grep -rlE "ABSL_(GUARDED_BY|EXCLUSIVE_LOCKS_REQUIRED|LOCKS_EXCLUDED)" --include='*.cc' \
      libs services hardware_gateway client proto
    [[ -n $pattern ]] && grep -rlE "#include \"($pattern)\"" --include='*.cc' libs services hardware_gateway client proto tests
  } | sort -u)
((${#sources[@]} > 0)) || { echo "FAIL: no annotated sources found"; exit 1; }
python3 - "$db" "$root" "$clang" "${flags[*]}" "${sources[@]}" > "$build/thread_safety_commands.txt" <<'PY'
import json, os, shlex, sys
db, root, clang, flags, wanted = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4].split(), sys.argv[5:]
wanted = {os.path.realpath(os.path.join(root, w)) for w in wanted}
seen = set()
for entry in json.load(open(db)):
    path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if path not in wanted or path in seen:
        continue
    seen.add(path)
    args = shlex.split(entry["command"])[1:]
    keep, skip = [], False
    for a in args:
        if skip: skip = False; continue
        if a == "-o": skip = True; continue
        if a.startswith("-Wshadow=") or a == "-c" or a.startswith("-fsanitize"): continue
        keep.append(a)
    print(shlex.join(["cd", entry["directory"]]) + " && " + shlex.join([clang] + keep + flags))
PY
count=$(wc -l < "$build/thread_safety_commands.txt")
failed=0
while IFS= read -r command; do
  printf '%s\0' "$command"
done < "$build/thread_safety_commands.txt" |
  xargs -0 -P "$(nproc)" -I{} bash -c '{} 2>&1' > "$build/thread_safety.log" || failed=1
if grep -q "error:" "$build/thread_safety.log" || ((failed)); then
  grep -E "error:|note:" "$build/thread_safety.log" | head -60
  echo "FAIL: clang's thread-safety analysis (full log: $build/thread_safety.log)"
  exit 1
fi
echo "thread-safety: $count translation units clean under clang -Wthread-safety"
