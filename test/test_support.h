// Helpers shared by the tests: the shared data folder, temporary files, test grids.
#pragma once
#include <mlsurf/grid.h>
#include <mlsurf/shapes.h>
#include <mlsurf/types.h>

#include <gtest/gtest.h>

#include <string>

namespace mlsurf::test {

/// Path of a file in ../shared/data, or "" when the folder is absent.
std::string shared_data(const std::string& relative);

/// A fresh temporary directory for this test, removed at exit.
std::string temp_dir();

/// Writes `content` to `name` in temp_dir() and returns the path.
std::string write_temp(const std::string& name, const std::string& content);

/// The grid of `cells`³ cells filling the cube [−half, half]³.
inline Grid_3 cube_grid(double half, int cells) {
  Grid_3 grid;
  grid.origin = Point(-half, -half, -half);
  grid.cell_size = {2 * half / cells, 2 * half / cells, 2 * half / cells};
  grid.cells = {cells, cells, cells};
  return grid;
}

/// The volume a closed mesh encloses, positive when its normals point out.
double signed_volume(const Triangle_mesh& mesh);

/// Mean distance of the mesh's vertices to an analytic shape's surface.
double mean_error(const Triangle_mesh& mesh, const Analytic_shape& shape);

/// 20000 points of the unit sphere with Gaussian noise (σ = 0.002 of the
/// diagonal) and 1% of them replaced by uniform outliers with random normals.
Point_cloud noisy_sphere_with_outliers();

/// Two 60 × 60 plates of pitch 1/60, the second offset by half a pitch in x
/// and y and by `gap` pitches in z: a thin slab, with its outward normals
/// (−z below, +z above).
Point_cloud two_plates(double gap);

/// A quad-grid torus of n × m vertices about `centre` (the z axis through
/// it), radii R and r, each quad cut into two triangles, oriented outward.
Triangle_mesh torus_mesh(int n, int m, double R = 2, double r = 1, const Vector& centre = Vector(0, 0, 0));

}  // namespace mlsurf::test

/// Skips the test when the shared data file is absent.
#define MLSURF_REQUIRE_DATA(path_variable, relative)                                \
  const std::string path_variable = ::mlsurf::test::shared_data(relative);          \
  if (path_variable.empty()) GTEST_SKIP() << "../shared/data not present: " << relative
