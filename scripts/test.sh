#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs what is missing, builds (warnings are errors),
# runs every test, the Slurm sweep test on a local one-node cluster (slurm-wlm, munge) and the
# Python reading of checkpoints (python3-torch) included.
# Usage: scripts/test.sh [extra ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --slurm
bash scripts/build.sh ci
jobs="$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"  # nproc follows OMP_NUM_THREADS
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
ctest --preset ci -j "$jobs" "$@"
