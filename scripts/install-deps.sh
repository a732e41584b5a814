#!/usr/bin/env bash
# Installs FullCycle's build and run dependencies from Debian 12 packages (idempotent).
# Run as root (or with sudo available). Does nothing when everything is already installed.
# Usage: install-deps.sh [--slurm]   (--slurm: what the whole test suite needs besides: Slurm and
# munge, for scripts/slurm-local.sh, Python's torch, for test/python/, Chromium, for the
# viewer's browser test, clang-format and clang-tidy, for the source checks; scripts/test.sh
# uses it)
set -euo pipefail

packages=(
  build-essential cmake
  libtorch-dev libeigen3-dev libcli11-dev libspdlog-dev libyaml-cpp-dev catch2
  nlohmann-json3-dev
  libopenblas0-pthread  # LibTorch links libblas.so.3; the reference BLAS is 3-4x slower
  gnuplot-nox           # fullcycle-report's PNG curves
)

case "${1:-}" in
  "") ;;
  --slurm)
    packages+=(slurm-wlm munge)  # a one-node cluster for sweep.sh --slurm and its test
    packages+=(python3-torch)    # test/python/checkpoint_read_test.py reads model.pt in Python
    packages+=(chromium)         # test/scripts/viewer_test.py opens fullcycle-view's page
    packages+=(clang-format)     # scripts/check-format.sh
    packages+=(clang-tidy-19)    # scripts/check-tidy.sh
    ;;
  *) echo "install-deps: unknown option $1 (usage: install-deps.sh [--slurm])" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
