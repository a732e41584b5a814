#!/usr/bin/env bash
# Configures and builds FullCycle with a CMake preset (default: release). Usage: build.sh [PRESET]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
