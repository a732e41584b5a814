#!/usr/bin/env bash
# scripts/sweep.sh on this machine: parallel runs, resuming, bad input, a failing run.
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

step "ok"
