# shellcheck shell=bash
# shellcheck disable=SC2034  # the variables are for the sourcing scripts
# Shared by the script tests (sourced): checks, a temp dir, and the tiny sweep they run.
# The sourcing script sets `set -euo pipefail` and calls `init_test BIN_DIR`.

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
sweep="$root/scripts/sweep.sh"

# Two tiny configs x seeds 0-1 of ~1 s each: their names, the run names and the overrides that
# make them tiny.
tiny_configs=(smoke.yaml paper/dueling_none.yaml)
tiny_names=(smoke dueling_none)
tiny_runs=(smoke-0 smoke-1 dueling_none-0 dueling_none-1)
tiny_sets=(
  --set agent.updates=30 --set agent.warmup=60 --set agent.replay_capacity=60
  --set env.duration=10 --set 'agent.network.hidden=[32]' --set 'agent.network.stream_hidden=[32]'
)

test_name="$(basename "$0" .sh)"

fail() {
  echo "$test_name: FAIL: $*" >&2
  exit 1
}

step() { echo "$test_name: $*"; }

# init_test BIN_DIR: sets $bin and $tmp (removed on exit, after the optional `cleanup` function).
init_test() {
  (($# == 1)) || { echo "usage: $0 BIN_DIR (the directory holding fullcycle-train)" >&2; exit 2; }
  bin="$(cd "$1" && pwd)"
  [[ -x "$bin/fullcycle-train" ]] || fail "$bin/fullcycle-train not found"
  tmp="$(mktemp -d "${TMPDIR:-/tmp}/$test_name.XXXXXX")"
  trap 'status=$?; declare -F cleanup >/dev/null && cleanup; rm -rf "$tmp"; exit $status' EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
}

# run_sweep LOG EXPECTED_STATUS SWEEP_ARGS...: runs sweep.sh with output in LOG; fails (showing
# LOG) unless it exits with EXPECTED_STATUS ("nonzero" for anything but 0).
run_sweep() {
  local log="$1" expected="$2" status=0
  shift 2
  FULLCYCLE_BIN="$bin" bash "$sweep" "$@" >"$log" 2>&1 || status=$?
  if [[ "$expected" == nonzero && $status -ne 0 ]] || [[ "$status" == "$expected" ]]; then
    return 0
  fi
  cat "$log" >&2
  fail "sweep.sh $* exited $status, expected $expected"
}

# expect_in FILE TEXT...: FILE contains every TEXT (fixed strings).
expect_in() {
  local file="$1" text
  shift
  [[ -f "$file" ]] || fail "$file missing"
  for text in "$@"; do
    grep -qF -- "$text" "$file" || { cat "$file" >&2; fail "'$text' not in $file"; }
  done
}

# expect_finished DIR RUN...: every run directory holds summary.csv.
expect_finished() {
  local dir="$1" run
  shift
  for run in "$@"; do
    [[ -f "$dir/$run/summary.csv" ]] || fail "$dir/$run/summary.csv missing"
  done
}
