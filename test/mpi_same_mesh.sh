#!/usr/bin/env bash
# mlsurf-mpi on 1 to 4 ranks (oversubscribed beyond the cores) writes the
# mesh mlsurf reconstruct writes, byte for byte; a run whose input fails
# exits non-zero and writes nothing. The assignment files run when the
# shared data is there.
#
#   test/mpi_same_mesh.sh MLSURF MLSURF_MPI MPIEXEC DATA WORK_DIR
set -uo pipefail
mlsurf=$1 mlsurf_mpi=$2 mpiexec=$3 data=$4 work=$5
rm -rf "$work"
mkdir -p "$work"
launch=("$mpiexec" --oversubscribe)
[ "$(id -u)" -eq 0 ] && launch+=(--allow-run-as-root)  # CI runs as root
failures=0

same_mesh() {  # INPUT NAME "OPTIONS" RANKS...
  local input=$1 name=$2
  local -a options
  read -r -a options <<< "$3"
  shift 3
  "$mlsurf" reconstruct "$input" -o "$work/$name.ply" "${options[@]}" --quiet ||
    { echo "FAIL $name: mlsurf failed"; failures=$((failures + 1)); return; }
  for ranks in "$@"; do
    local out=$work/$name-$ranks.ply
    if ! "${launch[@]}" -np "$ranks" "$mlsurf_mpi" reconstruct "$input" -o "$out" "${options[@]}" --quiet \
        > "$work/$name-$ranks.log" 2>&1 < /dev/null; then
      echo "FAIL $name on $ranks ranks: mlsurf-mpi failed"; cat "$work/$name-$ranks.log"; failures=$((failures + 1))
    elif ! cmp -s "$work/$name.ply" "$out"; then
      echo "FAIL $name on $ranks ranks: another mesh than one process's"; failures=$((failures + 1))
    else
      echo "ok   $name on $ranks ranks"
    fi
  done
}

same_mesh builtin:torus:20000 torus "" 1 2 3 4
# Tiles filled in turn, in one process and within each of two ranks.
"$mlsurf" reconstruct builtin:torus:20000 -o "$work/torus-tiles.ply" --tiles 5 --quiet &&
  "${launch[@]}" -np 2 "$mlsurf_mpi" reconstruct builtin:torus:20000 -o "$work/torus-tiles-2.ply" --tiles 3 --quiet \
    > "$work/torus-tiles-2.log" 2>&1 < /dev/null
if [ $? -ne 0 ] || ! cmp -s "$work/torus.ply" "$work/torus-tiles.ply" || ! cmp -s "$work/torus.ply" "$work/torus-tiles-2.ply"; then
  echo "FAIL torus in tiles: another mesh than one process's without them"; failures=$((failures + 1))
else
  echo "ok   torus in 5 tiles, and on 2 ranks of 3 tiles each"
fi
if [ -d "$data/assignment" ]; then
  same_mesh "$data/assignment/cat.off" cat "" 2 3
  same_mesh "$data/assignment/hound.off" hound "" 2 3  # refitted at wider radii: every trial is shared
  # a radius per point, RIMLS, and the vertices projected onto f with its gradient
  same_mesh "$data/assignment/cat.off" cat-options "--adaptive-radius --method rimls --project" 2
else
  echo "skipped the assignment files: no $data/assignment"
fi

# A missing input on three ranks: non-zero exit, the error said once, no mesh.
text=$("${launch[@]}" -np 3 "$mlsurf_mpi" reconstruct "$work/missing.ply" -o "$work/none.ply" 2>&1 < /dev/null)
rc=$?
if [ $rc -eq 0 ] || [ "$(grep -c "cannot open" <<< "$text")" -ne 1 ] || [ -e "$work/none.ply" ]; then
  echo "FAIL missing input: exit $rc"; echo "$text"; failures=$((failures + 1))
else
  echo "ok   missing input: exit $rc, the error said once, no mesh"
fi

[ $failures -eq 0 ] || { echo "$failures failures"; exit 1; }
echo "all meshes the same"
