#!/usr/bin/env bash
# scripts/sweep.sh --slurm on a real one-node Slurm cluster (scripts/slurm-local.sh): the job
# array runs every run, the dependent job builds the report, a second submission only reports;
# tasks interrupted while they train (warned as before their time limit, or requeued as when
# preempted) checkpoint, are requeued, resume and end with the results of an uninterrupted run,
# and the report waits for them.
# Usage: slurm_sweep_test.sh BIN_DIR (holding fullcycle-train and fullcycle-report)
# Exits 77 (skipped) when not root or Slurm and munge are not installed.
set -euo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"

skip() {
  echo "$test_name: SKIP: $*"
  exit 77
}

[[ "$(id -u)" -eq 0 ]] || skip "needs root (a local Slurm cluster)"
for tool in sbatch squeue scontrol slurmctld slurmd munged; do
  command -v "$tool" >/dev/null || skip "$tool not found (scripts/install-deps.sh --slurm)"
done

init_test "$@"
[[ -x "$bin/fullcycle-report" ]] || fail "$bin/fullcycle-report not found"
cluster="$tmp/slurm"
out="$tmp/sweep"
# One deadline for all the waiting, well below ctest's TIMEOUT (a killed test cannot stop the
# cluster).
timeout_s="${SLURM_SWEEP_TEST_TIMEOUT:-300}"
deadline=$((SECONDS + timeout_s))

cleanup() {
  [[ ! -d "$cluster" ]] || bash "$root/scripts/slurm-local.sh" stop "$cluster" || true
}

# Everything that helps to see why a job did not finish.
diagnose() {
  local f
  squeue >&2 || true
  scontrol -o show job >&2 || true
  for f in "$out"/slurm/*/*.out "$out"/logs/*.log; do
    [[ -f "$f" ]] || continue
    echo "--- tail of $f" >&2
    tail -n 20 "$f" >&2
  done
  echo "--- tail of $cluster/log/slurmctld.log" >&2
  tail -n 30 "$cluster/log/slurmctld.log" >&2 || true
}

# job_states JOB: one "JobState ExitCode" line per job (per task for an array job).
job_states() {
  scontrol -o show job "$1" 2>/dev/null | sed -E 's/.* JobState=([A-Z_]+) .* ExitCode=([0-9:]+) .*/\1 \2/'
}

# job_field JOB FIELD: the field of a job (or array task JOB_TASK), e.g. Restarts or StartTime.
job_field() {
  scontrol -o show job "$1" 2>/dev/null | grep -oE "(^| )$2=[^ ]*" | head -n 1 | cut -d= -f2
}

# wait_done JOB [FAILED]: waits until every task of JOB has ended; fails unless all but FAILED
# (default 0) of them COMPLETED with 0 and those FAILED.
wait_done() {
  local job="$1" failed="${2:-0}" start=$SECONDS states=""
  while ((SECONDS < deadline)); do
    states="$(job_states "$job")"
    [[ -n "$states" ]] && ! grep -qE '^(PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED)' <<<"$states" && break
    sleep 0.5
  done
  local ok bad
  ok="$(grep -c '^COMPLETED 0:0$' <<<"$states")" || true
  bad="$(grep -c '^FAILED ' <<<"$states")" || true
  if [[ -z "$states" ]] || ((bad != failed || ok + bad != $(wc -l <<<"$states"))); then
    diagnose
    fail "job $job: expected $failed failed task(s) and the rest completed (after" \
      "$((SECONDS - start)) s, timeout ${timeout_s} s): $(tr '\n' ' ' <<<"${states:-unknown}")"
  fi
}

# submit LOG CONFIG...: the sweep, with an sbatch option to check that those reach sbatch.
submit() {
  local log="$1"
  shift
  run_sweep "$log" 0 --seeds 0-1 --out "$out" "${tiny_sets[@]}" --slurm --time=00:10:00 -- "$@"
}

# submitted_job LOG WHAT: the id sweep.sh printed for "submitted WHAT <id>".
submitted_job() {
  sed -nE "s/^sweep: submitted $2 ([0-9]+).*/\1/p" "$1"
}

start_time=$SECONDS
step "starting a one-node cluster in $cluster"
eval "$(bash "$root/scripts/slurm-local.sh" start "$cluster")"

# A config that fails in its tasks (a bad learning rate): the report job must still run.
printf 'defaults: %s\nname: bad\nagent:\n  lr: -1\n' "$root/configs/smoke.yaml" >"$tmp/bad.yaml"

step "submitting 3 configs x 2 seeds, one config failing"
submit "$tmp/submit.log" "${tiny_configs[@]}" "$tmp/bad.yaml"
array="$(submitted_job "$tmp/submit.log" "job array")"
report="$(submitted_job "$tmp/submit.log" "report job")"
[[ -n "$array" && -n "$report" ]] || { cat "$tmp/submit.log" >&2; fail "no job ids in the output"; }
wait_done "$array" 2
wait_done "$report"
step "array $array and report job $report done after $((SECONDS - start_time)) s"

tasks=$((${#tiny_runs[@]} + 2))
[[ "$(job_states "$array" | wc -l)" -eq $tasks ]] ||
  fail "array $array has $(job_states "$array" | wc -l) tasks, expected $tasks"
for ((i = 0; i < tasks; ++i)); do
  compgen -G "$out/slurm/*/task-$i.out" >/dev/null ||
    fail "$out/slurm/*/task-$i.out missing: task $i did not run under Slurm"
done
expect_finished "$out" "${tiny_runs[@]}"
expect_in "$out/report/table.md" "${tiny_names[@]}"
expect_in "$out/report/table.md" "## Failed sweep runs" "- bad-0: last log line:" "agent.lr"

step "submitting again: nothing to run, only the report"
touch "$tmp/mark"
submit "$tmp/again.log" "${tiny_configs[@]}"
expect_in "$tmp/again.log" "4 already finished, 0 to run"
! grep -q "submitted job array" "$tmp/again.log" || fail "a job array was submitted again"
report="$(submitted_job "$tmp/again.log" "report job")"
[[ -n "$report" ]] || { cat "$tmp/again.log" >&2; fail "no report job submitted"; }
wait_done "$report"
[[ "$out/report/table.md" -nt "$tmp/mark" ]] || fail "the second report job did not rewrite table.md"

step "an uninterrupted local sweep of longer runs, for reference"
run_sweep "$tmp/reference.log" 0 --jobs 2 --seeds 0-1 --out "$tmp/reference" "${long_sets[@]}" \
  smoke.yaml
out="$tmp/resume"
step "submitting them; interrupting both tasks while they train"
run_sweep "$tmp/resume.log" 0 --seeds 0-1 --out "$out" "${long_sets[@]}" --slurm \
  --time=00:10:00 -- smoke.yaml
array="$(submitted_job "$tmp/resume.log" "job array")"
report="$(submitted_job "$tmp/resume.log" "report job")"
[[ -n "$array" && -n "$report" ]] || { cat "$tmp/resume.log" >&2; fail "no job ids in the output"; }
wait_for_training "$out" smoke-0 smoke-1
# Task 0: the warning its time limit would bring (sbatch --signal=B:USR1@...), to its batch shell
# only; it has the run checkpoint and requeues itself. Task 1: requeued as a preemption would,
# Slurm's TERM reaching every process of the task; the run checkpoints before Slurm kills it.
scancel --batch --signal=USR1 "${array}_0"
scontrol requeue "${array}_1"
until [[ "$(job_field "${array}_0" Restarts)" == 1 && "$(job_field "${array}_1" Restarts)" == 1 ]]; do
  ((SECONDS < deadline)) || { diagnose; fail "the tasks of $array were not requeued"; }
  sleep 0.2
done
[[ "$(job_field "$report" JobState)" == PENDING ]] ||
  { diagnose; fail "report job $report did not wait for the requeued tasks"; }
wait_done "$array"
wait_done "$report"
step "requeued tasks done after $((SECONDS - start_time)) s"
for i in 0 1; do
  [[ "$(job_field "${array}_$i" Restarts)" == 1 ]] ||
    fail "task ${array}_$i ran $(job_field "${array}_$i" Restarts) more time(s), expected 1"
done
expect_in "$out"/slurm/*/task-0.out "warned (USR1)" "requeueing ${array}_0"
expect_in "$out"/slurm/*/task-1.out "interrupted and checkpointed"
expect_resumed "$out/logs/smoke-0.log" "$out/logs/smoke-1.log"
expect_finished "$out" smoke-0 smoke-1
expect_same_results "$tmp/reference" "$out" smoke-0 smoke-1
# The report job started after the last task ended (second resolution).
last_end="$(for i in 0 1; do job_field "${array}_$i" EndTime; done | sort | tail -n 1)"
report_start="$(job_field "$report" StartTime)"
[[ ! "$report_start" < "$last_end" ]] ||
  fail "report job $report started at $report_start, before the last task ended ($last_end)"
expect_in "$out/report/table.md" smoke
! grep -q "Unfinished runs" "$out/report/table.md" || fail "the report lists unfinished runs"

step "ok ($((SECONDS - start_time)) s)"
