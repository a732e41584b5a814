#!/usr/bin/env bash
# `cmake --install` into a scratch prefix, then the installed fullcycle-train run from elsewhere:
# it finds the shipped configs in <prefix>/share/fullcycle/configs by name, and neither the
# binary nor the run it makes depends on the source tree's configs/.
# Usage: install_test.sh BUILD_DIR (a build of every installed target)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
(($# == 1)) || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
build="$(cd "$1" && pwd)"
init_tmp
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
unset FULLCYCLE_CONFIG_PATH

step "installing into $tmp/prefix"
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || {
  cat "$tmp/install.log" >&2
  fail "cmake --install failed"
}
train="$tmp/prefix/bin/fullcycle-train"
configs="$tmp/prefix/share/fullcycle/configs"
[[ -x "$train" ]] || fail "$train not installed"
[[ -f "$configs/dqn_fullcycle.yaml" && -f "$configs/parts/base.yaml" ]] ||
  fail "the configs are not installed in $configs"
if grep -qF -- "$root/configs" "$train"; then
  fail "$train holds the source tree's path $root/configs"
fi

step "the installed binary lists and finds its own configs"
cd "$tmp"
"$train" --list-configs >"$tmp/list.txt"
expect_in "$tmp/list.txt" "dqn_fullcycle.yaml " "variants/textbook_dqn_none.yaml "
"$train" --config smoke.yaml "${tiny_sets[@]}" --out "$tmp/run" --quiet >"$tmp/train.log" 2>&1 || {
  cat "$tmp/train.log" >&2
  fail "the installed fullcycle-train did not run smoke.yaml"
}
expect_in "$tmp/run/config.yaml" "# Source: $configs/smoke.yaml;"
echo "$test_name: OK"
