#!/usr/bin/env bash
# The layering, as the build means it: env <- agents <- attacks <- lib <- apps. A file may
# include project headers of its own layer and the layers before it only, and env/ (the
# simulator) includes no LibTorch header. Checks itself first on a tree with one violation.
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

# The checker must catch what it is for.
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/env" "$tmp/agents" "$tmp/lib"
printf '#include "env/a.h"\n' >"$tmp/agents/ok.h"
printf '#include "lib/runner.h"\n' >"$tmp/env/up.cc"
printf '#include <torch/torch.h>\n' >"$tmp/env/torch.h"
if out="$(check_tree "$tmp")"; then
  echo "layering_test: FAIL: the checker found no violation in its own bad tree" >&2
  exit 1
fi
[[ "$(wc -l <<<"$out")" -eq 2 ]] || { echo "layering_test: FAIL: self-check: $out" >&2; exit 1; }

if ! out="$(check_tree "$root")"; then
  echo "$out" >&2
  echo "layering_test: FAIL: includes against the layering (see above)" >&2
  exit 1
fi
echo "layering_test: every include of env/, agents/, attacks/, lib/ and apps/ follows the layering"
