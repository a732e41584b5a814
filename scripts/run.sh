#!/usr/bin/env bash
# The main job from a fresh clone: installs what is missing, builds the apps it uses (release,
# without the test suite), trains one config and says where the results are and how to look at
# them. Usage: scripts/run.sh [CONFIG] [fullcycle-train options...]
# Default CONFIG (also when the first argument is an option): configs/dqn_fullcycle.yaml, the
# paper's FullCycle DQN. CONFIG is a path (from the current directory or the repository's root)
# or a shipped config's name (fullcycle-train --list-configs lists them).
# The run directory is fullcycle-train's: runs/<config name>-<seed> under the repository's root
# unless --out says otherwise (relative to the root). The exit code is fullcycle-train's.
set -euo pipefail
config="${1:-}"
if [[ "$config" == -* ]]; then
  config=""  # options only: the default config with them
elif [[ $# -gt 0 ]]; then
  shift
fi
if [[ -n "$config" && -f "$config" ]]; then
  config="$(cd "$(dirname "$config")" && pwd)/$(basename "$config")"
fi
caller_dir="$PWD"
cd "$(dirname "$0")/.."
root="$PWD"
[[ -n "$config" ]] || config=configs/dqn_fullcycle.yaml

apps=(fullcycle-train fullcycle-eval fullcycle-report fullcycle-view)
bash scripts/install-deps.sh
cmake --preset release -DFULLCYCLE_BUILD_TESTS=OFF >/dev/null
cmake --build --preset release -j "$(nproc)" --target "${apps[@]}"
bin=build/release/apps

# A path as the caller can use it: relative to the root when the caller is there.
shown() {
  case "$1" in
    /*) echo "$1" ;;
    *) if [[ "$caller_dir" == "$root" ]]; then echo "$1"; else echo "$root/$1"; fi ;;
  esac
}

# fullcycle-train's last stdout line names the run directory: "<name>: ALP ... -> DIR".
summary="$(mktemp "${TMPDIR:-/tmp}/fullcycle-run.XXXXXX")"
trap 'rm -f "$summary"' EXIT
status=0
"$bin/fullcycle-train" --config "$config" "$@" | tee -i "$summary" || status=$?
[[ $status -eq 0 ]] || exit "$status"
line="$(tail -n 1 "$summary")"
run_dir="${line##* -> }"
[[ "$run_dir" != "$line" && -d "$run_dir" ]] || exit 0  # e.g. --help: nothing was trained
run_dir="$(shown "$run_dir")"
cat <<EOF

Results in $run_dir/:
  summary.csv   the five metrics (ALP, FSE, ASP, RR, SR) and totals of the run
  episodes.csv  one row per episode; config.yaml the resolved config; train.log the log
  model.pt      the trained agent
Look at them:
  column -s, -t $run_dir/summary.csv
  $(shown "$bin/fullcycle-report") $run_dir --out $run_dir-report
      (table.md, table.csv, runs.csv, curves/*.png: the learning curves)
  $(shown "$bin/fullcycle-eval") --checkpoint $run_dir/model.pt --config $run_dir/config.yaml
      (the trained agent's greedy policy on 100 fresh episodes, without learning)
  $(shown "$bin/fullcycle-eval") --checkpoint $run_dir/model.pt --config $run_dir/config.yaml --episodes 3 --record $run_dir-episodes
  $(shown "$bin/fullcycle-view") $run_dir-episodes --out $run_dir-episodes.html
      (three of its episodes, to watch in a browser: the road, the attacks, its decisions)
EOF
