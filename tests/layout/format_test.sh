#!/usr/bin/env bash
# Every C++ file in the repository is as clang-format (Debian's clang-format, the root's
# .clang-format) writes it. Fix with: clang-format -i $(git ls-files '*.cc' '*.h')
# Usage: format_test.sh SOURCE_ROOT
set -u
root=${1:?usage: format_test.sh SOURCE_ROOT}
cd "$root"
command -v clang-format > /dev/null || { echo "FAIL: clang-format is not installed (deploy/install-deps.sh installs it)"; exit 1; }
if git rev-parse --git-dir > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files -co --exclude-standard '*.cc' '*.h')
else
  mapfile -t files < <(find . -path ./build -prune -o -path './build-*' -prune -o \( -name '*.cc' -o -name '*.h' \) -print)
fi
bad=()
for f in "${files[@]}"; do
  [[ -f $f ]] || continue
  clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]} > 0)); then
  printf 'not clang-formatted: %s\n' "${bad[@]}"
  echo "FAIL: ${#bad[@]} of ${#files[@]} files; run clang-format -i on them"
  exit 1
fi
echo "format: ${#files[@]} files as clang-format writes them"
