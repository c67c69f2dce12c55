#!/usr/bin/env bash
# Makes the method tables of doc/methods.md: for every mesh in
# ../shared/data/meshes a 50k-point oriented sample (seed 1), and for bunny
# and fandisk one with noise of 0.5% of the diagonal, then `mlsurf compare`
# with every method against the mesh itself. Prints one Markdown table per
# input: time, peak memory, triangles, genus, Chamfer-L1, normal
# consistency, F@0.5% and F@1% (the full report is in OUT_DIR/NAME/report.md).
#
#   benchmark/comparison.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/comparison}
data=../shared/data/meshes
mlsurf=$build/src/mlsurf
methods=constraint,normal,rimls,apss,rbf,csrbf,mpu,poisson
[ -x "$mlsurf" ] || { echo "build the CLI first: cmake --build $build --target mlsurf_cli" >&2; exit 1; }
[ -d "$data" ] || { echo "no $data: the shared meshes are needed" >&2; exit 1; }
mkdir -p "$out"

table() {  # NAME SAMPLE MESH
  "$mlsurf" compare "$2" --reference "$3" --methods "$methods" --no-pictures \
    -o "$out/$1" > "$out/$1.log" || true  # a failed method is in its row
  echo "### $1"
  echo
  echo "| method | time s | MiB | triangles | genus | Chamfer-L1 | normal consistency | F@0.5% | F@1% |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
  # report.md's columns: method, time, memory, V, F, closed, manifold, genus,
  # self-intersections, accuracy, completeness, Chamfer L1, Chamfer L2,
  # Hausdorff, normal consistency, F@0.5%, F@1%, F@2%.
  sed -n '/^| method/,/^$/p' "$out/$1/report.md" | awk -F'|' 'NR > 2 && NF > 10 && $2 !~ /floor/ {
    printf "|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n", $2, $3, $4, $6, $9, $13, $16, $17, $18 }'
  echo
}

for mesh in "$data"/*; do
  name=$(basename "${mesh%.*}")
  [ -f "$out/$name-50k.ply" ] || "$mlsurf" sample "$mesh" -n 50000 --seed 1 -o "$out/$name-50k.ply" > /dev/null
  table "$name" "$out/$name-50k.ply" "$mesh"
done
for name in bunny fandisk; do
  mesh=$data/$name.off
  [ -f "$mesh" ] || continue
  [ -f "$out/$name-noise0.5.ply" ] ||
    "$mlsurf" sample "$mesh" -n 50000 --seed 1 --noise 0.005 -o "$out/$name-noise0.5.ply" > /dev/null
  table "$name, σ = 0.5%" "$out/$name-noise0.5.ply" "$mesh"
done
