#!/usr/bin/env bash
# The bad-input table: hostile files, geometry, options, outputs, signals and
# concurrent runs across every command. Each row runs one command in a fresh
# output folder and checks its exit code, a fragment of its message (an
# extended regular expression), and that it leaves no temporary file behind,
# nor any output at all where it fails.
#
#   test/bad_input_table.sh MLSURF WORK_DIR
set -uo pipefail
mlsurf=$(realpath "$1")
work=$2
rm -rf "$work"
mkdir -p "$work/in"
in=$work/in
failures=0
rows=0

# row NAME EXIT PATTERN -- ARGS...: EXIT is 0, or "fail" for any exit code
# from 1 to 125 (an error, not a crash or a signal).
row() {
  local name=$1 expected=$2 pattern=$3
  shift 4
  rows=$((rows + 1))
  local out=$work/out/$name
  rm -rf "$out"
  mkdir -p "$out"
  local text rc
  text=$(cd "$out" && "$mlsurf" "$@" 2>&1 < /dev/null)
  rc=$?
  check "$name" "$expected" "$pattern" "$rc" "$text" "$out"
}

# check NAME EXPECTED PATTERN RC TEXT OUT_DIR
check() {
  local name=$1 expected=$2 pattern=$3 rc=$4 text=$5 out=$6 problem=""
  if [ "$expected" = 0 ]; then
    [ "$rc" -eq 0 ] || problem="exit $rc, expected 0"
  elif [ "$rc" -lt 1 ] || [ "$rc" -gt 125 ]; then
    problem="exit $rc, expected an error (1..125)"
  fi
  [ -z "$problem" ] && ! grep -Eq -- "$pattern" <<< "$text" && problem="no match for '$pattern'"
  if [ -z "$problem" ]; then
    local left
    left=$(find "$out" -mindepth 1 -name '*.tmp*' -print -quit)
    [ -n "$left" ] && problem="left a temporary file: $left"
    if [ "$expected" != 0 ] && [ -z "$problem" ]; then
      left=$(find "$out" -mindepth 1 -print -quit)
      [ -n "$left" ] && problem="failed but left an output: $left"
    fi
  fi
  if [ -n "$problem" ]; then
    failures=$((failures + 1))
    printf 'FAIL %-28s %s\n     output: %s\n' "$name" "$problem" "$(head -c 600 <<< "$text")"
  fi
}

# --- inputs -------------------------------------------------------------
printf '' > "$in/empty.off"
printf 'OFFX\n1 0 0\n0 0 0\n' > "$in/header.off"
printf 'OFF\nthree 0 0\n' > "$in/counts.off"
printf 'OFF\n3 0 0\n0 0 0\n1 1 1\n' > "$in/truncated.off"
printf 'OFF\n999999999999 0 0\n0 0 0\n' > "$in/absurd.off"
printf 'NOFF\n1 0 0\n0 0 0 1\n' > "$in/short_vertex.off"
printf 'OFF\n2 0 0\n0 0 0\nnan 1 1\n' > "$in/nan.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' > "$in/bad_face.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n' > "$in/needle_triangle.off"
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' > "$in/tet.off"
printf 'OFF\n\x1b[2J\x07\x01\xff 0 0\n' > "$in/control_bytes.off"
printf '0 0 0\n1 inf 1\n' > "$in/inf.xyz"
printf '0 0 0\n1 one 1\n' > "$in/word.xyz"
printf '0 0 0 1\n' > "$in/four_columns.xyz"
printf '0 0 0\n1 1 1 0 0 1\n' > "$in/mixed_columns.xyz"
printf '0 0 0\n' > "$in/one.xyz"
printf '1 1 1\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n' > "$in/same.xyz"
for i in $(seq 0 30); do echo "$i $((2 * i)) $((3 * i))"; done > "$in/line.xyz"
for i in $(seq 0 9); do for j in $(seq 0 9); do echo "$i $j 0"; done; done > "$in/plane.xyz"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n' > "$in/bad_index.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf -5 1 2\n' > "$in/before_first.obj"
printf 'v 0 0 0\nv 1 0 0\nvn 0 0 1\n' > "$in/normal_count.obj"
ply_header='ply\nformat %s 1.0\nelement vertex %s\nproperty float x\nproperty float y\nproperty float z\n'
# shellcheck disable=SC2059  # the header is the format
printf "$ply_header" ascii 2 > "$in/no_end_header.ply"
printf 'ply\nformat binary_middle_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n' > "$in/ply_format.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n' > "$in/ply_type.ply"
# shellcheck disable=SC2059
{ printf "$ply_header" binary_little_endian 4; printf 'end_header\n'; head -c 20 /dev/zero; } > "$in/ply_truncated.ply"
# shellcheck disable=SC2059
{ printf "$ply_header" binary_little_endian 4000000000; printf 'end_header\n'; } > "$in/ply_absurd.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\nend_header\n1 0 0 0\n' > "$in/ply_list.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n' > "$in/ply_no_z.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 1 1\n' > "$in/ply_two_vertex.ply"
mkdir -p "$in/folder.ply"
ln -sf /dev/zero "$in/zero.xyz"
# Clouds from mlsurf itself: a sample of the tetrahedron, scaled, shifted,
# duplicated, with flipped normals, and two clusters apart.
"$mlsurf" sample "$in/tet.off" -n 2000 --seed 3 -o "$in/tet_sample.xyz" > /dev/null
# moved SCALE SHIFT: the sample scaled by SCALE, then shifted by SHIFT along x
moved() {
  awk -v s="$1" -v t="$2" '{ printf "%.17g %.17g %.17g %s %s %s\n", $1 * s + t, $2 * s, $3 * s, $4, $5, $6 }' \
    "$in/tet_sample.xyz"
}
moved 1e40 0 > "$in/huge.xyz"
moved 1e-40 0 > "$in/tiny.xyz"
moved 1e-20 0 > "$in/small.xyz"
moved 1 1e12 > "$in/far_origin.xyz"
cat "$in/tet_sample.xyz" "$in/tet_sample.xyz" > "$in/doubled.xyz"
awk 'NR % 2 { $4 = -$4; $5 = -$5; $6 = -$6 } { print }' "$in/tet_sample.xyz" > "$in/half_flipped.xyz"
awk '{ print $1, $2, $3, 0, 0, 0 }' "$in/tet_sample.xyz" > "$in/zero_normals.xyz"
awk '{ print $1, $2, $3, $4 * 10, $5 * 10, $6 * 10 }' "$in/tet_sample.xyz" > "$in/long_normals.xyz"
{ cat "$in/tet_sample.xyz"; moved 1 20; } > "$in/far_clusters.xyz"
{ cat "$in/tet_sample.xyz"; moved 1 1e7; } > "$in/very_far_clusters.xyz"
awk '{ print $1, $2, $3 }' "$in/tet_sample.xyz" > "$in/no_normals.xyz"

# --- malformed files ----------------------------------------------------
row empty_file fail "empty file" -- info "$in/empty.off"
row off_header fail "expected an OFF" -- info "$in/header.off"
row off_counts fail "vertex and face counts" -- reconstruct "$in/counts.off" -o m.ply
row off_truncated fail "truncated" -- reconstruct "$in/truncated.off" -o m.ply
row off_absurd_count fail "more than the .* remaining bytes" -- info "$in/absurd.off"
row off_short_vertex fail "needs 6 numbers" -- info "$in/short_vertex.off"
row off_nan fail "NaN or infinite" -- reconstruct "$in/nan.off" -o m.ply
row off_face_index fail "a face uses vertex 7" -- metrics "$in/tet.off" "$in/bad_face.off"
row off_control_bytes fail "'\\\\x1b\[2J\\\\x07\\\\x01\\\\xff'" -- info "$in/control_bytes.off"
row xyz_inf fail "NaN or infinite" -- info "$in/inf.xyz"
row xyz_word fail "'one' is not a number" -- info "$in/word.xyz"
row xyz_four_columns fail "4 columns" -- info "$in/four_columns.xyz"
row xyz_mixed_columns fail "columns" -- reconstruct "$in/mixed_columns.xyz" -o m.ply
row obj_bad_index fail "bad face index 'x'" -- metrics "$in/tet.off" "$in/bad_index.obj"
row obj_before_first fail "before the first vertex" -- metrics "$in/tet.off" "$in/before_first.obj"
row obj_normal_count fail "counts must match" -- info "$in/normal_count.obj"
row ply_no_end_header fail "end_header" -- info "$in/no_end_header.ply"
row ply_format fail "unknown PLY format 'binary_middle_endian'" -- info "$in/ply_format.ply"
row ply_type fail "unknown property type 'quaternion'" -- info "$in/ply_type.ply"
row ply_truncated fail "truncated" -- reconstruct "$in/ply_truncated.ply" -o m.ply
row ply_absurd_count fail "more than the .* remaining bytes" -- info "$in/ply_absurd.ply"
row ply_list_coordinate fail "vertex property 'x' is a list" -- info "$in/ply_list.ply"
row ply_no_z fail "lacks x, y or z" -- info "$in/ply_no_z.ply"
row ply_two_vertex fail "a second 'vertex' element" -- info "$in/ply_two_vertex.ply"
row folder_input fail "is a directory" -- info "$in/folder.ply"
row missing_input fail "cannot open the file" -- reconstruct "$in/nothing.ply" -o m.ply
row unknown_format fail "unknown format '.las'" -- info "$in/cloud.las"
row no_extension fail "no file extension" -- info "$in/cloud"
row device_input fail "is a device or a socket" -- info "$in/zero.xyz"
row mesh_without_area fail "no area to sample" -- sample "$in/needle_triangle.off" -n 100 -o s.ply

# --- hostile geometry ---------------------------------------------------
row one_point fail "at least 2 points" -- reconstruct "$in/one.xyz" -o m.ply
row one_distinct_point fail "only 1 distinct points" -- reconstruct "$in/same.xyz" -o m.ply
row collinear fail "lie on a line" -- reconstruct "$in/line.xyz" -o m.ply
row coplanar fail "lie in a plane" -- reconstruct "$in/plane.xyz" -o m.ply
row scale_1e40 fail "extent" -- reconstruct "$in/huge.xyz" -o m.ply
row scale_1e-40 fail "extent" -- reconstruct "$in/tiny.xyz" -o m.ply
row scale_1e-20 0 "genus 0" -- reconstruct "$in/small.xyz" -o m.ply
row far_from_origin 0 "genus 0" -- reconstruct "$in/far_origin.xyz" -o m.ply
row duplicates_merged 0 "2000 duplicate" -- reconstruct "$in/doubled.xyz" -o m.ply
row half_flipped_normals 0 "warning: .*inconsistently oriented.*--estimate-normals" -- reconstruct "$in/half_flipped.xyz" -o m.ply
row zero_normals fail "normal" -- reconstruct "$in/zero_normals.xyz" -o m.ply
row long_normals 0 "genus 0" -- reconstruct "$in/long_normals.xyz" -o m.ply
row far_clusters 0 "2 components" -- reconstruct "$in/far_clusters.xyz" -o m.ply
row very_far_clusters fail "lie on a line .*clusters farther apart" -- reconstruct "$in/very_far_clusters.xyz" -o m.ply
row no_normals fail "estimate-normals" -- reconstruct "$in/no_normals.xyz" -o m.ply
row normals_too_few fail "needs at least 10 points" -- normals "$in/one.xyz" -o n.ply

# --- impossible options -------------------------------------------------
row threads_huge fail "threads must be 0 \(all cores\) or 1\.\.256" -- reconstruct builtin:sphere:500 -o m.ply --threads 100000
row threads_negative fail "threads must be" -- reconstruct builtin:sphere:500 -o m.ply --threads -1
row resolution_one fail "bad resolution '1'" -- reconstruct builtin:sphere:500 -o m.ply --resolution 1
row resolution_word fail "bad resolution 'abc'" -- reconstruct builtin:sphere:500 -o m.ply --resolution abc
row radius_negative fail "bad length '-1'" -- reconstruct builtin:sphere:500 -o m.ply --radius -1
row radius_zero fail "bad length '0'" -- reconstruct builtin:sphere:500 -o m.ply --radius 0
row memory_limit_below_a_byte fail "less than one byte" -- reconstruct builtin:sphere:500 -o m.ply --memory-limit 0.5
row memory_limit_tiny fail "over the memory limit of 1.0 KiB" -- reconstruct builtin:sphere:500 -o m.ply --memory-limit 1K
row method_unknown fail "unknown method 'bogus'" -- reconstruct builtin:sphere:500 -o m.ply --method bogus
row degree_five fail "degree must be 0, 1 or 2" -- reconstruct builtin:sphere:500 -o m.ply --degree 5
row weight_unknown fail "unknown weight 'bogus'" -- reconstruct builtin:sphere:500 -o m.ply --weight bogus
row neighbours_one fail "k must be in 3\.\.1000" -- normals "$in/tet_sample.xyz" -o n.ply --k 1
row min_component_two fail "min_component" -- reconstruct builtin:sphere:500 -o m.ply --min-component 2
row unknown_option fail "unknown option '--bogus'" -- reconstruct builtin:sphere:500 -o m.ply --bogus
row unknown_command fail "unknown command 'bogus'" -- bogus
row builtin_unknown fail "unknown built-in shape 'nosuch'" -- reconstruct builtin:nosuch -o m.ply
row builtin_count fail "bad point count '3'" -- reconstruct builtin:sphere:3 -o m.ply
row sample_count_zero fail "-n must be positive" -- sample "$in/tet.off" -n 0 -o s.ply
row sample_noise_negative fail "noise must be zero or positive" -- sample "$in/tet.off" -n 100 --noise -1 -o s.ply
row scan_no_views fail "view count must be in 1\.\.10000" -- scan "$in/tet.off" --views 0 -o s.ply
row scan_camera_inside fail "camera distance must exceed 0\.5" -- scan "$in/tet.off" --distance 0.1 -o s.ply
row scan_angle fail "grazing-angle cut must lie in" -- scan "$in/tet.off" --max-angle 100 -o s.ply
row metrics_no_reference fail "missing REFERENCE" -- metrics "$in/tet.off"
row metrics_few_samples fail "--samples must be at least 100" -- metrics "$in/tet.off" "$in/tet.off" --samples 10
row compare_unknown_method fail "unknown method 'bogus'" -- compare builtin:sphere:500 --methods bogus -o cmp
row smooth_unknown_method fail "unknown projection 'bogus'" -- smooth builtin:sphere:500 -o s.ply --method bogus
row smooth_pss_without_normals fail "needs oriented normals" -- smooth "$in/no_normals.xyz" -o s.ply --method pss
row smooth_degree_four fail "--degree must be 0, 1, 2 or 3" -- smooth builtin:sphere:500 -o s.ply --degree 4
row smooth_iterations_zero fail "iterations must be in 1\.\.1000" -- smooth builtin:sphere:500 -o s.ply --iterations 0
row smooth_output_is_input fail "is the input" -- smooth "$in/tet_sample.xyz" -o "$in/tet_sample.xyz"
row resample_both_targets fail "give one of --spacing L or --upsample K" -- resample builtin:sphere:500 -o r.ply --spacing 1 --upsample 2
row resample_no_target fail "give one of --spacing L or --upsample K" -- resample builtin:sphere:500 -o r.ply
row resample_upsample_zero fail "--upsample must lie in" -- resample builtin:sphere:500 -o r.ply --upsample 0
row resample_spacing_negative fail "bad length '-1'" -- resample builtin:sphere:500 -o r.ply --spacing -1
row resample_spacing_tiny fail "over 2e8 candidates" -- resample builtin:sphere:500 -o r.ply --spacing 0.0001
row info_no_input fail "missing INPUT" -- info
row view_unknown_option fail "unknown option '--bogus'" -- view --bogus

# --- outputs ------------------------------------------------------------
cp "$in/tet_sample.xyz" "$in/victim.xyz"
ln -sf "$in/victim.xyz" "$in/victim_link.xyz"
row output_missing fail "give the output mesh with -o" -- reconstruct builtin:sphere:500
row output_unknown_format fail "unknown mesh format" -- reconstruct builtin:sphere:500 -o m.las
row output_is_input fail "is the input; writing it would destroy the input" -- normals "$in/victim.xyz" -o "$in/victim.xyz"
row output_is_input_by_link fail "is the input" -- normals "$in/victim.xyz" -o "$in/victim_link.xyz"
row output_is_mesh fail "is the mesh" -- sample "$in/tet.off" -n 100 -o "$in/tet.off"
row report_is_output fail "--report and the output are the same file" -- reconstruct builtin:sphere:500 -o m.ply --report m.ply
row output_folder_missing fail "the folder .* does not exist" -- reconstruct builtin:sphere:500 -o no/such/m.ply
row report_folder_missing fail "--report .* the folder" -- reconstruct builtin:sphere:500 -o m.ply --report no/r.json
row output_is_folder fail "is a folder; give a file name" -- reconstruct builtin:sphere:500 -o "$in/folder.ply"
cmp -s "$in/tet_sample.xyz" "$in/victim.xyz" || { failures=$((failures + 1)); echo "FAIL the input victim.xyz was changed"; }

# --- signals: the run stops, and leaves neither the output nor a temporary
for signal in TERM INT HUP; do
  rows=$((rows + 1))
  out=$work/out/signal_$signal
  mkdir -p "$out"
  (cd "$out" && exec "$mlsurf" reconstruct builtin:sphere:300000 -o m.ply --resolution 500 > log 2>&1) &
  pid=$!
  sleep 1.5
  kill -s "$signal" "$pid"
  { wait "$pid"; } 2> /dev/null
  rc=$?
  rm -f "$out/log"
  check "signal_$signal" fail "" "$([ "$rc" -gt 128 ] && echo 1 || echo 0)" "" "$out"
done

# --- concurrent runs to one output: each finishes whole; the file is one of them
rows=$((rows + 1))
out=$work/out/concurrent
mkdir -p "$out"
pids=()
for seed in 1 2 3; do
  (cd "$out" && exec "$mlsurf" sample "$in/tet.off" -n 5000 --seed $seed -o shared.ply > /dev/null 2>&1) &
  pids+=($!)
done
concurrent_failed=0
for pid in "${pids[@]}"; do wait "$pid" || concurrent_failed=1; done
text=$("$mlsurf" info "$out/shared.ply" 2>&1)
if [ $concurrent_failed = 1 ] || ! grep -Eq "points: +5000" <<< "$text" ||
   [ -n "$(find "$out" -name '*.tmp*' -print -quit)" ]; then
  failures=$((failures + 1))
  echo "FAIL concurrent: three writers of one file: $text"
fi

echo "bad-input table: $rows rows, $failures failures"
[ $failures -eq 0 ]
