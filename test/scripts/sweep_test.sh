#!/usr/bin/env bash
# scripts/sweep.sh on this machine: parallel runs, resuming (also from checkpoints after Ctrl-C or
# TERM), bad input, a failing run, seeds with leading zeros, the bash version check.
# Usage: sweep_test.sh BIN_DIR (the directory holding fullcycle-train)
set -euo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
init_test "$@"

out="$tmp/sweep"

step "2 configs x 2 seeds, 2 at a time"
run_sweep "$tmp/first.log" 0 --jobs 2 --seeds 0-1 --out "$out" "${tiny_sets[@]}" "${tiny_configs[@]}"
expect_finished "$out" "${tiny_runs[@]}"
for run in "${tiny_runs[@]}"; do
  [[ -s "$out/logs/$run.log" ]] || fail "$out/logs/$run.log missing or empty"
done

step "the same command again runs nothing"
run_sweep "$tmp/again.log" 0 --jobs 2 --seeds 0-1 --out "$out" "${tiny_sets[@]}" "${tiny_configs[@]}"
expect_in "$tmp/again.log" "4 already finished, 0 to run"

step "a run without summary.csv runs again, alone"
rm "$out/smoke-1/summary.csv"
touch "$tmp/mark"
sleep 1  # summary.csv files written from now on are newer than the mark
run_sweep "$tmp/resume.log" 0 --jobs 2 --seeds 0-1 --out "$out" "${tiny_sets[@]}" "${tiny_configs[@]}"
expect_in "$tmp/resume.log" "3 already finished, 1 to run"
rerun="$(cd "$out" && find . -name summary.csv -newer "$tmp/mark" | sort | tr '\n' ' ')"
[[ "$rerun" == "./smoke-1/summary.csv " ]] || fail "expected only smoke-1 to run again, got: $rerun"

step "bad input exits 2 before running anything"
run_sweep "$tmp/bad_config.log" 2 --out "$tmp/bad" smoke.yaml no_such_config.yaml
expect_in "$tmp/bad_config.log" "no_such_config.yaml"
for seeds in 1-x 3-1 0,a; do
  run_sweep "$tmp/bad_seeds.log" 2 --seeds "$seeds" --out "$tmp/bad" smoke.yaml
  expect_in "$tmp/bad_seeds.log" "--seeds"
done
[[ ! -e "$tmp/bad/smoke-0" ]] || fail "a run started despite bad input"

step "a failing run fails the sweep and is named with its log"
run_sweep "$tmp/failing.log" nonzero --seeds 0 --out "$tmp/failing" --set agent.lr=-1 smoke.yaml
expect_in "$tmp/failing.log" "smoke-0 failed" "$tmp/failing/logs/smoke-0.log"
expect_in "$tmp/failing/logs/smoke-0.log" "agent.lr"

step "seeds with leading zeros are decimal"
run_sweep "$tmp/zeros.log" 0 --jobs 2 --seeds 08-09,010 --out "$tmp/zeros" "${tiny_sets[@]}" smoke.yaml
expect_in "$tmp/zeros.log" "3 runs in"
expect_finished "$tmp/zeros" smoke-8 smoke-9 smoke-10

step "a bash older than 5.1 is refused in one line"
# A copy of this bash that calls itself 5.0 (its version string patched).
cp "$BASH" "$tmp/bash50"
perl -pi -e 's/\x005\.[1-9]\x00/\x005.0\x00/g' "$tmp/bash50"
# shellcheck disable=SC2016  # expanded by the copy
if [[ "$("$tmp/bash50" -c 'echo "${BASH_VERSINFO[0]}.${BASH_VERSINFO[1]}"')" == 5.0 ]]; then
  status=0
  "$tmp/bash50" "$sweep" --out "$tmp/old" smoke.yaml >"$tmp/old_bash.log" 2>&1 || status=$?
  ((status == 2)) || { cat "$tmp/old_bash.log" >&2; fail "bash 5.0: exit $status, expected 2"; }
  [[ "$(wc -l <"$tmp/old_bash.log")" -eq 1 ]] || fail "bash 5.0: more than one line of output"
  expect_in "$tmp/old_bash.log" "sweep.sh: needs bash >= 5.1"
  [[ ! -e "$tmp/old" ]] || fail "bash 5.0: the sweep made $tmp/old"
else
  step "(skipped: could not make a copy of $BASH that reports 5.0)"
fi

# start_sweep LOG SWEEP_ARGS...: sweep.sh in the background (pid in $sweep_pid) in its own process
# group, as a terminal's foreground job: `kill -INT -- -$sweep_pid` is a Ctrl-C. INT is reset to
# its default (a background job of a script starts with INT ignored, which bash cannot trap).
start_sweep() {
  local log="$1"
  shift
  FULLCYCLE_BIN="${sweep_bin:-$bin}" env --default-signal=INT setsid bash "$sweep" "$@" \
    </dev/null >"$log" 2>&1 &
  sweep_pid=$!
  sweep_log="$log"
}

# end_sweep EXPECTED_STATUS: waits (up to 60 s) for the sweep start_sweep started.
end_sweep() {
  local until=$((SECONDS + 60)) status=0
  while kill -0 "$sweep_pid" 2>/dev/null && ((SECONDS < until)); do sleep 0.1; done
  if kill -0 "$sweep_pid" 2>/dev/null; then
    cat "$sweep_log" >&2
    fail "the sweep (pid $sweep_pid) still runs after 60 s"
  fi
  wait "$sweep_pid" || status=$?
  sweep_pid=""
  ((status == $1)) || { cat "$sweep_log" >&2; fail "the sweep exited $status, expected $1"; }
}

# A sweep that the test leaves running (it failed): the sweep and its runs are stopped.
cleanup() {
  [[ -n "${sweep_pid:-}" ]] || return 0
  local runs
  runs="$(ps -o pid= --ppid "$sweep_pid" | tr '\n' ' ')" || true
  kill -KILL -- "-$sweep_pid" 2>/dev/null || true
  # shellcheck disable=SC2086
  [[ -z "${runs// /}" ]] || kill -KILL $runs 2>/dev/null || true
}

args=(--jobs 2 --seeds 0-1 "${long_sets[@]}" "${tiny_configs[@]}")
step "an uninterrupted sweep of longer runs, for reference"
run_sweep "$tmp/reference.log" 0 --out "$tmp/reference" "${args[@]}"
expect_finished "$tmp/reference" "${tiny_runs[@]}"

step "Ctrl-C: the two running runs checkpoint and stop (exit 75), the others do not start"
out="$tmp/interrupted"
start_sweep "$tmp/ctrl_c.log" --out "$out" "${args[@]}"
wait_for_training "$out" smoke-0 smoke-1
kill -INT -- "-$sweep_pid"
end_sweep 75
expect_in "$tmp/ctrl_c.log" "smoke-0 interrupted (resumable)" "smoke-1 interrupted (resumable)" \
  "2 run(s) interrupted: "
! grep -qE "failed \(exit|run\(s\) failed" "$tmp/ctrl_c.log" || { cat "$tmp/ctrl_c.log" >&2; fail "a run failed"; }
for run in smoke-0 smoke-1; do
  [[ ! -f "$out/$run/summary.csv" ]] || fail "$run finished despite the Ctrl-C"
  [[ -n "$(ls -A "$out/$run/checkpoints" 2>/dev/null)" ]] || fail "$run has no checkpoint"
done
[[ ! -e "$out/dueling_none-0" && ! -e "$out/dueling_none-1" ]] || fail "a run started after the Ctrl-C"

step "the same command resumes both; TERM to sweep.sh stops them again"
start_sweep "$tmp/term.log" --out "$out" "${args[@]}"
until grep -q "resuming from update" "$out/logs/smoke-0.log" &&
  grep -q "resuming from update" "$out/logs/smoke-1.log"; do
  kill -0 "$sweep_pid" 2>/dev/null || { cat "$tmp/term.log" >&2; fail "the sweep ended early"; }
  sleep 0.05
done
kill -TERM "$sweep_pid"
end_sweep 75
expect_in "$tmp/term.log" "0 already finished, 4 to run, 2 of them from a checkpoint" \
  "smoke-0 interrupted (resumable)" "smoke-1 interrupted (resumable)"

step "the same command finishes the sweep: results as if never interrupted"
run_sweep "$tmp/finish.log" 0 --out "$out" "${args[@]}"
expect_in "$tmp/finish.log" "2 of them from a checkpoint"
expect_finished "$out" "${tiny_runs[@]}"
expect_resumed "$out/logs/smoke-0.log" "$out/logs/smoke-1.log"
expect_same_results "$tmp/reference" "$out" "${tiny_runs[@]}"

step "a second signal kills the runs at once (runs that ignore TERM)"
mkdir "$tmp/stub"
cat >"$tmp/stub/fullcycle-train" <<'EOF'
#!/usr/bin/env bash
# Ignores TERM (as a run stuck in its checkpoint would) and never ends.
trap '' TERM
while (($#)); do [[ "$1" == --out ]] && mkdir -p "$2" && touch "$2/started"; shift; done
while :; do sleep 0.1; done
EOF
chmod +x "$tmp/stub/fullcycle-train"
out="$tmp/stubborn"
sweep_bin="$tmp/stub" start_sweep "$tmp/stubborn.log" --jobs 2 --seeds 0-1 --out "$out" smoke.yaml
until [[ -f "$out/smoke-0/started" && -f "$out/smoke-1/started" ]]; do sleep 0.05; done
runs="$(ps -o pid= --ppid "$sweep_pid" | tr '\n' ' ')"
kill -TERM "$sweep_pid"
sleep 1
kill -0 "$sweep_pid" 2>/dev/null || { cat "$tmp/stubborn.log" >&2; fail "the sweep did not wait"; }
kill -INT -- "-$sweep_pid"
end_sweep 130
expect_in "$tmp/stubborn.log" "smoke-0 killed (signal 9)" "smoke-1 killed (signal 9)"
# Gone within a second (a zombie not yet reaped by init counts as gone).
for pid in $runs; do
  for ((i = 0; i < 10; ++i)); do
    [[ "$(ps -o stat= -p "$pid" 2>/dev/null)" =~ ^[^Z] ]] || break
    sleep 0.1
  done
  ((i < 10)) || fail "process $pid of the sweep still runs: $(ps -o args= -p "$pid")"
done

step "grid.sh: help, bad parts and algorithms exit 2 before running anything"
grid="$(dirname "$sweep")/grid.sh"
FULLCYCLE_BIN="$bin" bash "$grid" --help >"$tmp/grid_help.log"
expect_in "$tmp/grid_help.log" "PART (default: all of them" "ablations" "--ablation-algorithms"
for bad in "bogus" "--ablation-algorithms dqn,rainbow" "--jobs"; do
  status=0
  # shellcheck disable=SC2086  # $bad is several words
  FULLCYCLE_BIN="$bin" bash "$grid" --out "$tmp/grid" $bad >"$tmp/grid_bad.log" 2>&1 || status=$?
  ((status == 2)) || { cat "$tmp/grid_bad.log" >&2; fail "grid.sh $bad: exit $status, expected 2"; }
done
[[ ! -e "$tmp/grid/main" ]] || fail "grid.sh ran a sweep despite bad input"
FULLCYCLE_BIN="$bin" bash "$grid" --out "$tmp/grid" report >"$tmp/grid_report.log"
expect_in "$tmp/grid_report.log" "grid.sh: done"

step "ok"
