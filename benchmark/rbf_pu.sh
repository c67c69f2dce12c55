#!/usr/bin/env bash
# The global RBF and the partition of unity against the number of points.
# Prints two Markdown tables:
# - rbf on 10k, 30k and 100k samples of the bunny: wall time, peak memory,
#   centres, fits, largest constraint residual against the accuracy asked
#   for, and Chamfer-L1 / F@1% against the mesh;
# - mpu beside the default (constraint MLS) on the 1M-point sample, side
#   by side, alternating, the median of three runs each: time and memory
#   and their ratios; then csrbf on the same file, one run.
#
#   benchmark/rbf_pu.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/rbf_pu}
mlsurf=$build/src/mlsurf
mesh=../shared/data/meshes/bunny.off
[ -x "$mlsurf" ] || { echo "build the CLI first: cmake --build $build --target mlsurf_cli" >&2; exit 1; }
[ -f "$mesh" ] || { echo "no $mesh: the shared meshes are needed" >&2; exit 1; }
mkdir -p "$out"

run() {  # LOG COMMAND...: "seconds KiB"
  local log=$1
  shift
  /usr/bin/time -f "%e %M" -o "$out/time" "$@" > "$log" 2>&1
  cat "$out/time"
}
score() {  # MESH: "Chamfer-L1; F@1%"
  "$mlsurf" metrics "$1" "$mesh" --samples 50000 --json "$1.json" > /dev/null
  python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['metrics']; print('%.3g; %.4f' % (m['chamfer_l1'], m['f_score'][1]['f']))" "$1.json"
}

echo "| points | time s | peak MiB | centres | fits | largest residual / accuracy | Chamfer-L1; F@1% |"
echo "|---:|---:|---:|---:|---:|---:|---|"
for n in 10000 30000 100000; do
  input=$out/bunny-$n.ply
  [ -f "$input" ] || "$mlsurf" sample "$mesh" -n "$n" --seed 1 -o "$input" > /dev/null
  read -r seconds kib < <(run "$out/rbf-$n.log" "$mlsurf" reconstruct "$input" -o "$out/rbf-$n.ply" --method rbf --report "$out/rbf-$n.json")
  python3 - "$out/rbf-$n.json" "$n" "$seconds" "$kib" "$(score "$out/rbf-$n.ply")" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
print("| %s | %s | %.0f | %d | %d | %.2f | %s |" % (sys.argv[2], sys.argv[3], int(sys.argv[4]) / 1024, r["rbf_centres"],
      r["rbf_rounds"], r["rbf_residual"] / r["rbf_accuracy"], sys.argv[5]))
EOF
done
echo

input=$out/bunny-1000000.ply
[ -f "$input" ] || "$mlsurf" sample "$mesh" -n 1000000 --seed 1 -o "$input" > /dev/null
declare -A times memory
for run in 1 2 3; do
  for method in constraint mpu; do
    read -r seconds kib < <(run "$out/$method.log" "$mlsurf" reconstruct "$input" -o "$out/$method-1m.ply" --method "$method")
    times[$method]="${times[$method]:-} $seconds"
    memory[$method]="${memory[$method]:-} $kib"
  done
done
median() { echo $1 | tr ' ' '\n' | sort -n | sed -n 2p; }
c_t=$(median "${times[constraint]}") m_t=$(median "${times[mpu]}")
c_m=$(median "${memory[constraint]}") m_m=$(median "${memory[mpu]}")
echo "| 1M points | time s | peak MiB |"
echo "|---|---:|---:|"
echo "| constraint (default) | $c_t | $((c_m / 1024)) |"
echo "| mpu | $m_t | $((m_m / 1024)) |"
awk -v a="$m_t" -v b="$c_t" -v c="$m_m" -v d="$c_m" 'BEGIN { printf "| mpu / constraint | %.2f | %.2f |\n", a / b, c / d }'
read -r s_t s_m < <(run "$out/csrbf.log" "$mlsurf" reconstruct "$input" -o "$out/csrbf-1m.ply" --method csrbf)
echo "| csrbf (one run) | $s_t | $((s_m / 1024)) |"
awk -v a="$s_t" -v b="$c_t" -v c="$s_m" -v d="$c_m" 'BEGIN { printf "| csrbf / constraint | %.2f | %.2f |\n", a / b, c / d }'
