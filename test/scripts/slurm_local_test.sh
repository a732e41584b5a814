#!/usr/bin/env bash
# scripts/slurm-local.sh touches only a directory that its 'start' set up: 'stop' and 'status'
# refuse any other (stop would otherwise end the Slurm and munge processes with a file open
# there), and 'start' refuses a non-empty one. Needs neither root nor Slurm.
# Usage: slurm_local_test.sh
set -euo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
init_tmp
slurm_local="$root/scripts/slurm-local.sh"

held=""
cleanup() {
  [[ -z "$held" ]] || kill "$held" 2>/dev/null || true
}

# expect_refused LOG ACTION DIR TEXT: slurm-local.sh ACTION DIR exits 2 with TEXT in one line.
expect_refused() {
  local log="$1" action="$2" dir="$3" text="$4" status=0
  bash "$slurm_local" "$action" "$dir" >"$log" 2>&1 || status=$?
  ((status == 2)) || { cat "$log" >&2; fail "$action $dir: exit $status, expected 2"; }
  [[ "$(wc -l <"$log")" -eq 1 ]] || { cat "$log" >&2; fail "$action $dir: more than one line"; }
  expect_in "$log" "slurm-local: " "$text"
}

step "stop refuses a directory that start did not set up, and ends nothing there"
# A process that looks like a Slurm daemon (its program is named slurmd) holding a file open under
# the directory, as the system's daemons do under /var.
foreign="$tmp/foreign"
mkdir -p "$foreign" "$tmp/bin"
cp "$(command -v sleep)" "$tmp/bin/slurmd"
"$tmp/bin/slurmd" 60 3>"$foreign/slurmd.log" &
held=$!
expect_refused "$tmp/stop.log" stop "$foreign" "was not set up by 'slurm-local.sh start'"
sleep 0.5
kill -0 "$held" 2>/dev/null || fail "stop ended a process it did not start"

step "status refuses it too"
expect_refused "$tmp/status.log" status "$foreign" "was not set up by 'slurm-local.sh start'"

step "start refuses a non-empty directory it did not set up"
expect_refused "$tmp/start.log" start "$foreign" "is not empty"
[[ ! -e "$foreign/slurm.conf" && ! -e "$foreign/.slurm-local" ]] ||
  fail "start wrote into $foreign"

step "a bad SLURM_LOCAL_REQUEUE_DELAY is refused"
status=0
SLURM_LOCAL_REQUEUE_DELAY=soon bash "$slurm_local" start "$tmp/new" >"$tmp/delay.log" 2>&1 ||
  status=$?
((status == 2)) || { cat "$tmp/delay.log" >&2; fail "exit $status, expected 2"; }
expect_in "$tmp/delay.log" "SLURM_LOCAL_REQUEUE_DELAY"
[[ ! -e "$tmp/new" ]] || fail "start made $tmp/new despite the bad delay"

step "ok"
