#!/usr/bin/env bash
# What filling the band in tiles (--tiles) costs and saves: wall time and
# peak resident memory of whole processes (/usr/bin/time), in alternating
# rounds, and whether every tiled mesh is the one-tile mesh, byte for byte.
# Prints Markdown tables (doc/distributed.md shows them).
#
#   benchmark/tiles.sh [BUILD_DIR] [OUT_DIR] [ROUNDS]
#
# Inputs: samples of bunny.off (250k, 500k, 1M points) and fertility.off
# (1M) drawn by `mlsurf sample` (seed 1) at the default resolution, the 1M
# bunny sample at 512, and hound.off.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/tiles}
rounds=${3:-2}
mlsurf=$build/src/mlsurf
data=../shared/data
[ -x "$mlsurf" ] || { echo "build mlsurf first: cmake --build $build --target mlsurf_cli" >&2; exit 1; }
[ -d "$data/meshes" ] || { echo "no $data/meshes: the shared data is needed" >&2; exit 1; }
mkdir -p "$out"

sample() {  # MESH POINTS: prints the sample's path, drawing it once
  local file=$out/$(basename "${1%.*}")-$2.ply
  [ -f "$file" ] || "$mlsurf" sample "$data/meshes/$1" -n "$2" --seed 1 -o "$file" > /dev/null
  echo "$file"
}

# row NAME INPUT "TILES..." [OPTIONS...]: one row, a cell per tile count:
# the wall seconds of each round; the largest peak MiB of the rounds.
row() {
  local name=$1 input=$2 tiles=$3
  shift 3
  declare -A seconds peak
  for ((round = 1; round <= rounds; ++round)); do
    for t in $tiles; do
      /usr/bin/time -f "%e %M" -o "$out/run.time" "$mlsurf" reconstruct "$input" -o "$out/$name-$t.ply" \
        --tiles "$t" --quiet "$@" < /dev/null > "$out/run.log" 2>&1 ||
        { echo "mlsurf failed on $input with --tiles $t: see $out/run.log" >&2; exit 1; }
      read -r wall kib < "$out/run.time"
      seconds[$t]="${seconds[$t]:+${seconds[$t]}, }$wall"
      [ "${peak[$t]:-0}" -ge "$((kib / 1024))" ] || peak[$t]=$((kib / 1024))
    done
  done
  local line="| $name |"
  for t in $tiles; do
    local same=""
    cmp -s "$out/$name-${tiles%% *}.ply" "$out/$name-$t.ply" || same=" (another mesh!)"
    line+=" ${seconds[$t]} s; ${peak[$t]} MiB$same |"
  done
  echo "$line"
}

echo "Machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'); $rounds rounds."
echo
echo "| input at the default resolution | 1 tile | 2 | 4 | 8 |"
echo "|---|---|---|---|---|"
row "bunny, 250k samples" "$(sample bunny.off 250000)" "1 2 4 8"
row "bunny, 500k samples" "$(sample bunny.off 500000)" "1 2 4 8"
row "bunny, 1M samples" "$(sample bunny.off 1000000)" "1 2 4 8"
row "fertility, 1M samples" "$(sample fertility.off 1000000)" "1 2 4 8"
echo
echo "| input | 1 tile | 2 | 4 | 8 | 16 |"
echo "|---|---|---|---|---|---|"
row "bunny, 1M samples, --resolution 512" "$(sample bunny.off 1000000)" "1 2 4 8 16" --resolution 512
if [ -f "$data/assignment/hound.off" ]; then
  echo
  echo "| input | 1 tile | 4 |"
  echo "|---|---|---|"
  row "hound.off" "$data/assignment/hound.off" "1 4"
fi
