#!/usr/bin/env bash
# Runs every CONFIG x seed into its own run directory, locally in parallel or as a Slurm job array.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: scripts/sweep.sh [--jobs N] [--seeds LIST] [--out DIR] [--set key=value ...]
                        [--slurm [SBATCH_OPTION ...] [--]] CONFIG...

Runs fullcycle-train once per CONFIG x seed, into DIR/<config stem>-<seed>/ (with the log of the
run in DIR/logs/<config stem>-<seed>.log). A run whose directory holds summary.csv is finished
and skipped, so running the same command again resumes an interrupted sweep.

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
  --report       (local) build the report in DIR/report when all runs have finished
  -h, --help     this text

CONFIG is a path or a bare name among the shipped configs (e.g. paper/dqn_none.yaml).
Binaries: $FULLCYCLE_BIN if set, else build/release/apps, else fullcycle-train on PATH; if none
exists, the script installs the dependencies and builds build/release first.
EOF
}

die() {
  echo "sweep.sh: $*" >&2
  exit 2
}

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"  # nproc follows OMP_NUM_THREADS
seeds_spec="0"
out="runs/sweep"
slurm=0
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
    --slurm)
      slurm=1
      shift
      # sbatch options up to '--', a config, or one of this script's own options.
      while (($#)) && [[ "$1" == -* ]]; do
        case "$1" in
          --) shift; configs+=("$@"); set --; break ;;
          --jobs | --seeds | --out | --set | --report | --slurm | -h | --help) break ;;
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
for item in "${seed_items[@]}"; do
  if [[ "$item" =~ ^([0-9]+)-([0-9]+)$ ]]; then
    ((BASH_REMATCH[1] <= BASH_REMATCH[2])) || die "--seeds: empty range '$item'"
    for ((s = BASH_REMATCH[1]; s <= BASH_REMATCH[2]; ++s)); do add_seed "$((10#$s))"; done
  elif [[ "$item" =~ ^[0-9]+$ ]]; then
    add_seed "$((10#$item))"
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
    die "$config: no such config (neither a file nor a name under $root/configs)"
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
# finished run that another command made).
run_settings() {
  printf '%q ' "$@" "${sets[@]}"
  echo
}

# The task list: "config<TAB>seed<TAB>run name", finished runs left out.
names=()
declare -A stems=()
total=0
finished=0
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
    else
      run_settings "$config" "$seed" >"$settings"
      printf '%s\t%s\t%s\n' "$config" "$seed" "$name" >>"$tasks.tmp"
      names+=("$name")
    fi
  done
done
mv "$tasks.tmp" "$tasks"
pending=${#names[@]}
echo "sweep: $total runs in $out ($finished already finished, $pending to run)"

# The command of one run, as a shell-quoted string (shared by the local and Slurm paths).
run_command() {
  local config="$1" seed="$2" name="$3"
  printf 'exec env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 %q --config %q --seed %q --out %q' \
    "$bin/fullcycle-train" "$config" "$seed" "$out/$name"
  local arg
  for arg in "${sets[@]}"; do printf ' %q' "$arg"; done
  printf ' >%q 2>&1\n' "$out/logs/$name.log"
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
    cat >"$sub/task.sh" <<EOF
#!/usr/bin/env bash
# One run of the sweep: line SLURM_ARRAY_TASK_ID + 1 of commands.txt.
set -euo pipefail
line="\$(sed -n "\$((SLURM_ARRAY_TASK_ID + 1))p" $(printf '%q' "$sub/commands.txt"))"
[[ -n "\$line" ]] || { echo "no command for task \$SLURM_ARRAY_TASK_ID" >&2; exit 1; }
eval "\$line"
EOF
    array_job="$(sbatch --parsable --job-name=fullcycle-sweep --cpus-per-task=1 \
      --array="0-$((pending - 1))" --output="$sub/task-%a.out" "${sbatch_opts[@]}" \
      "$sub/task.sh")"
    array_job="${array_job%%;*}"
    echo "sweep: submitted job array $array_job ($pending tasks)"
  fi
  cat >"$sub/report.sh" <<EOF
#!/usr/bin/env bash
# Builds the sweep's report once the array is done (finished or not: missing runs are listed).
set -euo pipefail
$(report_command)
EOF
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
tick="${FULLCYCLE_SWEEP_TICK:-60}"
done_count=0
failed=()
declare -A running=()
ticker=""
start_time=$SECONDS

# "name 12.3%" from the newest progress line of a running run's log.
run_state() {
  local percent
  percent="$(tail -n 1 "$out/logs/$1.log" 2>/dev/null | grep -o '([0-9.]*%)' | tr -d '()')" || true
  printf '%s %s' "$1" "${percent:-starting}"
}

progress() {
  local states="" pid
  for pid in "${!running[@]}"; do states+=" [$(run_state "${running[$pid]}")]"; done
  local t=$((SECONDS - start_time))
  printf 'sweep: %d/%d finished, %d failed, %d running%s, %d:%02d:%02d elapsed\n' \
    $((finished + done_count)) "$total" "${#failed[@]}" "${#running[@]}" "$states" \
    $((t / 3600)) $((t / 60 % 60)) $((t % 60))
}

# Waits for a run to end (printing the summary every $tick s meanwhile) and records it.
reap_one() {
  local pid status
  while :; do
    if [[ -z "$ticker" ]]; then
      sleep "$tick" &
      ticker=$!
    fi
    status=0
    wait -n -p pid || status=$?
    if [[ "$pid" == "$ticker" ]]; then
      ticker=""
      progress
      continue
    fi
    local name="${running[$pid]}"
    unset "running[$pid]"
    if ((status == 0)) && [[ -f "$out/$name/summary.csv" ]]; then
      done_count=$((done_count + 1))
    else
      failed+=("$name")
      echo "sweep: $name failed (exit $status), see $out/logs/$name.log" >&2
    fi
    progress
    return
  done
}

trap 'echo "sweep: interrupted; run the same command again to resume" >&2; kill ${!running[*]} $ticker 2>/dev/null || true; wait; exit 130' INT TERM

while IFS=$'\t' read -r config seed name; do
  while ((${#running[@]} >= jobs)); do reap_one; done
  bash -c "$(run_command "$config" "$seed" "$name")" </dev/null &
  running[$!]="$name"
done <"$tasks"
while ((${#running[@]})); do reap_one; done
[[ -n "$ticker" ]] && kill "$ticker" 2>/dev/null

if ((${#failed[@]})); then
  echo "sweep: ${#failed[@]} run(s) failed: ${failed[*]}" >&2
fi
if ((report)); then
  if [[ -x "$bin/fullcycle-report" ]]; then
    eval "$(report_command)"
  else
    echo "sweep: $bin/fullcycle-report not found; no report built" >&2
  fi
fi
((${#failed[@]} == 0))
