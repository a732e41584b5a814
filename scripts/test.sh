#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs what is missing, checks the formatting of the
# C++ sources (.clang-format), builds (warnings are errors),
# runs every test, the Slurm sweep test on a local one-node cluster (slurm-wlm, munge) and the
# Python reading of checkpoints (python3-torch) included; runs clang-tidy on the libraries; then
# the simulator's tests in Debug (its cache checks on) and the unit tests under the sanitizers.
# Usage: scripts/test.sh [extra ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --slurm
bash scripts/check-format.sh
bash scripts/build.sh ci
jobs="$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"  # nproc follows OMP_NUM_THREADS
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
ctest --preset ci -j "$jobs" "$@"
bash scripts/check-tidy.sh build/ci

# ctest_targets PRESET LABEL: the test executables of a label (one per line).
ctest_targets() {
  ctest --preset "$1" -L "$2" -N | sed -nE 's/^ +Test +#[0-9]+: (.+)$/\1/p'
}

# The simulator's tests (label "sim") once more in Debug, where FULLCYCLE_DCHECK compares the
# model's cached values (headings, lanes, x order, lane indices) with a recomputation at each
# use (env/dcheck.h): a cache that went stale fails them.
cmake --preset debug >/dev/null
mapfile -t sim_tests < <(ctest_targets debug sim)
cmake --build --preset debug -j "$jobs" --target "${sim_tests[@]}"
ctest --preset debug -L sim -j "$jobs"

# The unit tests (label "unit": those of env/, agents/ and the attacks' own) once more, built
# with AddressSanitizer and UBSan: any report fails them. Not checkpoint_fuzz_test: one of its
# damaged files makes LibTorch's reader ask operator new for 30 GB, which ASan answers by
# aborting (without it the request throws bad_alloc and the file is reported as damaged).
cmake --preset asan >/dev/null
skip='^checkpoint_fuzz_test$'
mapfile -t unit_tests < <(ctest_targets asan unit | grep -vE "$skip")
cmake --build --preset asan -j "$jobs" --target "${unit_tests[@]}"
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --preset asan -L unit -E "$skip" -j "$jobs"
