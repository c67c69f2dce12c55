#!/usr/bin/python3
"""Open3D's screened Poisson reconstruction, the peer of benchmark/compare.sh.

usage: open3d_poisson.py INPUT(.ply|.off) OUTPUT.ply DEPTH

Reads oriented points (a PLY with normals, or a NOFF file such as the
assignment files), runs TriangleMesh.create_from_point_cloud_poisson at the
given octree depth with Open3D's defaults, and writes the mesh. Needs Debian's
python3-open3d, which installs for /usr/bin/python3 only.
"""
import sys

import numpy as np
import open3d as o3d


def read_noff(path):
    with open(path) as f:
        words = f.read().split()
    if words[0] != "NOFF":
        sys.exit(f"{path}: expected a NOFF file with normals")
    n = int(words[1])
    data = np.array(words[4:4 + 6 * n], dtype=float).reshape(n, 6)
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(data[:, :3]))
    cloud.normals = o3d.utility.Vector3dVector(data[:, 3:])
    return cloud


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    source, target, depth = sys.argv[1], sys.argv[2], int(sys.argv[3])
    cloud = read_noff(source) if source.endswith(".off") else o3d.io.read_point_cloud(source)
    if not cloud.has_normals() or len(cloud.points) == 0:
        sys.exit(f"{source}: no oriented points")
    mesh, _ = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(cloud, depth=depth)
    if not o3d.io.write_triangle_mesh(target, mesh):
        sys.exit(f"cannot write {target}")
    print(f"{len(mesh.vertices)} vertices, {len(mesh.triangles)} triangles -> {target}")


if __name__ == "__main__":
    main()
