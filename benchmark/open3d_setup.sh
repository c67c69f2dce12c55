# Sourced by the peer benchmarks: installs Debian's python3-open3d if it can
# (into $out/apt.log) and sets have_open3d to 1 when Open3D imports.
if ! /usr/bin/python3 -c "import open3d" 2>/dev/null; then
  { apt-get install -y -q python3-open3d || sudo apt-get install -y -q python3-open3d; } > "$out/apt.log" 2>&1 || true
fi
have_open3d=0
/usr/bin/python3 -c "import open3d" 2>/dev/null && have_open3d=1
