#!/usr/bin/env bash
# Compiles each public header alone, in its own translation unit, with plain
# flags: no Eigen include path, no OpenMP, nothing but C++17 and the headers'
# own directory. So a consumer needs only CGAL to include any of them.
# CGAL's kernel, which every header includes through mlsurf/types.h, comes
# precompiled (a sixth of the time).
# usage: check_public_headers.sh CXX INCLUDE_DIR WORK_DIR
set -euo pipefail
cxx=$1
include=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
printf '#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>\n' > "$work/kernel.h"
"$cxx" -std=c++17 -Wall -Wextra -Werror -x c++-header "$work/kernel.h" -o "$work/kernel.h.gch"
export cxx include work
ls "$include"/mlsurf/*.h | xargs -P 2 -I{} bash -c '
  name=mlsurf/$(basename "{}")
  if ! printf "#include <%s>\n" "$name" | "$cxx" -std=c++17 -Wall -Wextra -Werror -Winvalid-pch -fsyntax-only \
         -include "$work/kernel.h" -I"$include" -x c++ - > "$work/$(basename "{}").log" 2>&1; then
    echo "does not compile alone: $name"; head -20 "$work/$(basename "{}").log"; exit 1
  fi' && status=0 || status=1
count=$(ls "$include"/mlsurf/*.h | wc -l)
rm -f "$work/kernel.h.gch"  # 400 MB
echo "$count public headers checked"
exit $status
