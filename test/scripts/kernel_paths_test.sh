#!/usr/bin/env bash
# The learner's products round the same on every instruction-set path: a FullCycle DQN run (FGSM
# included) and the smoke run give byte-identical CSVs and model.pt under FULLCYCLE_GEMM_KERNEL
# = avx512 (where the CPU has it), avx2 and portable, and config.yaml names the path used.
# Usage: kernel_paths_test.sh BIN_DIR
set -euo pipefail
source "$(dirname "$0")/lib.sh"
init_test "$@"

paths=(avx2 portable)
grep -qw avx512f /proc/cpuinfo && paths=(avx512 "${paths[@]}")
configs=(smoke.yaml dqn_fullcycle.yaml)
runs=(smoke-0 dqn_fullcycle-0)

for path in "${paths[@]}"; do
  for i in "${!configs[@]}"; do
    step "${configs[$i]} on the $path path"
    FULLCYCLE_GEMM_KERNEL="$path" "$bin/fullcycle-train" --config "${configs[$i]}" --seed 0 \
      "${tiny_sets[@]}" --set agent.updates=120 --set 'agent.network.hidden=[40, 24]' \
      --out "$tmp/$path/${runs[$i]}" >"$tmp/$path-$i.log" 2>&1 ||
      { cat "$tmp/$path-$i.log" >&2; fail "${configs[$i]} failed on the $path path"; }
    expect_in "$tmp/$path/${runs[$i]}/config.yaml" "learner products $path"
  done
done

ref="${paths[0]}"
for path in "${paths[@]:1}"; do
  expect_same_results "$tmp/$ref" "$tmp/$path" "${runs[@]}"
  for run in "${runs[@]}"; do
    cmp -s "$tmp/$ref/$run/model.pt" "$tmp/$path/$run/model.pt" ||
      fail "$run/model.pt differs between the $ref and $path paths"
  done
done
step "PASS: ${paths[*]} give the same results"
