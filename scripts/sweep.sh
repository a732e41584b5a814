#!/usr/bin/env bash
# Runs every CONFIG x seed into its own run directory, locally in parallel or as a Slurm job array.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: scripts/sweep.sh [--jobs N] [--seeds LIST] [--out DIR] [--set key=value ...] [--report]
                        [--slurm [SBATCH_OPTION ...] [--]] [--signal-lead SECONDS] CONFIG...

Runs fullcycle-train once per CONFIG x seed, into DIR/<config stem>-<seed>/ (with the log of the
run in DIR/logs/<config stem>-<seed>.log). A run whose directory holds summary.csv is finished
and skipped; an unfinished one is run again with the same command, which resumes it from its
latest checkpoint. So running the same command again resumes an interrupted sweep.

Options:
  --jobs N       parallel runs on this machine (default: the number of cores); each run is
                 single-threaded (OPENBLAS_NUM_THREADS=1, one LibTorch thread)
  --seeds LIST   seeds, e.g. 0,1,2 or 0-4 or 0-2,7 (default: 0)
  --out DIR      sweep directory (default: runs/sweep)
  --set K=V      passed to every run as fullcycle-train --set K=V (repeatable)
  --slurm        submit one Slurm job array instead (sbatch --array, one task per pending run)
                 plus a job that builds the report (DIR/report) once the array is done.
                 Options after --slurm that start with '-' go to both sbatch calls, in the
                 --key=value form (e.g. --slurm --partition=short --time=02:00:00), up to
                 '--', a config or one of the options above.
  --signal-lead SECONDS
                 (--slurm) how long before a task's time limit Slurm warns it (default 120;
                 Slurm may warn up to 60 s earlier; 0: no warning). The warned task has its
                 run write a checkpoint, then requeues itself; the requeued task resumes.
                 Use this rather than sbatch's --signal: the task takes the warning as USR1.
  --report       (local) build the report in DIR/report when all runs have finished
  -h, --help     this text

Interrupting: Ctrl-C (or SIGTERM/SIGHUP) stops a local sweep: every running run finishes its
episode, writes a checkpoint and exits, and the sweep waits for them (a second Ctrl-C kills
them at once). Under Slurm, `scancel --batch --signal=USR1 JOB_TASK` checkpoints and requeues a
task by hand; a task that Slurm cancels, preempts or stops at its time limit checkpoints too
(Slurm requeues a preempted one if its site does so; otherwise the same command resumes it).

Exit status (local): 0 every run finished; 1 a run failed (the others went on); 2 bad usage or
input, nothing ran; 75 interrupted, no run failed: the same command resumes the sweep; 128+N a
second signal N killed the runs. With --slurm: 0 once the jobs are submitted, 2 bad usage.

CONFIG is a path or a name among the shipped configs (e.g. dqn_none.yaml or
variants/textbook_dqn_none.yaml; fullcycle-train --list-configs lists them).
Binaries: $FULLCYCLE_BIN if set, else build/release/apps, else fullcycle-train on PATH; if none
exists, the script installs the dependencies and builds build/release first. Needs bash 5.1.
EOF
}

die() {
  echo "sweep.sh: $*" >&2
  exit 2
}

# wait -n -p (bash 5.1) reaps the runs.
((BASH_VERSINFO[0] > 5 || (BASH_VERSINFO[0] == 5 && BASH_VERSINFO[1] >= 1))) ||
  die "needs bash >= 5.1 (for wait -n -p), this is bash $BASH_VERSION"

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"  # nproc follows OMP_NUM_THREADS
seeds_spec="0"
out="runs/sweep"
slurm=0
signal_lead=120
signal_lead_given=0
report=0
sets=()
sbatch_opts=()
configs=()

while (($#)); do
  case "$1" in
    --jobs) (($# >= 2)) || die "--jobs needs a value"; jobs="$2"; shift 2 ;;
    --seeds) (($# >= 2)) || die "--seeds needs a value"; seeds_spec="$2"; shift 2 ;;
    --out) (($# >= 2)) || die "--out needs a value"; out="$2"; shift 2 ;;
    --set) (($# >= 2)) || die "--set needs key=value"; sets+=(--set "$2"); shift 2 ;;
    --report) report=1; shift ;;
    --signal-lead)
      (($# >= 2)) || die "--signal-lead needs a value"
      signal_lead="$2"
      signal_lead_given=1
      shift 2
      ;;
    --slurm)
      slurm=1
      shift
      # sbatch options up to '--', a config, or one of this script's own options.
      while (($#)) && [[ "$1" == -* ]]; do
        case "$1" in
          --) shift; configs+=("$@"); set --; break ;;
          --jobs | --seeds | --out | --set | --report | --slurm | --signal-lead | -h | --help) break ;;
        esac
        sbatch_opts+=("$1")
        shift
      done
      ;;
    -h | --help) usage; exit 0 ;;
    --) shift; configs+=("$@"); break ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) configs+=("$1"); shift ;;
  esac
done
((${#configs[@]})) || die "no CONFIG given (see --help)"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs: expected a positive integer, got '$jobs'"
if ! [[ "$signal_lead" =~ ^[0-9]{1,5}$ ]] || ((10#$signal_lead > 65535)); then
  die "--signal-lead: expected seconds from 0 to 65535, got '$signal_lead'"
fi
signal_lead=$((10#$signal_lead))
((slurm || !signal_lead_given)) || die "--signal-lead goes with --slurm"

# "0-2,7" -> 0 1 2 7 (each seed once)
seeds=()
declare -A seen_seed=()
add_seed() {
  if [[ -z "${seen_seed[$1]:-}" ]]; then
    seen_seed[$1]=1
    seeds+=("$1")
  fi
}
[[ -n "$seeds_spec" ]] || die "--seeds: empty list"
IFS=',' read -r -a seed_items <<<"$seeds_spec"
# Decimal even with leading zeros (bash arithmetic reads 08 as octal); 18 digits fit in 64 bits.
for item in "${seed_items[@]}"; do
  if [[ "$item" =~ ^0*([0-9]{1,18})-0*([0-9]{1,18})$ ]]; then
    first=$((10#${BASH_REMATCH[1]}))
    last=$((10#${BASH_REMATCH[2]}))
    ((first <= last)) || die "--seeds: empty range '$item'"
    for ((s = first; s <= last; ++s)); do add_seed "$s"; done
  elif [[ "$item" =~ ^0*([0-9]{1,18})$ ]]; then
    add_seed "$((10#${BASH_REMATCH[1]}))"
  else
    die "--seeds: expected numbers and ranges like 0,1,2 or 0-4, got '$seeds_spec'"
  fi
done

# Resolve every config now, so a typo fails before anything runs.
config_paths=()
for config in "${configs[@]}"; do
  if [[ -f "$config" ]]; then
    config_paths+=("$(cd "$(dirname "$config")" && pwd)/$(basename "$config")")
  elif [[ -f "$root/configs/$config" ]]; then
    config_paths+=("$root/configs/$config")
  else
    die "$config: no such config (neither a file nor a name under $root/configs; the former" \
      "configs/paper/<cell>.yaml are configs/<cell>.yaml now, the former textbook configs" \
      "configs/variants/textbook_*.yaml)"
  fi
done

# The binaries: one directory holding fullcycle-train and fullcycle-report.
if [[ -n "${FULLCYCLE_BIN:-}" ]]; then
  bin="$FULLCYCLE_BIN"
elif [[ -x "$root/build/release/apps/fullcycle-train" ]]; then
  bin="$root/build/release/apps"
elif command -v fullcycle-train >/dev/null; then
  bin="$(dirname "$(command -v fullcycle-train)")"
else
  echo "sweep: no fullcycle-train built yet: installing and building build/release first" >&2
  bash "$root/scripts/install-deps.sh" && bash "$root/scripts/build.sh" release ||
    die "the build failed; fix it or set FULLCYCLE_BIN to a directory with fullcycle-train"
  bin="$root/build/release/apps"
fi
bin="$(cd "$bin" && pwd)"
[[ -x "$bin/fullcycle-train" ]] || die "$bin/fullcycle-train is not an executable"

mkdir -p "$out/logs"
out="$(cd "$out" && pwd)"
exec 9>"$out/.sweep.lock"
flock -n 9 || die "another sweep is using $out (lock $out/.sweep.lock)"

# What makes a run: its config, seed and overrides (kept in logs/<run>.settings, to notice a
# finished or checkpointed run that another command made).
run_settings() {
  printf '%q ' "$@" "${sets[@]}"
  echo
}

# The task list: "config<TAB>seed<TAB>run name", finished runs left out. An unfinished run with
# a checkpoint resumes from it (fullcycle-train refuses one of another config), so its settings
# file keeps what it was started with.
names=()
declare -A stems=()
total=0
finished=0
resuming=0
tasks="$out/tasks.tsv"
: >"$tasks.tmp"
for config in "${config_paths[@]}"; do
  stem="$(basename "$config")"
  stem="${stem%.yaml}"
  stem="${stem%.yml}"
  [[ -z "${stems[$stem]:-}" ]] || die "$config and ${stems[$stem]} share the run name $stem"
  stems[$stem]="$config"
  for seed in "${seeds[@]}"; do
    name="$stem-$seed"
    total=$((total + 1))
    settings="$out/logs/$name.settings"
    if [[ -f "$out/$name/summary.csv" ]]; then
      finished=$((finished + 1))
      if [[ -f "$settings" && "$(cat "$settings")" != "$(run_settings "$config" "$seed")" ]]; then
        echo "sweep: warning: $name finished with other settings ($(cat "$settings")); kept" \
          "as is (delete $out/$name to run it again)" >&2
      fi
    elif [[ -f "$settings" && -n "$(ls -A "$out/$name/checkpoints" 2>/dev/null)" ]]; then
      resuming=$((resuming + 1))
      if [[ "$(cat "$settings")" != "$(run_settings "$config" "$seed")" ]]; then
        echo "sweep: warning: $name has a checkpoint made with other settings ($(cat \
          "$settings")); fullcycle-train resumes it only if the config is the same (delete" \
          "$out/$name to start it afresh)" >&2
      fi
    else
      [[ -z "$(ls -A "$out/$name/checkpoints" 2>/dev/null)" ]] || resuming=$((resuming + 1))
      run_settings "$config" "$seed" >"$settings"
    fi
    if [[ ! -f "$out/$name/summary.csv" ]]; then
      printf '%s\t%s\t%s\n' "$config" "$seed" "$name" >>"$tasks.tmp"
      names+=("$name")
    fi
  done
done
mv "$tasks.tmp" "$tasks"
pending=${#names[@]}
resume_note=""
((resuming == 0)) || resume_note=", $resuming of them from a checkpoint"
echo "sweep: $total runs in $out ($finished already finished, $pending to run$resume_note)"

# The command of one run, as a shell-quoted string (shared by the local and Slurm paths).
run_command() {
  local config="$1" seed="$2" name="$3"
  printf 'exec env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 %q --config %q --seed %q --out %q' \
    "$bin/fullcycle-train" "$config" "$seed" "$out/$name"
  local arg
  for arg in "${sets[@]}"; do printf ' %q' "$arg"; done
  # Appended: a resumed run's log follows the interrupted one's.
  printf ' >>%q 2>&1\n' "$out/logs/$name.log"
}

report_command() {
  printf '%q %q --out %q' "$bin/fullcycle-report" "$out" "$out/report"
}

if ((slurm)); then
  command -v sbatch >/dev/null || die "--slurm: sbatch not found (is Slurm installed?)"
  # Each submission has its own directory, so a later one never changes an earlier one's tasks.
  sub="$out/slurm/$(date -u +%Y%m%dT%H%M%S)-$$"
  mkdir -p "$sub"
  array_job=""
  if ((pending)); then
    # One line per task; task i runs line i+1.
    while IFS=$'\t' read -r config seed name; do
      run_command "$config" "$seed" "$name" >>"$sub/commands.txt"
    done <"$tasks"
    {
      echo '#!/usr/bin/env bash'
      printf 'commands=%q\n' "$sub/commands.txt"
      cat <<'EOF'
# One run of the sweep: line SLURM_ARRAY_TASK_ID + 1 of $commands, run in the background so that
# this shell can take signals meanwhile.
# - USR1 (sbatch --signal=B:USR1@LEAD before the time limit, or scancel --batch --signal=USR1):
#   the run is told to checkpoint (TERM); once it has (exit 75) the task requeues itself, and the
#   requeued task resumes the run.
# - TERM (Slurm cancels, preempts or times out the job): Slurm signals the run too, so it is not
#   forwarded (a second TERM would stop the run before its checkpoint); the run checkpoints and
#   the task ends with 75, requeued only if Slurm does so.
set -euo pipefail
line="$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$commands")"
[[ -n "$line" ]] || { echo "task.sh: no command for task $SLURM_ARRAY_TASK_ID" >&2; exit 1; }
task="${SLURM_ARRAY_JOB_ID:-$SLURM_JOB_ID}${SLURM_ARRAY_JOB_ID:+_$SLURM_ARRAY_TASK_ID}"
echo "task.sh: task $task (job $SLURM_JOB_ID, restart ${SLURM_RESTART_COUNT:-0}) on $(hostname) at $(date '+%F %T')"
# The traps only take note; the loop below acts, so that the run gets at most one TERM.
trapped=0
warned=0
trap 'trapped=1; warned=1' USR1
trap 'trapped=1' TERM INT
bash -c "$line" </dev/null &
pid=$!
told=0
while :; do
  if ((warned && !told)); then
    told=1
    echo "task.sh: warned (USR1) at $(date '+%F %T'): asking the run to checkpoint"
    kill -TERM "$pid" 2>/dev/null || true
  fi
  trapped=0
  status=0
  wait "$pid" || status=$?
  # A trapped signal interrupts wait (status > 128) while the run goes on: wait again.
  ((trapped && status > 128)) || break
done
if ((status == 75)); then
  if ((warned)); then
    echo "task.sh: the run checkpointed; requeueing $task to resume it"
    scontrol requeue "$task" && exit 0
    echo "task.sh: scontrol requeue $task failed; the same sweep command resumes the run" >&2
  else
    echo "task.sh: the run was interrupted and checkpointed (exit 75)" >&2
  fi
fi
exit "$status"
EOF
    } >"$sub/task.sh"
    # --requeue: requeueable even where the cluster's JobRequeue=0; append: a requeued task's
    # output follows the first one's.
    signal=()
    ((signal_lead == 0)) || signal=(--signal="B:USR1@$signal_lead")
    array_job="$(sbatch --parsable --job-name=fullcycle-sweep --cpus-per-task=1 \
      --array="0-$((pending - 1))" --output="$sub/task-%a.out" --open-mode=append --requeue \
      "${signal[@]}" "${sbatch_opts[@]}" "$sub/task.sh")"
    array_job="${array_job%%;*}"
    echo "sweep: submitted job array $array_job ($pending tasks)"
  fi
  cat >"$sub/report.sh" <<EOF
#!/usr/bin/env bash
# Builds the sweep's report once the array is done (finished or not: missing runs are listed).
set -euo pipefail
$(report_command)
EOF
  # afterany waits for requeued tasks too: a requeued task is pending again, not ended.
  dependency=()
  [[ -n "$array_job" ]] && dependency=(--dependency="afterany:$array_job")
  report_job="$(sbatch --parsable --job-name=fullcycle-report --cpus-per-task=1 \
    --output="$sub/report.out" "${dependency[@]}" "${sbatch_opts[@]}" \
    "$sub/report.sh")"
  report_job="${report_job%%;*}"
  echo "sweep: submitted report job $report_job -> $out/report"
  exit 0
fi

# Local: at most $jobs runs at a time; a one-line summary when a run ends and every $tick s.
# Each run has its own session (setsid), so that a Ctrl-C on the terminal reaches only this
# script, which then sends each run a single TERM (a second one would stop it before its
# checkpoint).
command -v setsid >/dev/null || die "setsid not found (util-linux)"
tick="${FULLCYCLE_SWEEP_TICK:-60}"
done_count=0
failed=()
interrupted=()
declare -A running=() # pid -> run name
declare -A told=()    # pid -> 1 once sent TERM, 2 once sent KILL
ticker=""
start_time=$SECONDS
signals=0     # how many INT/TERM/HUP this script got
last_signal=0 # the number of the last one

# "name 12.3%" from the newest progress line of a running run's log.
run_state() {
  local percent
  percent="$(tail -n 1 "$out/logs/$1.log" 2>/dev/null | grep -o '([0-9.]*%)' | tr -d '()')" || true
  printf '%s %s' "$1" "${percent:-starting}"
}

progress() {
  local states="" pid stopped=""
  for pid in "${!running[@]}"; do states+=" [$(run_state "${running[$pid]}")]"; done
  ((${#interrupted[@]} == 0)) || stopped=", ${#interrupted[@]} interrupted"
  local t=$((SECONDS - start_time))
  printf 'sweep: %d/%d finished, %d failed%s, %d running%s, %d:%02d:%02d elapsed\n' \
    $((finished + done_count)) "$total" "${#failed[@]}" "$stopped" "${#running[@]}" "$states" \
    $((t / 3600)) $((t / 60 % 60)) $((t % 60))
}

# After the first INT/TERM/HUP every running run gets one TERM (it checkpoints and stops), after
# the next one its process group gets KILL; once each.
tell_runs() {
  local level=$((signals >= 2 ? 2 : 1)) pid
  for pid in "${!running[@]}"; do
    ((${told[$pid]:-0} < level)) || continue
    told[$pid]=$level
    if ((level == 1)); then
      kill -TERM "$pid" 2>/dev/null || true
    else
      kill -KILL -- "-$pid" 2>/dev/null || kill -KILL "$pid" 2>/dev/null || true
    fi
  done
}

# shellcheck disable=SC2317  # called by the traps below
on_signal() {
  signals=$((signals + 1))
  last_signal="$1"
  if ((signals == 1)); then
    echo "sweep: interrupted: ${#running[@]} running run(s) write a checkpoint and stop (again" \
      "to kill them at once); the same command resumes the sweep" >&2 || true
  else
    echo "sweep: killing ${#running[@]} run(s)" >&2 || true
  fi
  tell_runs
}
trap 'on_signal 2' INT
trap 'on_signal 15' TERM
trap 'on_signal 1' HUP

# record PID STATUS: a run has ended.
record() {
  local pid="$1" status="$2" name="${running[$1]}"
  unset "running[$pid]" "told[$pid]"
  if ((status == 0)) && [[ -f "$out/$name/summary.csv" ]]; then
    done_count=$((done_count + 1))
  elif ((status == 75)); then
    interrupted+=("$name")
    echo "sweep: $name interrupted (resumable), see $out/logs/$name.log" >&2
  elif ((signals && status > 128)); then
    interrupted+=("$name")
    echo "sweep: $name killed (signal $((status - 128))) by the interruption; the same" \
      "command runs it again (from its latest checkpoint if it has one)" >&2
  else
    failed+=("$name")
    echo "sweep: $name failed (exit $status), see $out/logs/$name.log" >&2
  fi
  progress
}

# Records the runs that are gone. Needed besides wait -n: once bash has printed the "Killed" line
# of a run that a signal ended, wait -n no longer reports it (wait PID still does).
record_gone() {
  local pid status
  for pid in "${!running[@]}"; do
    ! kill -0 "$pid" 2>/dev/null || continue
    status=0
    wait "$pid" || status=$?
    record "$pid" "$status"
  done
}

# Waits until a run ends (printing the summary every $tick s meanwhile) and records it; returns
# early when a signal interrupts the wait. Once interrupted, it polls (the runs stop within a
# second or so).
reap_one() {
  local pid status before=${#running[@]}
  while :; do
    record_gone
    ((${#running[@]} == before)) || return 0
    if ((signals)); then
      sleep 0.2 || true
      continue
    fi
    if [[ -z "$ticker" ]]; then
      sleep "$tick" &
      ticker=$!
    fi
    status=0
    pid=""
    wait -n -p pid || status=$?
    # No pid: a trapped signal interrupted the wait (the trap has run).
    [[ -n "${pid:-}" ]] || return 0
    if [[ "$pid" == "$ticker" ]]; then
      ticker=""
      progress
      continue
    fi
    record "$pid" "$status"
    return 0
  done
}

while ((signals == 0)) && IFS=$'\t' read -r config seed name; do
  while ((${#running[@]} >= jobs && signals == 0)); do reap_one; done
  ((signals == 0)) || break
  setsid bash -c "$(run_command "$config" "$seed" "$name")" </dev/null &
  running[$!]="$name"
  # A signal between the start and the line above found the run missing from the list.
  ((signals == 0)) || tell_runs
done <"$tasks"
while ((${#running[@]})); do reap_one; done
[[ -z "$ticker" ]] || kill "$ticker" 2>/dev/null || true

if ((${#failed[@]})); then
  echo "sweep: ${#failed[@]} run(s) failed: ${failed[*]}" >&2
fi
if ((${#interrupted[@]})); then
  echo "sweep: ${#interrupted[@]} run(s) interrupted: ${interrupted[*]}; run the same command" \
    "again to resume" >&2
fi
if ((report && signals == 0)); then
  if [[ -x "$bin/fullcycle-report" ]]; then
    eval "$(report_command)"
  else
    echo "sweep: $bin/fullcycle-report not found; no report built" >&2
  fi
fi
((${#failed[@]} == 0)) || exit 1
((signals < 2)) || exit $((128 + last_signal))
((signals == 0 && ${#interrupted[@]} == 0)) || exit 75
exit 0
