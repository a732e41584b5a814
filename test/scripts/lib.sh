# shellcheck shell=bash
# shellcheck disable=SC2034  # the variables are for the sourcing scripts
# Shared by the script tests (sourced): checks, a temp dir, and the tiny sweep they run.
# The sourcing script sets `set -euo pipefail` and calls `init_test BIN_DIR`.

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
sweep="$root/scripts/sweep.sh"

# Two tiny configs x seeds 0-1 of ~1 s each: their names, the run names and the overrides that
# make them tiny.
tiny_configs=(smoke.yaml dueling_none.yaml)
tiny_names=(smoke dueling_none)
tiny_runs=(smoke-0 smoke-1 dueling_none-0 dueling_none-1)
tiny_sets=(
  --set agent.updates=30 --set agent.warmup=60 --set agent.replay_capacity=60
  --set env.duration=10 --set 'agent.network.hidden=[32]' --set 'agent.network.stream_hidden=[32]'
)

# The same runs, long enough (a few seconds) to be interrupted while they train.
long_sets=("${tiny_sets[@]}" --set agent.updates=20000)

test_name="$(basename "$0" .sh)"

fail() {
  echo "$test_name: FAIL: $*" >&2
  exit 1
}

step() { echo "$test_name: $*"; }

# init_tmp: sets $tmp (removed on exit, after the optional `cleanup` function).
init_tmp() {
  tmp="$(mktemp -d "${TMPDIR:-/tmp}/$test_name.XXXXXX")"
  trap 'status=$?; declare -F cleanup >/dev/null && cleanup; rm -rf "$tmp"; exit $status' EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
}

# init_test BIN_DIR: sets $bin and $tmp (see init_tmp).
init_test() {
  (($# == 1)) || { echo "usage: $0 BIN_DIR (the directory holding fullcycle-train)" >&2; exit 2; }
  bin="$(cd "$1" && pwd)"
  [[ -x "$bin/fullcycle-train" ]] || fail "$bin/fullcycle-train not found"
  "$bin/fullcycle-train" --help | grep -q resume ||
    fail "$bin/fullcycle-train does not resume runs (an old build?)"
  init_tmp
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

# wait_for_training DIR RUN...: waits (up to 60 s) until every run has a post-warm-up episode in
# DIR/RUN/episodes.csv, so that it has made updates.
wait_for_training() {
  local dir="$1" run until=$((SECONDS + 60))
  shift
  for run in "$@"; do
    until grep -q ',train,' "$dir/$run/episodes.csv" 2>/dev/null; do
      ((SECONDS < until)) || fail "$dir/$run: no training episode after 60 s"
      sleep 0.05
    done
  done
}

# expect_resumed LOG...: each log says the run resumed from a checkpoint after update 0.
expect_resumed() {
  local log update
  for log in "$@"; do
    [[ -f "$log" ]] || fail "$log missing"
    update="$(sed -nE 's/.*resuming from update ([0-9]+).*/\1/p' "$log" | tail -n 1)"
    [[ -n "$update" ]] || { cat "$log" >&2; fail "$log: the run did not resume"; }
    ((update > 0)) || { cat "$log" >&2; fail "$log: the run resumed from update 0"; }
  done
}

# without_wall_clock CSV: the file without its wall_seconds and updates_per_second columns.
without_wall_clock() {
  awk -F, '
    NR == 1 { for (i = 1; i <= NF; ++i) drop[i] = ($i == "wall_seconds" || $i == "updates_per_second") }
    {
      line = ""; n = 0
      for (i = 1; i <= NF; ++i) if (!drop[i]) line = line (n++ ? "," : "") $i
      print line
    }' "$1"
}

# expect_same_results REF_DIR DIR RUN...: episodes.csv and summary.csv of each run are those of
# the run in REF_DIR, apart from the wall-clock columns.
expect_same_results() {
  local ref="$1" dir="$2" run csv
  shift 2
  for run in "$@"; do
    for csv in episodes.csv summary.csv; do
      [[ -f "$ref/$run/$csv" && -f "$dir/$run/$csv" ]] || fail "$run/$csv missing"
      if ! cmp -s <(without_wall_clock "$ref/$run/$csv") <(without_wall_clock "$dir/$run/$csv"); then
        diff <(without_wall_clock "$ref/$run/$csv") <(without_wall_clock "$dir/$run/$csv") |
          head -n 10 >&2 || true
        fail "$dir/$run/$csv differs from the uninterrupted run's $ref/$run/$csv"
      fi
    done
    # Not by chance: the rows are there.
    (($(wc -l <"$dir/$run/episodes.csv") > 2)) || fail "$dir/$run/episodes.csv has no episodes"
  done
}
