// The virtual scanner: points on the surface within the stated noise, the
// grazing cut, occlusion, misregistration by the stated amount, determinism.
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/virtual_scan.h>

#include "test_support.h"

#include <omp.h>

#include <cmath>
#include <set>
#include <tuple>

using namespace mlsurf;

namespace {

constexpr double pi = 3.14159265358979323846;

// A latitude-longitude unit sphere, outward, within 2e-4 of the true sphere.
Triangle_mesh unit_sphere_mesh(int slices = 240, int stacks = 120) {
  Triangle_mesh m;
  m.vertices.emplace_back(0, 0, 1);
  for (int s = 1; s < stacks; ++s)
    for (int l = 0; l < slices; ++l) {
      const double theta = pi * s / stacks, phi = 2 * pi * l / slices;
      m.vertices.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  m.vertices.emplace_back(0, 0, -1);
  const auto ring = [&](int s, int l) { return std::uint32_t(1 + (s - 1) * slices + (l % slices)); };
  const std::uint32_t south = std::uint32_t(m.vertices.size() - 1);
  for (int l = 0; l < slices; ++l) {
    m.triangles.push_back({0, ring(1, l), ring(1, l + 1)});
    for (int s = 1; s + 1 < stacks; ++s) {
      m.triangles.push_back({ring(s, l), ring(s + 1, l), ring(s + 1, l + 1)});
      m.triangles.push_back({ring(s, l), ring(s + 1, l + 1), ring(s, l + 1)});
    }
    m.triangles.push_back({ring(stacks - 1, l), south, ring(stacks - 1, l + 1)});
  }
  return m;
}

Vector unit(const Vector& v) { return v / std::sqrt(v.squared_length()); }
double length(const Vector& v) { return std::sqrt(v.squared_length()); }
const double sphere_diagonal = 2 * std::sqrt(3.0);

}  // namespace

TEST(VirtualScan, SixViewsOfASphereLieWithinTheStatedNoise) {
  Scan_options o;
  o.views = 6;
  o.resolution = 128;
  o.misregistration = 0;
  const Scan scan = scan_mesh(unit_sphere_mesh(), o);
  ASSERT_EQ(scan.cameras.size(), 6u);
  ASSERT_GT(scan.cloud.size(), 6u * 3000);
  ASSERT_EQ(scan.view.size(), scan.cloud.size());
  // Noise is along the ray: the radial offset is σ·cos(incidence), σ = noise × range.
  double sum_z2 = 0;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const Point& p = scan.cloud.points[i];
    const Point& eye = scan.cameras.at(std::size_t(scan.view[i]));
    const Vector radial = unit(p - CGAL::ORIGIN), ray = unit(p - eye);
    const double sigma = o.noise * length(p - eye) * std::abs(ray * radial);
    const double offset = length(p - CGAL::ORIGIN) - 1;
    EXPECT_LT(std::abs(offset), 6 * sigma + 2e-4) << "point " << i;
    sum_z2 += CGAL::square(offset / sigma);
    // The scanner's normals: facing the camera, close to the sphere's.
    EXPECT_GT(scan.cloud.normals[i] * (eye - p), 0);
    EXPECT_GT(scan.cloud.normals[i] * radial, std::cos(25 * pi / 180)) << "point " << i;
  }
  EXPECT_NEAR(std::sqrt(sum_z2 / double(scan.cloud.size())), 1.0, 0.05) << "the noise has the stated σ";
}

TEST(VirtualScan, OneViewSeesTheNearSideAndLosesGrazingReturns) {
  const Triangle_mesh sphere = unit_sphere_mesh();
  Scan_options o;
  o.cameras = {Point(0, 0, 5)};
  o.noise = 0;
  o.misregistration = 0;
  o.exact_normals = true;  // no return lost to the normal fit: the counts add up
  o.max_angle = 90;
  const Scan all = scan_mesh(sphere, o);
  o.max_angle = 60;
  const Scan cut = scan_mesh(sphere, o);
  ASSERT_EQ(cut.dropped_grazing.size(), 1u);
  EXPECT_EQ(all.cloud.size(), cut.cloud.size() + cut.dropped_grazing[0] - all.dropped_grazing[0]);

  std::set<std::tuple<double, double, double>> kept;
  for (const Point& p : cut.cloud.points) kept.emplace(p.x(), p.y(), p.z());
  std::size_t near_cut = 0;
  for (const Point& p : all.cloud.points) {
    EXPECT_GT(p.z(), 0.19) << "occlusion: only the near cap (z > 1/5) is visible from (0, 0, 5)";
    const double incidence = std::acos(std::abs(unit(p - o.cameras[0]) * unit(p - CGAL::ORIGIN))) * 180 / pi;
    const bool is_kept = kept.count({p.x(), p.y(), p.z()}) > 0;
    // Face normals differ from the sphere's by under a degree.
    if (incidence < 59) EXPECT_TRUE(is_kept) << "incidence " << incidence;
    if (incidence > 61) EXPECT_FALSE(is_kept) << "incidence " << incidence;
    near_cut += incidence > 59 && incidence < 61;
  }
  EXPECT_GT(near_cut, 0u);
  EXPECT_GT(cut.dropped_grazing[0], all.cloud.size() / 10);
}

TEST(VirtualScan, EachViewMovesRigidlyByTheStatedAmount) {
  const Triangle_mesh sphere = unit_sphere_mesh();
  Scan_options o;
  o.views = 5;
  o.resolution = 64;
  o.misregistration = 0;
  const Scan still = scan_mesh(sphere, o);
  o.misregistration = 0.01;
  const Scan moved = scan_mesh(sphere, o);
  ASSERT_EQ(still.cloud.size(), moved.cloud.size());
  const double bound = o.misregistration * sphere_diagonal;
  for (int v = 0; v < 5; ++v) {
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < still.cloud.size(); ++i)
      if (still.view[i] == v) mine.push_back(i);
    ASSERT_GT(mine.size(), 100u);
    double largest = 0;
    for (std::size_t i : mine) {
      ASSERT_EQ(moved.view[i], v);
      const double d = length(moved.cloud.points[i] - still.cloud.points[i]);
      EXPECT_LE(d, bound * (1 + 1e-9));
      largest = std::max(largest, d);
    }
    EXPECT_GT(largest, bound / 4) << "view " << v << " is misregistered";
    // Rigid: distances within the view and angles of normals are kept.
    for (std::size_t a = 0; a < mine.size(); a += 37) {
      const std::size_t i = mine[a], j = mine[(a * 7 + 11) % mine.size()];
      EXPECT_NEAR(length(moved.cloud.points[i] - moved.cloud.points[j]),
                  length(still.cloud.points[i] - still.cloud.points[j]), 1e-5);
      EXPECT_NEAR(moved.cloud.normals[i] * moved.cloud.normals[j], still.cloud.normals[i] * still.cloud.normals[j],
                  1e-5);
    }
  }
}

TEST(VirtualScan, TheSameScanOnAnyNumberOfThreadsAndOutliersAsAsked) {
  const Triangle_mesh sphere = unit_sphere_mesh(60, 30);
  Scan_options o;
  o.views = 3;
  o.resolution = 64;
  o.outlier_fraction = 0.05;
  omp_set_num_threads(1);
  const Scan one = scan_mesh(sphere, o);
  omp_set_num_threads(2);
  const Scan two = scan_mesh(sphere, o);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.cloud.size(), two.cloud.size());
  for (std::size_t i = 0; i < one.cloud.size(); ++i) {
    ASSERT_EQ(one.cloud.points[i], two.cloud.points[i]);
    ASSERT_EQ(one.cloud.normals[i], two.cloud.normals[i]);
  }
  std::size_t off_surface = 0;
  for (const Point& p : one.cloud.points) off_surface += std::abs(length(p - CGAL::ORIGIN) - 1) > 0.05;
  const double scanned = double(one.cloud.size()) / 1.05;
  EXPECT_NEAR(double(off_surface), 0.05 * scanned * 0.9, 0.03 * scanned) << "most uniform outliers lie off the surface";
}

TEST(VirtualScan, RefusesImpossibleOptions) {
  const Triangle_mesh sphere = unit_sphere_mesh(20, 10);
  Scan_options o;
  o.distance = 0.4;
  EXPECT_THROW(scan_mesh(sphere, o), Error);
  o = Scan_options{};
  o.cameras = {Point(0, 0, 0.5)};
  EXPECT_THROW(scan_mesh(sphere, o), Error) << "a camera inside the bounding sphere";
  o = Scan_options{};
  o.max_angle = 0;
  EXPECT_THROW(scan_mesh(sphere, o), Error);
  EXPECT_THROW(scan_mesh(Triangle_mesh{}, Scan_options{}), Error);
}

TEST(VirtualScan, ViewIdsRoundTripThroughPly) {
  Scan_options o;
  o.views = 2;
  o.resolution = 32;
  const Scan scan = scan_mesh(unit_sphere_mesh(40, 20), o);
  const std::string path = test::temp_dir() + "/scan.ply";
  write_points(path, scan.cloud.points, scan.cloud.normals, {}, scan.view);
  const Point_cloud back = read_points(path);
  ASSERT_EQ(back.size(), scan.cloud.size());
  EXPECT_TRUE(back.has_valid_normals());
  EXPECT_THROW(write_points(test::temp_dir() + "/scan.xyz", scan.cloud.points, {}, {}, scan.view), Error);
}
