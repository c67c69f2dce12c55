#!/usr/bin/env bash
# mlsurf's defaults on realistic data, beside CGAL's and Open3D's Poisson on
# the same files: a noise and defect sweep over samples of the shared meshes,
# and virtual multi-view scans. Prints the Markdown tables of doc/scans.md.
#
#   benchmark/scans.sh [BUILD_DIR] [OUT_DIR]
#
# Every input is made by mlsurf itself with a fixed seed (`mlsurf sample`,
# `mlsurf scan`), so the tables can be remade anywhere. Every mesh is scored
# with `mlsurf metrics MESH REFERENCE --samples 50000` (exact point-to-
# triangle distances): its topology, Chamfer-L1 and the F-score at 1% of the
# reference's longest side. Open3D's screened Poisson (Debian's
# python3-open3d, installed here if it can be) runs at depth 8 and 9; a
# column shows "-" where a peer is missing or failed. "ok" marks an mlsurf
# mesh that is one closed manifold component with the reference's genus, and
# whose Chamfer-L1 and F@1% are no worse than the better Poisson's.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/scans}
mlsurf=$build/src/mlsurf
data=../shared/data/meshes
[ -x "$mlsurf" ] || { echo "build mlsurf first: cmake --build $build --target mlsurf_cli" >&2; exit 1; }
[ -d "$data" ] || { echo "no $data: the shared data is needed" >&2; exit 1; }
mkdir -p "$out"
# shellcheck source=open3d_setup.sh
. benchmark/open3d_setup.sh

# score MESH REFERENCE: "genus components closed cl1 f1" (or "-")
score() {
  [ -f "$1" ] || { echo "-"; return; }
  "$mlsurf" metrics "$1" "$2" --samples 50000 --no-floor --json "$1.json" > /dev/null 2>&1 || { echo "-"; return; }
  python3 - "$1.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
r, m = d["reconstruction"], d["metrics"]
f1 = [f["f"] for f in m["f_score"] if abs(f["fraction"] - 0.01) < 1e-9][0]
closed = int(r["closed"] and r["manifold"] and r["oriented"])
print(r["genus"], r["components"], closed, "%.3g" % m["chamfer_l1"], "%.4f" % f1)
PY
}

# cell SCORE: "genus g (c parts), CL1, F"
cell() {
  [ "$1" = "-" ] && { echo "-"; return; }
  read -r g c closed cl1 f1 <<< "$1"
  local shape="genus $g"
  [ "$closed" != 1 ] && shape="open"  # no genus without a closed manifold
  [ "$c" != 1 ] && shape="$shape, $c parts"
  echo "$shape; $cl1; $f1"
}

# verdict MLSURF_SCORE REFERENCE_GENUS POISSON_SCORES...: ok, or what falls short
verdict() {
  local mine=$1 genus=$2; shift 2
  [ "$mine" = "-" ] && { echo "failed"; return; }
  read -r g c closed cl1 f1 <<< "$mine"
  local best_cl1="" best_f1=""
  for s in "$@"; do
    [ "$s" = "-" ] && continue
    read -r _ _ _ pc pf <<< "$s"
    best_cl1=$(awk -v a="$pc" -v b="$best_cl1" 'BEGIN {print (b == "" || a < b) ? a : b}')
    best_f1=$(awk -v a="$pf" -v b="$best_f1" 'BEGIN {print (b == "" || a > b) ? a : b}')
  done
  local short=()
  [ "$closed" = 1 ] && [ "$c" = 1 ] || short+=("not one closed component")
  [ "$g" = "$genus" ] || short+=("genus")
  if [ -n "$best_cl1" ]; then
    awk -v a="$cl1" -v b="$best_cl1" 'BEGIN {exit !(a > b)}' && short+=("CL1")
    awk -v a="$f1" -v b="$best_f1" 'BEGIN {exit !(a < b)}' && short+=("F")
  fi
  if [ ${#short[@]} -eq 0 ]; then echo "ok"; else local IFS=,; echo "${short[*]}"; fi
}

# row NAME INPUT REFERENCE GENUS: reconstructs with every program, prints a table row
row() {
  local name=$1 input=$2 reference=$3 genus=$4
  "$mlsurf" reconstruct "$input" -o "$out/$name-mlsurf.ply" --report "$out/$name-mlsurf.json" --quiet \
    > "$out/$name-mlsurf.log" 2>&1 || true
  "$mlsurf" reconstruct "$input" -o "$out/$name-cgal.ply" --method poisson --quiet > "$out/$name-cgal.log" 2>&1 || true
  if [ $have_open3d = 1 ]; then
    for depth in 8 9; do
      /usr/bin/python3 benchmark/open3d_poisson.py "$input" "$out/$name-open3d$depth.ply" $depth \
        > "$out/$name-open3d$depth.log" 2>&1 || true
    done
  fi
  local m c o8 o9 method
  m=$(score "$out/$name-mlsurf.ply" "$reference")
  c=$(score "$out/$name-cgal.ply" "$reference")
  o8=$(score "$out/$name-open3d8.ply" "$reference")
  o9=$(score "$out/$name-open3d9.ply" "$reference")
  method=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['method'])" "$out/$name-mlsurf.json" 2>/dev/null || echo "-")
  echo "| $name | $genus | $method | $(cell "$m") | $(cell "$c") | $(cell "$o8") | $(cell "$o9") | $(verdict "$m" "$genus" "$c" "$o8" "$o9") |"
}

header() {
  echo "| input | reference genus | mlsurf's method | mlsurf default | CGAL Poisson | Open3D depth 8 | Open3D depth 9 | mlsurf vs the better Poisson |"
  echo "|---|---|---|---|---|---|---|---|"
}

echo "Machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(lscpu | sed -n 's/^Model name: *//p'); mlsurf $("$mlsurf" --version | cut -d' ' -f2)."
echo
echo "Each cell: topology; Chamfer-L1; F@1%."
echo
echo "### Noise and defect sweep (100k samples)"
echo
header
while read -r mesh genus; do
  base=${mesh%.*}
  while read -r variant options; do
    input="$out/$base-$variant.ply"
    # shellcheck disable=SC2086  # the options are words
    [ -f "$input" ] || "$mlsurf" sample "$data/$mesh" -n 100000 --seed 1 $options -o "$input" > /dev/null
    row "$base-$variant" "$input" "$data/$mesh" "$genus"
  done <<VARIANTS
exact
noise0.25 --noise 0.0025
noise0.5 --noise 0.005
noise1 --noise 0.01
outliers1 --outliers 0.01
uneven10 --nonuniform 0.9
normals10 --normal-noise 10
holes5 --holes 5
VARIANTS
done <<MESHES
bunny.off 0
fertility.off 4
fandisk.off 0
rocker-arm.obj 1
spot.obj 0
MESHES

echo
echo "### Virtual scans (mlsurf scan, default defects)"
echo
header
while read -r mesh genus views; do
  base=${mesh%.*}
  input="$out/$base-scan$views.ply"
  [ -f "$input" ] || "$mlsurf" scan "$data/$mesh" --views "$views" -o "$input" > /dev/null
  row "$base-scan$views" "$input" "$data/$mesh" "$genus"
done <<SCANS
daratech.off 7 10
lordquas.off 0 8
rocker-arm.obj 1 6
fertility.off 4 12
bunny.off 0 5
SCANS
