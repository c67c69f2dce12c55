#!/usr/bin/env bash
# Checks that a library holds no AVX, AVX2 or AVX-512 instruction outside the
# run-time-dispatched code: the site kernels (namespaces
# mlsurf::internal::avx2 and ::avx512) and the x86-64-v3 clones of
# MLSURF_TARGET_CLONES functions. So it runs on any x86-64 CPU and lends no
# wider code to a program that links it. Every VEX/EVEX-encoded instruction's mnemonic starts with
# "v" (but the virtualisation ones: verr, verw, vm*).
# usage: check_instruction_sets.sh LIBRARY
set -euo pipefail
library=$1
[ -f "$library" ] || { echo "check_instruction_sets: no such file: $library" >&2; exit 2; }
objdump -d --no-show-raw-insn -C "$library" | awk '
  /^[0-9a-f]+ <.*>:$/ {
    name = $0; sub(/^[0-9a-f]+ </, "", name); sub(/>:$/, "", name)
    dispatched = name ~ /^mlsurf::internal::avx(2|512)::/ || name ~ /\[clone \.arch_x86_64_v3\]$/
    next
  }
  /^ *[0-9a-f]+:\t/ {
    split($0, field, "\t"); split(field[2], word, " "); mnemonic = word[1]
    if (mnemonic ~ /^v/ && mnemonic !~ /^(verr|verw|vm)/) {
      if (dispatched) { wide++ } else if (!(name in reported)) { reported[name] = mnemonic; bad++ }
    }
  }
  END {
    for (name in reported) print "not dispatched: " name " (" reported[name] ")"
    printf "%d wide instructions in the dispatched kernels, %d other functions with wide instructions\n", wide, bad
    exit bad > 0 || wide == 0
  }'
