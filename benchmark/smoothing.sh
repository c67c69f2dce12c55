#!/usr/bin/env bash
# Point-set smoothing side by side: mlsurf smooth (Levin's projection, the
# default, and APSS), PCL's MovingLeastSquares and CGAL's jet smoothing, on
# the same noisy samples of the shared meshes. Prints a Markdown table: time
# of the whole process (for mlsurf's default and PCL the median of three
# alternating runs), mean distance of the points to the reference mesh
# and mean angle of their normals to its triangles (mlsurf metrics --points).
#
#   benchmark/smoothing.sh [BUILD_DIR] [OUT_DIR]
#
# Inputs: 100k samples (mlsurf sample, seed 1) of bunny, fandisk and
# fertility with Gaussian noise of 0.25% and 0.5% of the diagonal. PCL gets
# mlsurf's noise-rule support radius (the first `mlsurf smooth` tries), order 2 and
# both cores; CGAL's jet_smooth_point_set and jet_estimate_normals 24
# neighbours (the CGAL examples' count). PCL is Debian's libpcl-dev, which
# this script installs if it can and builds against in OUT_DIR/pcl
# (benchmark/pcl); without it the PCL column reads "-".
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/smoothing}
mlsurf=$build/src/mlsurf
data=../shared/data/meshes
[ -x "$mlsurf" ] || { echo "build mlsurf first: cmake --build $build" >&2; exit 1; }
[ -x "$build/benchmark/cgal_smooth" ] || { echo "build cgal_smooth first: cmake --build $build --target cgal_smooth" >&2; exit 1; }
[ -d "$data" ] || { echo "no $data: the shared data is needed" >&2; exit 1; }
mkdir -p "$out"

pcl=""
if ! dpkg-query -W -f='${Status}' libpcl-dev 2>/dev/null | grep -q "install ok installed"; then
  { apt-get install -y -q --no-install-recommends libpcl-dev || sudo apt-get install -y -q --no-install-recommends libpcl-dev; } \
    > "$out/apt.log" 2>&1 || true
fi
if cmake -S benchmark/pcl -B "$out/pcl" -DCMAKE_BUILD_TYPE=Release > "$out/pcl.log" 2>&1 &&
  cmake --build "$out/pcl" >> "$out/pcl.log" 2>&1; then
  pcl=$out/pcl/pcl_mls
fi

seconds() { /usr/bin/time -f %e -o "$out/time" "$@" > "$out/run.log" 2>&1 || { echo failed; return; }; cat "$out/time"; }
score() {  # POINTS MESH: "mean distance; mean normal angle"
  "$mlsurf" metrics --points "$1" "$2" --json "$1.json" > /dev/null 2>&1 || { echo "-"; return; }
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('%.3g; %.1f°' % (d['mean'], d['mean_normal_angle']))" "$1.json"
}

echo "| input | noisy input | mlsurf levin | mlsurf apss | PCL MLS | CGAL jet | PCL / mlsurf time |"
echo "|---|---|---|---|---|---|---|"
for mesh in bunny fandisk fertility; do
  for noise in 0.0025 0.005; do
    name=$mesh-noise$noise
    input=$out/$name.xyz
    [ -f "$input" ] || "$mlsurf" sample "$data/$mesh.off" -n 100000 --seed 1 --noise "$noise" -o "$input" > /dev/null
    t_levin=$(seconds "$mlsurf" smooth "$input" -o "$out/$name-levin.xyz")
    # PCL gets the noise rule's support, the first mlsurf tries before it
    # widens: on fertility at σ = 0.25%, PCL's best of 0.8 to 1.25 times it.
    radius=$(sed -n 's/.*tried \([0-9.e+-]*\) .*/\1/p' "$out/run.log")
    [ -n "$radius" ] || radius=$(sed -n 's/.*radius \([0-9.e+-]*\)).*/\1/p' "$out/run.log")
    t_apss=$(seconds "$mlsurf" smooth "$input" -o "$out/$name-apss.xyz" --method apss)
    t_pcl="-" s_pcl="-"
    if [ -n "$pcl" ]; then
      # mlsurf's and PCL's times: medians of three runs each, alternating,
      # since this VM's speed drifts between runs.
      levin_runs="$t_levin" pcl_runs=""
      for run in 1 2 3; do
        pcl_runs="$pcl_runs $(seconds "$pcl" "$input" "$out/$name-pcl.xyz" "$radius" 2)"
        [ "$run" = 3 ] || levin_runs="$levin_runs $(seconds "$mlsurf" smooth "$input" -o "$out/$name-levin.xyz")"
      done
      t_levin=$(echo $levin_runs | tr ' ' '\n' | sort -n | sed -n 2p)
      t_pcl=$(echo $pcl_runs | tr ' ' '\n' | sort -n | sed -n 2p)
      s_pcl=$(score "$out/$name-pcl.xyz" "$data/$mesh.off")
    fi
    t_jet=$(seconds "$build/benchmark/cgal_smooth" "$input" "$out/$name-jet.xyz" jet-normals 24)
    ratio=$(awk -v a="$t_pcl" -v b="$t_levin" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.1f", a / b; else print "-" }')
    echo "| $mesh, σ = $(awk -v n="$noise" 'BEGIN { print n * 100 }')% | $(score "$input" "$data/$mesh.off") | $(score "$out/$name-levin.xyz" "$data/$mesh.off"), $t_levin s | $(score "$out/$name-apss.xyz" "$data/$mesh.off"), $t_apss s | $s_pcl, $t_pcl s | $(score "$out/$name-jet.xyz" "$data/$mesh.off"), $t_jet s | $ratio |"
  done
done
