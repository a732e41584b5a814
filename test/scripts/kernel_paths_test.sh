#!/usr/bin/env bash
# The learner's products round the same on every instruction-set path and use no BLAS: a
# FullCycle DQN run (FGSM included) and the smoke run give byte-identical CSVs and model.pt under
# FULLCYCLE_GEMM_KERNEL = avx512 (where the CPU has it), avx2 and portable, and with OpenBLAS's
# SSE kernels (OPENBLAS_CORETYPE=Prescott); config.yaml names the path used.
# Usage: kernel_paths_test.sh BIN_DIR
set -euo pipefail
source "$(dirname "$0")/lib.sh"
init_test "$@"

paths=(avx2 portable)
grep -qw avx512f /proc/cpuinfo && paths=(avx512 "${paths[@]}")
configs=(smoke.yaml dqn_fullcycle.yaml)
runs=(smoke-0 dqn_fullcycle-0)

# train_with PATH OUT_DIR: the configs' runs on one path, into OUT_DIR.
train_with() {
  local path="$1" out="$2" i
  for i in "${!configs[@]}"; do
    step "${configs[$i]} on the $path path ($out)"
    FULLCYCLE_GEMM_KERNEL="$path" "$bin/fullcycle-train" --config "${configs[$i]}" --seed 0 \
      "${tiny_sets[@]}" --set agent.updates=120 --set 'agent.network.hidden=[40, 24]' \
      --out "$tmp/$out/${runs[$i]}" >"$tmp/$out-$i.log" 2>&1 ||
      { cat "$tmp/$out-$i.log" >&2; fail "${configs[$i]} failed on the $path path"; }
    expect_in "$tmp/$out/${runs[$i]}/config.yaml" "learner products $path"
  done
}

for path in "${paths[@]}"; do train_with "$path" "$path"; done
ref="${paths[0]}"
OPENBLAS_CORETYPE=Prescott FULLCYCLE_NO_KERNEL_SELECT=1 train_with "$ref" sse-blas
for path in "${paths[@]:1}" sse-blas; do
  expect_same_results "$tmp/$ref" "$tmp/$path" "${runs[@]}"
  for run in "${runs[@]}"; do
    cmp -s "$tmp/$ref/$run/model.pt" "$tmp/$path/$run/model.pt" ||
      fail "$run/model.pt differs between the $ref and $path runs"
  done
done
step "PASS: ${paths[*]} and OpenBLAS's SSE kernels give the same results"
