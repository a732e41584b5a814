#!/usr/bin/env bash
# The runs behind docs/results.md, end to end and resumable: the Table 2 grid with seeds, the
# ablations, the test-time matrix and the reports.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: scripts/grid.sh [--out DIR] [--jobs N] [--ablation-algorithms LIST] [PART...]

Runs the experiments of docs/results.md with scripts/sweep.sh, fullcycle-eval --matrix and
fullcycle-report. Every part resumes: finished runs and evaluated agents are skipped, so the
same command continues an interrupted grid (Ctrl-C checkpoints the running runs).

PART (default: all of them, in this order):
  main       the 15 cells of configs/ at 200,000 updates, seeds 0-2, DuDQN also seeds 3-4
             (DIR/main)
  ablations  at 200,000 updates, seeds 0-2, for each algorithm of --ablation-algorithms:
             run.success_rule=clear_road on its 5 cells (DIR/abl-clear); FGSM with
             loss neg_max_q on its observation and FullCycle cells (DIR/abl-negq); the action
             attack with layout reference and env.vehicles_count 25 on its action and
             FullCycle cells (DIR/abl-ref); FullCycle with the reward attack's r_max kept for
             the whole run, scope run (DIR/abl-scope)
  eval       fullcycle-eval --matrix over DIR/main (100 episodes per test-time setting)
  report     fullcycle-report of DIR/main and of each ablation directory (DIR/report/<part>)

Options:
  --out DIR    where the runs go (default /var/tmp/fullcycle-grid); keep it outside the work
               tree: the full grid is about 1 GB
  --jobs N     parallel runs (default: the number of cores)
  --ablation-algorithms LIST
               comma-separated among dqn, ddqn, dueling (default dueling,dqn)
  -h, --help   this text

DIR/phases.log gets a line with the wall time of every part and ablation. Binaries as in
scripts/sweep.sh ($FULLCYCLE_BIN, else build/release/apps, else built first).
EOF
}

die() {
  echo "grid.sh: $*" >&2
  exit 2
}

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out=/var/tmp/fullcycle-grid
jobs="$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"
ablation_algorithms=dueling,dqn
parts=()
while (($#)); do
  case "$1" in
    --out) (($# >= 2)) || die "--out needs a value"; out="$2"; shift 2 ;;
    --jobs) (($# >= 2)) || die "--jobs needs a value"; jobs="$2"; shift 2 ;;
    --ablation-algorithms)
      (($# >= 2)) || die "--ablation-algorithms needs a value"
      ablation_algorithms="$2"
      shift 2
      ;;
    -h | --help) usage; exit 0 ;;
    main | ablations | eval | report) parts+=("$1"); shift ;;
    *) die "unknown option or part '$1' (see --help)" ;;
  esac
done
((${#parts[@]})) || parts=(main ablations eval report)
IFS=',' read -r -a algorithms <<<"$ablation_algorithms"
for a in "${algorithms[@]}"; do
  [[ "$a" =~ ^(dqn|ddqn|dueling)$ ]] || die "--ablation-algorithms: '$a' is none of dqn, ddqn, dueling"
done
mkdir -p "$out"
out="$(cd "$out" && pwd)"

if [[ -n "${FULLCYCLE_BIN:-}" ]]; then
  bin="$FULLCYCLE_BIN"
else
  bin="$root/build/release/apps"
  [[ -x "$bin/fullcycle-report" && -x "$bin/fullcycle-eval" ]] || bash "$root/scripts/build.sh"
fi

# The attack lists of the ablations (the presets' attacks with one field changed).
action='{type: action, lambda: 2, mu: 300, sigma: 120, d_min: 60, d_max: 600}'
fgsm_ce='{type: observation, method: fgsm, loss: cross_entropy, eps: 0.05, clip: false}'
fgsm_negq='{type: observation, method: fgsm, loss: neg_max_q, eps: 0.05, clip: false}'
reward_episode='{type: reward, eps: 0.2, scope: episode}'
reward_run='{type: reward, eps: 0.2, scope: run}'
reference='{type: action, layout: reference}'

# step NAME COMMAND...: runs COMMAND once (a NAME.done marker) and logs its wall time.
step() {
  local name="$1"
  shift
  [[ -f "$out/.done/$name" ]] && return 0
  mkdir -p "$out/.done"
  local start=$SECONDS
  echo "grid.sh: $name"
  "$@"
  echo "$(date -u +%FT%TZ) $name: $((SECONDS - start)) s" >>"$out/phases.log"
  touch "$out/.done/$name"
}

sweep() {  # sweep OUT_SUBDIR SEEDS [--set K=V ...] CONFIG...
  local dir="$1" seeds="$2"
  shift 2
  bash "$root/scripts/sweep.sh" --jobs "$jobs" --seeds "$seeds" --out "$out/$dir" "$@"
}

run_main() {
  local cells=()
  for a in dqn ddqn dueling; do
    for s in none observation action reward fullcycle; do cells+=("${a}_$s.yaml"); done
  done
  step main-seed0 sweep main 0 "${cells[@]}"
  step main-seed1-2 sweep main 1-2 "${cells[@]}"
  step main-dueling-seed3-4 sweep main 3-4 dueling_{none,observation,action,reward,fullcycle}.yaml
}

run_ablations() {
  for a in "${algorithms[@]}"; do
    step "clear-road-$a" sweep abl-clear 0-2 --set run.success_rule=clear_road \
      "${a}"_{none,observation,action,reward,fullcycle}.yaml
    step "neg-max-q-$a" sweep abl-negq 0-2 --set "attacks=[$fgsm_negq]" "${a}_observation.yaml"
    step "neg-max-q-fullcycle-$a" sweep abl-negq 0-2 \
      --set "attacks=[$action, $fgsm_negq, $reward_episode]" "${a}_fullcycle.yaml"
    step "reference-layout-$a" sweep abl-ref 0-2 --set "attacks=[$reference]" \
      --set env.vehicles_count=25 "${a}_action.yaml"
    step "reference-layout-fullcycle-$a" sweep abl-ref 0-2 \
      --set "attacks=[$reference, $fgsm_ce, $reward_episode]" --set env.vehicles_count=25 \
      "${a}_fullcycle.yaml"
    step "scope-run-$a" sweep abl-scope 0-2 --set "attacks=[$action, $fgsm_ce, $reward_run]" \
      "${a}_fullcycle.yaml"
  done
}

run_reports() {
  for dir in main abl-clear abl-negq abl-ref abl-scope; do
    [[ -d "$out/$dir" ]] || continue
    "$bin/fullcycle-report" "$out/$dir" --out "$out/report/$dir" --smooth 100
  done
}

for part in "${parts[@]}"; do
  case "$part" in
    main) run_main ;;
    ablations) run_ablations ;;
    eval)
      start=$SECONDS
      "$bin/fullcycle-eval" --matrix "$out/main" --episodes 100
      echo "$(date -u +%FT%TZ) eval: $((SECONDS - start)) s" >>"$out/phases.log"
      ;;
    report) run_reports ;;
  esac
done
echo "grid.sh: done; reports in $out/report"
