#!/usr/bin/env bash
# Whole-process wall time at 1 thread and at every core, alternating run by
# run on the same input, with the median of each and their ratio. Prints a
# Markdown table (doc/performance.md shows it). A single pair of runs says little on
# a shared VM whose speed drifts by a fifth within the hour; the medians of
# alternating runs see the same drift on both sides.
#
#   benchmark/thread_scaling.sh [BUILD_DIR] [OUT_DIR] [RUNS]
#
# Inputs: hound.off at 200 and horse.off at 256 (RUNS pairs each, 7 by
# default), and the 1M-point bunny sample at 512 (3 pairs) when
# OUT_DIR/bunny-1m.ply exists (benchmark/compare.sh draws it).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/compare}
runs=${3:-7}
mlsurf=$build/src/mlsurf
data=../shared/data
[ -x "$mlsurf" ] || { echo "build mlsurf first: cmake --build $build --target mlsurf_cli" >&2; exit 1; }
[ -d "$data" ] || { echo "no $data: the shared data is needed" >&2; exit 1; }
mkdir -p "$out"
cores=$(nproc)

wall() {  # THREADS INPUT RESOLUTION: prints the wall seconds of one run
  /usr/bin/time -f "%e" -o "$out/scaling.time" "$mlsurf" reconstruct "$2" -o "$out/scaling.ply" \
    --resolution "$3" --threads "$1" --quiet < /dev/null > /dev/null 2>&1 || { echo "mlsurf failed on $2" >&2; exit 1; }
  cat "$out/scaling.time"
}
median() { tr ' ' '\n' | sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

echo "| input | runs | 1 thread: median (range) s | $cores threads: median (range) s | ratio of medians |"
echo "|---|---|---|---|---|"
while read -r name input resolution pairs; do
  [ -f "$input" ] || continue
  wall "$cores" "$input" "$resolution" > /dev/null  # warm the page cache and the allocator's huge pages
  one="" all=""
  for _ in $(seq "$pairs"); do
    all="$all $(wall "$cores" "$input" "$resolution")"
    one="$one $(wall 1 "$input" "$resolution")"
  done
  m1=$(echo $one | median) mn=$(echo $all | median)
  range() { echo $1 | tr ' ' '\n' | sort -n | sed -n '1p;$p' | paste -sd- -; }
  echo "| $name at $resolution | $pairs | $m1 ($(range "$one")) | $mn ($(range "$all")) | $(awk -v a="$m1" -v b="$mn" 'BEGIN {printf "%.2f", a / b}') |"
done <<INPUTS
hound.off $data/assignment/hound.off 200 $runs
horse.off $data/assignment/horse.off 256 $runs
bunny-1m.ply $out/bunny-1m.ply 512 3
INPUTS
