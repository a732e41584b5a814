#!/usr/bin/env bash
# Runs clang-tidy (clang-tidy-19, or $CLANG_TIDY) with the project's .clang-tidy on the library
# sources (env/, agents/, attacks/, lib/ and their headers) against a configured build's
# compile_commands.json; any finding in the project's files fails.
# Usage: scripts/check-tidy.sh [BUILD_DIR]   (default build/ci, e.g. after scripts/build.sh ci)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/ci}"
tidy="${CLANG_TIDY:-clang-tidy-19}"
if [[ ! -f "$build/compile_commands.json" ]]; then
  echo "check-tidy: $build/compile_commands.json: missing (configure first: cmake --preset ci)" >&2
  exit 2
fi
command -v "$tidy" >/dev/null ||
  { echo "check-tidy: $tidy: not installed (scripts/install-deps.sh --slurm installs it)" >&2; exit 2; }
# The viewer's page template is a generated header: build it first (a no-op when it is there).
cmake --build "$build" --target fullcycle_view >/dev/null
mapfile -t files < <(git ls-files 'env/*.cc' 'agents/*.cc' 'attacks/*.cc' 'lib/*.cc')
jobs="$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"
logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
start=$SECONDS
# clang-tidy's own exit status is not used: under clang, LibTorch's headers instantiate
# std::vector<c10::IValue> before IValue is complete (GCC, which builds them, does not), errors
# that clang reports in /usr/include and recovers from. Findings in the project's files count.
# GCC's own pragmas and warning names are unknown to clang: not findings (-Werror would make
# them errors in the ci preset).
# One log per file, so that parallel runs do not interleave their lines.
printf '%s\0' "${files[@]}" |
  xargs -0 -n 1 -P "$jobs" sh -c '"$0" -p "$1" --quiet --extra-arg=-ferror-limit=0 \
    --extra-arg=-Wno-unknown-pragmas --extra-arg=-Wno-unknown-warning-option \
    "--header-filter=$2" "$4" >"$3/$(echo "$4" | tr / _).log" 2>&1 || true' \
    "$tidy" "$build" "^$PWD/(env|agents|attacks|lib)/" "$logs"
log="$logs/all"
cat "$logs"/*.log >"$log"
mapfile -t findings < <(grep -E "^$PWD/[^:]+:[0-9]+:[0-9]+: (warning|error): " "$log" | sort -u)
if ((${#findings[@]})); then
  printf '%s\n' "${findings[@]}" >&2
  echo "check-tidy: ${#findings[@]} findings (above; .clang-tidy says which checks run)" >&2
  exit 1
fi
outside="$(grep -cE '^/usr/[^:]+:[0-9]+:[0-9]+: error: ' "$log" || true)"
echo "check-tidy: ${#files[@]} files clean ($((SECONDS - start)) s; $outside errors inside" \
  "LibTorch's headers under clang ignored)"
