#!/usr/bin/env bash
# The main job from a fresh clone: installs what is missing, builds (release), and trains the
# user's example config. Usage: scripts/run.sh [CONFIG] [fullcycle-train options...]
# Default CONFIG: configs/dqn_fullcycle.yaml when present, else configs/dqn.yaml.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
config="${1:-}"
if [ -n "$config" ]; then
  shift
elif [ -f configs/dqn_fullcycle.yaml ]; then
  config=configs/dqn_fullcycle.yaml
else
  config=configs/dqn.yaml
fi
exec build/release/apps/fullcycle-train --config "$config" "$@"
