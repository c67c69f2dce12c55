#include "test_support.h"

#include <mlsurf/shapes.h>

#include <cmath>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <fstream>

namespace mlsurf::test {

double mean_error(const Triangle_mesh& mesh, const Analytic_shape& shape) {
  double sum = 0;
  for (const Point& p : mesh.vertices) sum += std::abs(shape.signed_distance(p));
  return sum / double(mesh.vertices.size());
}

double signed_volume(const Triangle_mesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles)
    v += CGAL::cross_product(mesh.vertices[t[1]] - CGAL::ORIGIN, mesh.vertices[t[2]] - CGAL::ORIGIN) *
         (mesh.vertices[t[0]] - CGAL::ORIGIN);
  return v / 6;
}

Point_cloud noisy_sphere_with_outliers() {
  Sample_options s{20000, 54};
  s.noise = 0.002;
  s.outlier_fraction = 0.01;
  return sample_shape(*make_sphere(), s);
}

std::string shared_data(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(MLSURF_SHARED_DATA) / relative;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

namespace {

struct Temporary_directory {
  std::string path;
  Temporary_directory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "mlsurf-test-XXXXXX").string();
    const char* made = ::mkdtemp(pattern.data());
    if (!made) throw std::runtime_error("cannot make a temporary directory");
    path = made;
  }
  ~Temporary_directory() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

std::string temp_dir() {
  static const Temporary_directory dir;
  return dir.path;
}

std::string write_temp(const std::string& name, const std::string& content) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

Point_cloud two_plates(double gap) {
  constexpr int n = 60;
  const double pitch = 1.0 / n;
  Point_cloud cloud;
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        cloud.points.emplace_back((i + 0.5 * side) * pitch, (j + 0.5 * side) * pitch, side * gap * pitch);
        cloud.normals.emplace_back(0, 0, side ? 1 : -1);
      }
  return cloud;
}

Triangle_mesh torus_mesh(int n, int m, double R, double r, const Vector& centre) {
  Triangle_mesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.vertices.push_back(Point((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                 r * std::sin(v)) + centre);
    }
  auto id = [&](int i, int j) { return std::uint32_t(((i + n) % n) * m + (j + m) % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

}  // namespace mlsurf::test
