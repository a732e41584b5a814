#!/usr/bin/env bash
# Checks that every C++ source of the repository is formatted as .clang-format says (clang-format
# --dry-run -Werror); lists the files that are not. Fix them with: clang-format -i FILE...
set -euo pipefail
cd "$(dirname "$0")/.."
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cc' '*.h' '*.inc')
else
  mapfile -t files < <(find agents apps attacks env lib test -name '*.cc' -o -name '*.h' -o -name '*.inc')
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]})); then
  echo "check-format: not formatted as .clang-format says (clang-format -i FILE... fixes them):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
