#!/usr/bin/env bash
# mlsurf-mpi on 1, 2 and 4 ranks against mlsurf in one process (1 thread and
# every core), on the same input: wall time, the fit's and the evaluation's
# time (rank 0's), each rank's peak memory, the bytes each rank received,
# the sites the ranks indexed against the fit's (each its bricks' and their
# support's), and whether the mesh is the one process's, byte for byte.
# Prints a Markdown table (doc/distributed.md shows it). Beyond the
# machine's cores the ranks are oversubscribed, and the table says so.
#
#   benchmark/mpi_scaling.sh [BUILD_DIR] [OUT_DIR]
#
# Inputs: hound.off at 200, and the 1M-point bunny sample at 512 when
# OUT_DIR/bunny-1m.ply exists (benchmark/compare.sh draws it).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/compare}
mlsurf=$build/src/mlsurf
mlsurf_mpi=$build/src/mlsurf-mpi
data=../shared/data
[ -x "$mlsurf" ] && [ -x "$mlsurf_mpi" ] || { echo "build mlsurf and mlsurf-mpi first (mlsurf-mpi needs MPI: scripts/setup)" >&2; exit 1; }
mkdir -p "$out"
cores=$(nproc)
launch=(mpirun)
[ "$(id -u)" -eq 0 ] && launch+=(--allow-run-as-root)

stage_seconds() { grep -o "\"$2\": [0-9.e-]*" "$1" | head -1 | awk '{printf "%.2f", $2}'; }  # REPORT STAGE

echo "| input | run | wall s | fit s | evaluate s | peak MiB per rank | received MiB per rank | sites indexed | mesh |"
echo "|---|---|---|---|---|---|---|---|---|"
while read -r name input resolution; do
  [ -f "$input" ] || continue
  "$mlsurf" reconstruct "$input" -o "$out/mpi-one.ply" --resolution "$resolution" --quiet < /dev/null > /dev/null  # warm the cache
  for threads in 1 "$cores"; do
    /usr/bin/time -f "%e %M" -o "$out/mpi.time" "$mlsurf" reconstruct "$input" -o "$out/mpi-one.ply" \
      --resolution "$resolution" --threads "$threads" --report "$out/mpi-one.json" --quiet < /dev/null > /dev/null
    read -r wall kib < "$out/mpi.time"
    echo "| $name at $resolution | mlsurf, 1 process, $threads thread$([ "$threads" -gt 1 ] && echo s || true) | $wall | $(stage_seconds "$out/mpi-one.json" fit) | $(stage_seconds "$out/mpi-one.json" evaluate) | $((kib / 1024)) | 0 | 1x | |"
  done
  for ranks in 1 2 4; do
    binding=()
    [ "$ranks" -eq 1 ] && binding=(--bind-to none)  # else mpirun binds the one rank to one core
    label="mlsurf-mpi, $ranks ranks"
    [ "$ranks" -eq 1 ] && label="mlsurf-mpi, 1 rank"
    [ "$ranks" -gt "$cores" ] && label="$label (oversubscribed: $cores cores)"
    start=$(date +%s.%N)
    "${launch[@]}" --oversubscribe "${binding[@]}" -np "$ranks" "$mlsurf_mpi" reconstruct "$input" -o "$out/mpi-$ranks.ply" \
      --resolution "$resolution" --report "$out/mpi-$ranks.json" < /dev/null > "$out/mpi-$ranks.log"
    wall=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN {printf "%.2f", e - s}')
    line=$(grep '^ranks:' "$out/mpi-$ranks.log")
    peaks=$(sed 's/.*peak MiB per rank \([0-9 ]*\);.*/\1/' <<< "$line" | xargs | tr ' ' '/')
    received=$(sed 's/.*received MiB per rank \([0-9. ]*\);.*/\1/' <<< "$line" | xargs | tr ' ' '/')
    indexed=$(sed 's/.*sites indexed \([0-9.]*x\).*/\1/' <<< "$line")
    same=$(cmp -s "$out/mpi-one.ply" "$out/mpi-$ranks.ply" && echo "the same" || echo "DIFFERS")
    echo "| $name at $resolution | $label | $wall | $(stage_seconds "$out/mpi-$ranks.json" fit) | $(stage_seconds "$out/mpi-$ranks.json" evaluate) | $peaks | $received | $indexed | $same |"
  done
done <<INPUTS
hound.off $data/assignment/hound.off 200
bunny-1m.ply $out/bunny-1m.ply 512
INPUTS
