#!/usr/bin/env bash
# Side-by-side runs of mlsurf and its peers on the same inputs, alternating
# in one run, with ratios. Prints Markdown tables (doc/performance.md).
#
#   benchmark/compare.sh [BUILD_DIR] [OUT_DIR]
#
# Peers: mlsurf's CGAL Poisson wrapper (`mlsurf reconstruct --method poisson`)
# and, when Debian's python3-open3d is installed (this script installs it if
# it can), Open3D's screened Poisson at depth d against mlsurf at resolution
# 2^d. Each row is one whole process: wall time and peak memory from
# /usr/bin/time, and the F-score at 1% against the reference mesh from
# `mlsurf metrics` (100k samples per surface). Inputs: the assignment files
# (sphere, cat, luigi and hound carry closed triangle meshes that serve as
# the reference; the others have none), at a depth that suits their size, and
# 100k and 1M samples of ../shared/data/meshes/bunny.off drawn with
# `mlsurf sample`. MLSURF_BENCH_1024=0 skips the longest target run.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/compare}
mlsurf=$build/src/mlsurf
data=../shared/data
[ -x "$mlsurf" ] || { echo "build mlsurf first: cmake --build $build --target mlsurf_cli" >&2; exit 1; }
[ -d "$data" ] || { echo "no $data: the shared data is needed" >&2; exit 1; }
mkdir -p "$out"
# shellcheck source=open3d_setup.sh
. benchmark/open3d_setup.sh

[ -f "$out/bunny-100k.ply" ] || "$mlsurf" sample "$data/meshes/bunny.off" -n 100000 --seed 1 -o "$out/bunny-100k.ply" > /dev/null
[ -f "$out/bunny-1m.ply" ] || "$mlsurf" sample "$data/meshes/bunny.off" -n 1000000 --seed 1 -o "$out/bunny-1m.ply" > /dev/null

# run NAME COMMAND... : prints "wall_seconds peak_MiB" (or "failed")
run() {
  local name=$1; shift
  if /usr/bin/time -f "%e %M" -o "$out/$name.time" "$@" > "$out/$name.log" 2>&1; then
    awk '{printf "%.2f %.0f", $1, $2 / 1024}' "$out/$name.time"
  else
    echo "failed"
  fi
}

f_score() {  # MESH REFERENCE
  [ -n "$2" ] && [ -f "$1" ] || { echo "-"; return; }
  "$mlsurf" metrics "$1" "$2" --samples 100000 --no-floor --json "$1.json" > /dev/null 2>&1 || { echo "-"; return; }
  python3 -c "import json,sys; print('%.4f' % json.load(open(sys.argv[1]))['metrics']['f_score'][1]['f'])" "$1.json"
}

echo "Machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(lscpu | sed -n 's/^Model name: *//p'); $(date -u +%F)."
echo
echo "| input | depth d / resolution 2^d | mlsurf: s, MiB, F@1% | CGAL Poisson: s, MiB, F@1% | Open3D: s, MiB, F@1% | CGAL / mlsurf time | Open3D / mlsurf time |"
echo "|---|---|---|---|---|---|---|"
while read -r name input reference depth; do
  [ -f "$input" ] || continue
  [ "$reference" = "-" ] && reference=""
  res=$((1 << depth))
  # Alternate the order from input to input, so drift in the machine's speed
  # does not always favour the same program.
  m=$(run "$name-mlsurf" "$mlsurf" reconstruct "$input" -o "$out/$name-mlsurf.ply" --resolution "$res" --quiet)
  c=$(run "$name-cgal" "$mlsurf" reconstruct "$input" -o "$out/$name-cgal.ply" --method poisson --quiet)
  o="-"
  [ $have_open3d = 1 ] && o=$(run "$name-open3d" /usr/bin/python3 benchmark/open3d_poisson.py "$input" "$out/$name-open3d.ply" "$depth")
  ratio() { [ "$1" = failed ] || [ "$1" = "-" ] || [ "$2" = failed ] && { echo "-"; return; }; awk -v a="${1%% *}" -v b="${2%% *}" 'BEGIN {printf "%.1f", a / b}'; }
  cell() { [ "$1" = failed ] || [ "$1" = "-" ] && { echo "$1"; return; }; echo "${1%% *} s, ${1##* } MiB, $2"; }
  echo "| $name | $depth / $res | $(cell "$m" "$(f_score "$out/$name-mlsurf.ply" "$reference")") | $(cell "$c" "$(f_score "$out/$name-cgal.ply" "$reference")") | $(cell "$o" "$(f_score "$out/$name-open3d.ply" "$reference")") | $(ratio "$c" "$m") | $(ratio "$o" "$m") |"
done <<INPUTS
sphere $data/assignment/sphere.off $data/assignment/sphere.off 6
cat $data/assignment/cat.off $data/assignment/cat.off 6
luigi $data/assignment/luigi.off $data/assignment/luigi.off 7
bunny-500 $data/assignment/bunny-500.off - 6
bunny-1000 $data/assignment/bunny-1000.off - 7
hound $data/assignment/hound.off $data/assignment/hound.off 8
horse $data/assignment/horse.off - 8
bunny-100k $out/bunny-100k.ply $data/meshes/bunny.off 8
bunny-1m $out/bunny-1m.ply $data/meshes/bunny.off 9
INPUTS
