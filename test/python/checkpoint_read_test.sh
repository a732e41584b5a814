#!/usr/bin/env bash
# Runs checkpoint_read_test.py with a Python that has torch (Debian's python3-torch), or skips
# with exit code 77 when there is none.
# Usage: checkpoint_read_test.sh BIN_DIR [checkpoint_read_test.py options]
#   FULLCYCLE_PYTHON=PATH picks the interpreter; else Debian's /usr/bin/python3 is tried first,
#   then python3 on PATH (a pyenv or venv python does not see Debian's python3-torch).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [[ $# -lt 1 ]]; then
  echo "usage: checkpoint_read_test.sh BIN_DIR [options]" >&2
  exit 2
fi
candidates=()
if [[ -n "${FULLCYCLE_PYTHON:-}" ]]; then
  candidates=("$FULLCYCLE_PYTHON")
else
  [[ -x /usr/bin/python3 ]] && candidates+=(/usr/bin/python3)
  command -v python3 >/dev/null && candidates+=("$(command -v python3)")
fi
for python in "${candidates[@]}"; do
  if "$python" -c 'import torch, yaml' 2>/dev/null; then
    export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 PYTHONDONTWRITEBYTECODE=1
    exec "$python" "$here/checkpoint_read_test.py" "$@"
  fi
done
echo "checkpoint_read_test: SKIP: no python3 with torch and yaml (apt-get install python3-torch)"
exit 77
