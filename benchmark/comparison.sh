#!/usr/bin/env bash
# Makes the tables of doc/comparison.md: for every mesh in ../shared/data/meshes,
# a 50k-point oriented sample (seed 1), then `mlsurf compare` with the MLS
# default, normal MLS, RIMLS and CGAL's Poisson against the mesh itself.
# Usage: benchmark/comparison.sh [BUILD_DIR] [OUT_DIR]   (prints Markdown)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/comparison}
data=../shared/data/meshes
mlsurf=$build/src/mlsurf
[ -x "$mlsurf" ] || { echo "build the CLI first: cmake --build $build --target mlsurf_cli" >&2; exit 1; }
[ -d "$data" ] || { echo "no $data: the shared meshes are needed" >&2; exit 1; }
mkdir -p "$out"
for mesh in "$data"/*; do
  name=$(basename "${mesh%.*}")
  "$mlsurf" sample "$mesh" -n 50000 --seed 1 -o "$out/$name-50k.ply" > /dev/null
  "$mlsurf" compare "$out/$name-50k.ply" --reference "$mesh" --methods constraint,normal,rimls,poisson \
    -o "$out/$name" > "$out/$name.log" || true  # a failed method is in its row
  echo "## $name"
  echo
  sed -n '/^| method/,/^$/p' "$out/$name/report.md"
done
