#!/usr/bin/env bash
# The layering, as the build means it: env <- agents <- attacks <- lib <- apps. A file may
# include project headers of its own layer and the layers before it only, env/ (the simulator)
# includes no LibTorch header, and no source of the torch-free libraries (those of
# torch_free_dir below, as their add_library() in CMakeLists.txt lists them) reaches a LibTorch
# header through any chain of project includes. Checks itself first on a tree with violations.
# Usage: layering_test.sh [SOURCE_ROOT] (default: the repository holding this script)
set -euo pipefail
root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"

# check_tree ROOT: prints one line per violation; exits 1 if there is any.
check_tree() {
  local tree="$1" layer allowed file line target bad=0
  declare -A allowed_of=(
    [env]="env"
    [agents]="env agents"
    [attacks]="env agents attacks"
    [lib]="env agents attacks lib"
    [apps]="env agents attacks lib apps"
  )
  for layer in env agents attacks lib apps; do
    allowed=" ${allowed_of[$layer]} "
    [[ -d "$tree/$layer" ]] || continue
    while IFS= read -r file; do
      while IFS= read -r line; do
        if [[ "$line" =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\"([a-z_]+)/ ]]; then
          target="${BASH_REMATCH[1]}"
          if [[ "$allowed" != *" $target "* && -d "$tree/$target" ]]; then
            echo "${file#"$tree"/}: includes $target/ (files of $layer/ may include: ${allowed_of[$layer]})"
            bad=1
          fi
        elif [[ "$layer" == env && "$line" =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\<(torch|ATen|c10)/ ]]; then
          echo "${file#"$tree"/}: includes LibTorch (<${BASH_REMATCH[1]}/...>); env/ must not"
          bad=1
        fi
      done <"$file"
    done < <(find "$tree/$layer" -type f \( -name '*.h' -o -name '*.cc' -o -name '*.inc' \) | sort)
  done
  return "$bad"
}

# The torch-free libraries and their directories.
declare -A torch_free_dir=(
  [fullcycle_env_attacks]=attacks [fullcycle_trajectory]=lib [fullcycle_config]=lib
  [fullcycle_view]=lib [fullcycle_report]=lib
)

# library_sources TREE DIR NAME: the .cc files that add_library(NAME ...) of DIR/CMakeLists.txt
# lists, as DIR/file.cc.
library_sources() {
  awk -v name="$3" -v dir="$2" '
    $0 ~ "^add_library\\(" name "([ )]|$)" { on = 1 }
    on { for (i = 1; i <= NF; i++) if ($i ~ /\.cc\)?$/) { f = $i; sub(/\)$/, "", f); print dir "/" f } }
    on && /\)/ { on = 0 }' "$1/$2/CMakeLists.txt"
}

# torch_chain TREE FILE: true if FILE reaches a LibTorch header; sets `chain` to the include
# path. Files already visited (`seen`) are not followed again.
torch_chain() {
  local tree="$1" file="$2" line
  [[ -z "${seen[$file]:-}" && -f "$tree/$file" ]] || return 1
  seen[$file]=1
  while IFS= read -r line; do
    if [[ "$line" =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\<(torch|ATen|c10)/ ]]; then
      chain="$file -> <${BASH_REMATCH[1]}/...>"
      return 0
    fi
    if [[ "$line" =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\"([a-z_]+/[A-Za-z0-9_./]+)\" ]] &&
      torch_chain "$tree" "${BASH_REMATCH[1]}"; then
      chain="$file -> $chain"
      return 0
    fi
  done <"$tree/$file"
  return 1
}

# check_torch_free ROOT: prints one line per torch-free library that reaches LibTorch.
check_torch_free() {
  local tree="$1" lib file bad=0
  for lib in "${!torch_free_dir[@]}"; do
    [[ -f "$tree/${torch_free_dir[$lib]}/CMakeLists.txt" ]] || continue
    declare -gA seen=()
    while IFS= read -r file; do
      if torch_chain "$tree" "$file"; then
        echo "$lib (torch-free) reaches LibTorch: $chain"
        bad=1
        break
      fi
    done < <(library_sources "$tree" "${torch_free_dir[$lib]}" "$lib")
  done
  return "$bad"
}

# check_all ROOT: both checks.
check_all() {
  local bad=0
  check_tree "$1" || bad=1
  check_torch_free "$1" || bad=1
  return "$bad"
}

# The checker must catch what it is for.
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/env" "$tmp/agents" "$tmp/lib"
printf '#include "env/a.h"\n' >"$tmp/agents/ok.h"
printf '#include "lib/runner.h"\n' >"$tmp/env/up.cc"
printf '#include <torch/torch.h>\n' >"$tmp/env/torch.h"
mkdir -p "$tmp/attacks"
printf 'add_library(fullcycle_env_attacks\n  ok.cc\n  deep.cc)\n' >"$tmp/attacks/CMakeLists.txt"
printf '#include "env/a.h"\n' >"$tmp/attacks/ok.cc"
printf '#include "attacks/mid.h"\n' >"$tmp/attacks/deep.cc"
printf '#include "agents/ok.h"\n#include "agents/net.h"\n' >"$tmp/attacks/mid.h"
printf '#include <ATen/ATen.h>\n' >"$tmp/agents/net.h"
if out="$(check_all "$tmp")"; then
  echo "layering_test: FAIL: the checker found no violation in its own bad tree" >&2
  exit 1
fi
[[ "$(wc -l <<<"$out")" -eq 3 && "$out" == *"attacks/deep.cc -> attacks/mid.h -> agents/net.h"* ]] ||
  { echo "layering_test: FAIL: self-check: $out" >&2; exit 1; }
[[ "$(library_sources "$root" lib fullcycle_config | wc -l)" -gt 3 ]] ||
  { echo "layering_test: FAIL: found no sources of fullcycle_config in lib/CMakeLists.txt" >&2; exit 1; }

if ! out="$(check_all "$root")"; then
  echo "$out" >&2
  echo "layering_test: FAIL: includes against the layering or LibTorch in a torch-free library (see above)" >&2
  exit 1
fi
echo "layering_test: every include of env/, agents/, attacks/, lib/ and apps/ follows the layering;"\
  "the torch-free libraries (${!torch_free_dir[*]}) reach no LibTorch header"
