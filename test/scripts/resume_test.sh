#!/usr/bin/env bash
# fullcycle-train's resume: runs interrupted by SIGKILL at many moments (mid-checkpoint too), by
# SIGTERM and SIGINT, by a full disk, or resumed from a corrupted checkpoint end with the same
# episodes.csv, summary.csv (but the wall-clock columns) and model.pt as an uninterrupted run;
# a diverging run stops with one line and keeps its last good checkpoint.
# Usage: resume_test.sh BIN_DIR kill|faults
set -euo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
mode="${2:-}"
[[ "$mode" == kill || "$mode" == faults ]] || { echo "usage: $0 BIN_DIR kill|faults" >&2; exit 2; }
init_test "$1"
config="$root/test/scripts/resume.yaml"
updates=6000

# train ARGS...: fullcycle-train on the test's config; train_bg: in the background, $! its PID.
train() { "$bin/fullcycle-train" --config "$config" --quiet "$@"; }
train_bg() { "$bin/fullcycle-train" --config "$config" --quiet "$@" & }

# same_as_reference DIR: the run's outputs equal the uninterrupted run's.
same_as_reference() {
  local dir="$1"
  [[ -f "$dir/summary.csv" ]] || fail "$dir: no summary.csv"
  cmp -s <(cut -d, -f1-10 "$tmp/ref/episodes.csv") <(cut -d, -f1-10 "$dir/episodes.csv") ||
    fail "$dir/episodes.csv differs from the uninterrupted run's"
  cmp -s <(cut -d, -f1-11 "$tmp/ref/summary.csv") <(cut -d, -f1-11 "$dir/summary.csv") ||
    fail "$dir/summary.csv differs from the uninterrupted run's"
  cmp -s "$tmp/ref/model.pt" "$dir/model.pt" || fail "$dir/model.pt differs"
}

# newest_update DIR: the update count of the newest checkpoint (0 if none).
newest_update() {
  local f best=0 n
  for f in "$1"/checkpoints/update_*_episode_*.pt; do
    [[ -e "$f" ]] || continue
    n="${f##*/update_}"
    n="${n%%_*}"
    ((n > best)) && best=$n
  done
  echo "$best"
}

# timed CMD...: runs CMD (stdout dropped, stderr in $tmp/err) and sets cpu_ms to the CPU time
# (user + system) it took: unlike the wall clock, hardly moved by other load on the machine.
timed() {
  local TIMEFORMAT='%3U %3S' report status=0
  report="$( { time "$@" >/dev/null 2>"$tmp/err"; } 2>&1)" || status=$?
  ((status == 0)) || { cat "$tmp/err" >&2; fail "$*: exit $status"; }
  local user="${report% *}" sys="${report#* }"
  cpu_ms=$((10#${user/./} + 10#${sys/./}))
}

step "uninterrupted reference run"
timed train --out "$tmp/ref"
ref_ms=$cpu_ms

# kill_at DIR MODE: starts the run in DIR and SIGKILLs it: "early" 0.1 s after the start,
# "write" while its next checkpoint is being written (the temporary file exists), or a number:
# a few milliseconds after its newest checkpoint has reached that update. Sets $landed to 1
# if the process was still alive when killed.
kill_at() {
  local dir="$1" mode="$2" pid polls=0
  train_bg --out "$dir" >"$tmp/out" 2>"$tmp/err"
  pid=$!
  case "$mode" in
    early) sleep 0.1 ;;
    write)
      while kill -0 "$pid" 2>/dev/null && ! compgen -G "$dir/checkpoints/*.tmp" >/dev/null; do
        ((++polls < 5000000)) || break
      done
      ;;
    *)
      while kill -0 "$pid" 2>/dev/null && (($(newest_update "$dir") < mode)); do sleep 0.005; done
      sleep "0.00$((RANDOM % 10))"
      ;;
  esac
  landed=0
  kill -9 "$pid" 2>/dev/null && landed=1
  local status=0
  wait "$pid" || status=$?
  ((status == 0 || status == 137)) || { cat "$tmp/err" >&2; fail "$mode: exit $status"; }
  resumed+=("$(sed -nE 's/.*resuming from update ([0-9]+).*/\1/p' "$tmp/err")")
}

kill_test() {
  local dir="$tmp/killed" kills=0 mid_checkpoint=0 k mode resumed=()
  # Kills spread over the run: at start-up, then after each twelfth of the updates, every
  # third one while a checkpoint is written.
  for k in early early 1 2 3 4 5 6 7 8 9 10 11; do
    mode="$k"
    [[ "$k" == early ]] || mode=$((k * updates / 12))
    kill_at "$dir" "$mode"
    kills=$((kills + landed))
    if [[ "$k" != early ]] && ((k % 3 == 0)); then
      kill_at "$dir" write
      kills=$((kills + landed))
      mid_checkpoint=$((mid_checkpoint + landed))
    fi
  done
  train --out "$dir" >/dev/null 2>"$tmp/err"
  step "$kills kills ($mid_checkpoint while a checkpoint was written); resumed from updates:" \
    "${resumed[*]}"
  ((kills >= 10)) || fail "only $kills kills landed before the run finished"
  ((mid_checkpoint >= 2)) || fail "only $mid_checkpoint kills landed during a checkpoint write"
  same_as_reference "$dir"
  [[ -z "$(ls "$dir/checkpoints")" ]] || fail "a finished run kept its resumable checkpoints"
}

term_test() {
  local dir="$tmp/term" status=0
  train_bg --out "$dir" >"$tmp/out" 2>"$tmp/err"
  local pid=$!
  while kill -0 "$pid" 2>/dev/null && (($(newest_update "$dir") < updates * 8 / 10)); do
    sleep 0.01
  done
  kill -TERM "$pid"
  wait "$pid" || status=$?
  ((status == 75)) || { cat "$tmp/err" >&2; fail "SIGTERM: exit $status, expected 75"; }
  expect_in "$tmp/err" "SIGTERM: stopped at update" "run the same command again to resume"
  expect_in "$dir/train.log" "SIGTERM: stopped at update"
  timed train --out "$dir"
  local resume_ms=$cpu_ms
  expect_in "$tmp/err" "resuming from update"
  same_as_reference "$dir"
  step "SIGTERM at >= 80%: exit 75, the last start took $resume_ms ms of CPU (whole run ${ref_ms} ms)"
  # The remaining 20% plus start-up, well below the whole run.
  ((resume_ms < ref_ms * 6 / 10)) ||
    fail "the resumed start took $resume_ms ms, the whole run $ref_ms ms"

  # A second signal stops at once.
  dir="$tmp/int"
  train_bg --out "$dir" >/dev/null 2>&1
  pid=$!
  # Once training runs (the handlers are installed by then).
  while kill -0 "$pid" 2>/dev/null && (($(newest_update "$dir") < 500)); do sleep 0.01; done
  # Both signals pending at once (the process stopped meanwhile): the first sets the stop
  # request, the second ends the process (two of one kind would merge into one).
  kill -STOP "$pid"
  kill -INT "$pid"
  kill -TERM "$pid"
  kill -CONT "$pid"
  status=0
  wait "$pid" || status=$?
  ((status == 130 || status == 143)) || fail "SIGINT then SIGTERM: exit $status, expected 130/143"
  train --out "$dir" >/dev/null 2>&1
  same_as_reference "$dir"
}

# Interrupts a run in DIR with SIGTERM once its newest checkpoint has passed UPDATE.
interrupt_after() {
  local dir="$1" update="$2" status=0
  train_bg --out "$dir" >/dev/null 2>&1
  local pid=$!
  while kill -0 "$pid" 2>/dev/null && (($(newest_update "$dir") < update)); do sleep 0.01; done
  kill -TERM "$pid"
  wait "$pid" || status=$?
  ((status == 75)) || fail "SIGTERM: exit $status, expected 75"
}

corrupt_test() {
  local dir="$tmp/corrupt" newest status=0
  interrupt_after "$dir" 3000
  newest="$(ls -t "$dir"/checkpoints/*.pt | head -n 1)"
  # 50 bytes in the middle of the newest checkpoint's largest tensor data.
  printf '%050d' 7 | dd of="$newest" bs=1 seek=$(($(stat -c %s "$newest") / 2)) conv=notrunc \
    status=none
  train --out "$dir" >/dev/null 2>"$tmp/err"
  expect_in "$tmp/err" "$newest: checksum mismatch" "not resuming from it, trying an older one" \
    "resuming from update"
  same_as_reference "$dir"

  # Every checkpoint unreadable: refused with one line, exit 2.
  dir="$tmp/all_bad"
  interrupt_after "$dir" 1000
  for newest in "$dir"/checkpoints/*.pt; do head -c 1000 "$newest" >"$newest.cut"; mv "$newest.cut" "$newest"; done
  train --out "$dir" >/dev/null 2>"$tmp/err" || status=$?
  ((status == 2)) || fail "no loadable checkpoint: exit $status, expected 2"
  expect_in "$tmp/err" "no checkpoint of this run loads" "--force"
}

config_test() {
  local dir="$tmp/other" status=0
  interrupt_after "$dir" 500
  cp "$dir/episodes.csv" "$tmp/episodes.before"
  train --out "$dir" --set agent.lr=0.002 >/dev/null 2>"$tmp/err" || status=$?
  ((status == 2)) || fail "another config: exit $status, expected 2"
  (($(wc -l <"$tmp/err") == 1)) || fail "another config: more than one line on stderr"
  expect_in "$tmp/err" "agent.lr (saved 0.001, now 0.002)"
  cmp -s "$dir/episodes.csv" "$tmp/episodes.before" || fail "the refused resume changed episodes.csv"
  status=0
  train --out "$dir" --seed 3 >/dev/null 2>"$tmp/err" || status=$?
  ((status == 2)) || fail "another seed: exit $status, expected 2"
  expect_in "$tmp/err" "seed (saved 0, now 3)"
  # The checkpoint cadence may change.
  train --out "$dir" --set run.checkpoint_every=100 >/dev/null 2>&1
  same_as_reference "$dir"
}

divergence_test() {
  local dir="$tmp/diverged" status=0
  # A huge learning rate makes the loss overflow after a few updates; a checkpoint is written
  # at every episode end, warm-up included.
  train --out "$dir" --set agent.lr=1e12 --set run.checkpoint_minutes=1e-9 >/dev/null \
    2>"$tmp/err" || status=$?
  ((status == 1)) || fail "divergence: exit $status, expected 1"
  (($(wc -l <"$tmp/err") == 1)) || { cat "$tmp/err" >&2; fail "divergence: not one line"; }
  expect_in "$tmp/err" "diverged at update" "the loss is" "last good checkpoint: $dir/checkpoints/"
  expect_in "$dir/failed.txt" "diverged at update"
  expect_in "$dir/train.log" "diverged at update"
  [[ ! -f "$dir/summary.csv" ]] || fail "a diverged run wrote summary.csv"
  local good
  good="$(sed -nE 's/.*last good checkpoint: ([^ ;]*).*/\1/p' "$tmp/err")"
  [[ -f "$good" ]] || fail "the last good checkpoint $good is gone"
  if [[ -x "$bin/fullcycle-report" ]]; then
    "$bin/fullcycle-report" "$tmp" --out "$tmp/report" --no-plots >/dev/null
    expect_in "$tmp/report/runs.csv" "$dir,resume,double_dqn,fullcycle,0,failed"
    expect_in "$tmp/report/table.md" "failed: \`diverged at update"
  fi
}

disk_test() {
  local dir="$tmp/full" status=0
  # A file size limit of 600 KiB: the first resumable checkpoint (1.2 MB) cannot be written.
  (ulimit -f 600 && exec "$bin/fullcycle-train" --config "$config" --quiet --out "$dir") \
    >/dev/null 2>"$tmp/err" || status=$?
  ((status == 1)) || { cat "$tmp/err" >&2; fail "full disk: exit $status, expected 1"; }
  (($(wc -l <"$tmp/err") == 1)) || { cat "$tmp/err" >&2; fail "full disk: not one line"; }
  expect_in "$tmp/err" "write failed: File too large"
  train --out "$dir" >/dev/null 2>&1
  same_as_reference "$dir"

  # An output directory that cannot be created: one line, exit 2, nothing written.
  status=0
  : >"$tmp/a_file"
  train --out "$tmp/a_file/run" >/dev/null 2>"$tmp/err" || status=$?
  ((status == 2)) || fail "unwritable directory: exit $status, expected 2"
  (($(wc -l <"$tmp/err") == 1)) || fail "unwritable directory: not one line"
  expect_in "$tmp/err" "$tmp/a_file/run: cannot prepare the run directory"
}

if [[ "$mode" == kill ]]; then
  kill_test
  term_test
else
  corrupt_test
  config_test
  divergence_test
  disk_test
fi
step "passed"
