#!/usr/bin/env bash
# Checks that the AVX2 kernels of the given binaries (or object files) stay within AVX2 and FMA:
# no EVEX-encoded instruction (AVX-512 registers, masks or instructions, first opcode byte 0x62)
# in any function of an AVX2 path (a name with `avx2::`, `Avx2` or the clone suffix `.avx2`).
# Such an instruction would stop the program (illegal instruction) on a CPU without AVX-512,
# which no test on an AVX-512 machine would notice. Needs objdump (binutils).
# Usage: scripts/check-isa.sh BINARY...
set -euo pipefail
if (($# == 0)); then
  echo "usage: $0 BINARY..." >&2
  exit 2
fi
command -v objdump >/dev/null || {
  echo "check-isa: objdump not found (Debian package binutils)" >&2
  exit 2
}
status=0
for binary in "$@"; do
  [[ -r "$binary" ]] || {
    echo "check-isa: cannot read $binary" >&2
    exit 2
  }
  # Per function of an AVX2 path: its name, then every EVEX instruction in it.
  report="$(objdump -d -C "$binary")"
  result="$(awk -F'\t' '
    /^[0-9a-f]+ <.*>:$/ {
      name = $0; sub(/^[0-9a-f]+ </, "", name); sub(/>:$/, "", name)
      avx2 = (name ~ /avx2::|Avx2|\.avx2/)
      if (avx2) functions++
      next
    }
    avx2 && NF >= 3 && $2 ~ /^62 / { bad++; if (bad <= 20) print "  " name ": " $3 }
    END { printf "%d %d\n", functions, bad }
  ' <<<"$report")"
  counts="$(tail -n 1 <<<"$result")"
  functions="${counts% *}"
  bad="${counts#* }"
  if ((functions == 0)); then
    echo "check-isa: $binary: no function of an AVX2 path found (stripped, or renamed?)" >&2
    status=1
  elif ((bad > 0)); then
    echo "check-isa: $binary: $bad AVX-512 instructions in AVX2 paths:" >&2
    head -n -1 <<<"$result" >&2
    status=1
  else
    echo "check-isa: $binary: $functions functions of AVX2 paths, no AVX-512 instruction"
  fi
done
exit "$status"
