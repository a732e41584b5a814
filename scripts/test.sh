#!/usr/bin/env bash
# The whole test suite from a fresh clone: installs what is missing, builds (warnings are errors),
# runs every test. Usage: scripts/test.sh [extra ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh ci
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
ctest --preset ci -j "$(nproc)" "$@"
