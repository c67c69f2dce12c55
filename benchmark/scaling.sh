#!/usr/bin/env bash
# How a default reconstruction's time and memory grow with the number of
# points and with the grid's resolution. Whole processes, wall time and peak
# resident memory from /usr/bin/time, the stages from mlsurf's own `time:`
# line. Prints two Markdown tables.
#
#   benchmark/scaling.sh [BUILD_DIR] [OUT_DIR]
#
# Inputs: samples of bunny.off drawn by `mlsurf sample` (seed 1), 10k to 1M
# points at the default resolution, then the 1M sample at 128 to 1024.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/scaling}
mlsurf=$build/src/mlsurf
mesh=../shared/data/meshes/bunny.off
[ -x "$mlsurf" ] || { echo "build mlsurf first: cmake --build $build --target mlsurf_cli" >&2; exit 1; }
[ -f "$mesh" ] || { echo "no $mesh: the shared data is needed" >&2; exit 1; }
mkdir -p "$out"

run() {  # INPUT [OPTIONS...]: prints "wall_s peak_MiB stages mesh_triangles"
  local input=$1; shift
  /usr/bin/time -f "%e %M" -o "$out/run.time" "$mlsurf" reconstruct "$input" -o "$out/run.ply" "$@" \
    < /dev/null > "$out/run.log" 2>&1 || { echo "mlsurf failed on $input: see $out/run.log" >&2; exit 1; }
  read -r wall kib < "$out/run.time"
  local grid stages tris
  grid=$(sed -n 's/^grid: *\([0-9]* x [0-9]* x [0-9]*\) cells.*/\1/p' "$out/run.log")
  stages=$(sed -n 's/^time: *//p' "$out/run.log" | sed 's/, total.*//; s/duplicates [^ ]* outliers [^ ]* //')
  tris=$(sed -n 's/^mesh: *[0-9]* vertices, \([0-9]*\) triangles.*/\1/p' "$out/run.log")
  echo "$wall|$((kib / 1024))|$grid|$tris|$stages"
}

echo "Points (bunny.off samples, default resolution):"
echo
echo "| points | wall s | peak MiB | grid cells | triangles | stages |"
echo "|---:|---:|---:|---|---:|---|"
for n in 10000 100000 1000000; do
  sample=$out/bunny-$n.ply
  [ -f "$sample" ] || "$mlsurf" sample "$mesh" -n "$n" --seed 1 -o "$sample" > /dev/null
  run "$sample" > /dev/null  # warm the page cache
  IFS='|' read -r wall mib grid tris stages <<< "$(run "$sample")"
  echo "| $n | $wall | $mib | $grid | $tris | $stages |"
done

echo
echo "Resolution (the 1M-point sample):"
echo
echo "| --resolution | wall s | peak MiB | grid cells | triangles | stages |"
echo "|---:|---:|---:|---|---:|---|"
for r in 128 256 512 1024; do
  IFS='|' read -r wall mib grid tris stages <<< "$(run "$out/bunny-1000000.ply" --resolution "$r")"
  echo "| $r | $wall | $mib | $grid | $tris | $stages |"
done
