// Winding-number normal consistency: the treecode's sums against the plain
// sums, and the orientation it gives; the orientation confidence.
#include <mlsurf/error.h>
#include <mlsurf/internal/winding_consistency.h>
#include <mlsurf/io.h>
#include <mlsurf/normals.h>
#include <mlsurf/shapes.h>

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "test_support.h"

using namespace mlsurf;
using mlsurf::internal::Winding_consistency_sums;

namespace {

std::vector<Vector> random_vectors(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  std::vector<Vector> v(n);
  for (Vector& x : v) x = Vector(normal(rng), normal(rng), normal(rng));
  return v;
}

double relative_error(const std::vector<Vector>& a, const std::vector<Vector>& b) {
  double e = 0, s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e += (a[i] - b[i]).squared_length(), s += b[i].squared_length();
  return std::sqrt(e / s);
}

}  // namespace

TEST(WindingConsistency, ALeafsSumsAreThePlainSums) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {16, 3});  // one leaf: every term summed
  const Winding_consistency_sums sums(cloud.points);
  const std::vector<Vector> mu = random_vectors(16, 5);
  std::vector<double> a, a_plain;
  sums.apply_a(mu, 0.1, a);
  Winding_consistency_sums::brute_force_a(cloud.points, mu, 0.1, a_plain);
  for (std::size_t i = 0; i < 16; ++i) EXPECT_NEAR(a[i], a_plain[i], 1e-12 * (1 + std::abs(a_plain[i])));
}

TEST(WindingConsistency, TheTreecodeAgreesWithThePlainSums) {
  const Point_cloud cloud = sample_shape(*make_torus(), {4000, 11});
  const Winding_consistency_sums sums(cloud.points);
  const std::vector<Vector> mu = random_vectors(cloud.size(), 7);
  std::vector<double> s(cloud.size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sin(double(i));
  const double width = 0.02;
  std::vector<double> a, a_plain;
  std::vector<Vector> at, at_plain, g, g_plain;
  sums.apply_a(mu, width, a);
  sums.apply_at(s, width, at);
  sums.apply_g(mu, width, g);
  Winding_consistency_sums::brute_force_a(cloud.points, mu, width, a_plain);
  Winding_consistency_sums::brute_force_at(cloud.points, s, width, at_plain);
  Winding_consistency_sums::brute_force_g(cloud.points, mu, width, g_plain);
  double e = 0, norm = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e += (a[i] - a_plain[i]) * (a[i] - a_plain[i]), norm += a_plain[i] * a_plain[i];
  EXPECT_LT(std::sqrt(e / norm), 0.05);
  EXPECT_LT(relative_error(at, at_plain), 0.05);
  EXPECT_LT(relative_error(g, g_plain), 0.05);
}

TEST(WindingConsistency, OrientsASphereOutwards) {
  Point_cloud cloud = sample_shape(*make_sphere(), {3000, 13});
  Normal_estimation_options o;
  o.orientation = Normal_estimation_options::Orientation::wnnc;
  estimate_normals(cloud, o);
  std::size_t outward = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) outward += (cloud.points[i] - CGAL::ORIGIN) * cloud.normals[i] > 0;
  EXPECT_EQ(outward, cloud.size());
}

TEST(WindingConsistency, GivesTheSameNormalsOnAnyThreadCount) {
  const Point_cloud cloud = sample_shape(*make_torus(), {3000, 17});
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<Vector> one = internal::winding_consistency_normals(cloud.points, 0.02, 0.1, 10);
  omp_set_num_threads(2);
  const std::vector<Vector> two = internal::winding_consistency_normals(cloud.points, 0.02, 0.1, 10);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], two[i]) << i;
}

TEST(WindingConsistency, CancelsOnRequest) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {500, 19});
  int calls = 0;
  const std::vector<Vector> none =
      internal::winding_consistency_normals(cloud.points, 0.02, 0.1, 40, [&](double) { return ++calls < 3; });
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(calls, 3);
}

TEST(WindingConsistency, GivesATorusItsNormals) {
  Point_cloud cloud = sample_shape(*make_torus(), {4000, 23});
  const std::vector<Vector> exact = cloud.normals;
  Normal_estimation_options o;
  o.orientation = Normal_estimation_options::Orientation::wnnc;
  estimate_normals(cloud, o);
  const Normal_comparison c = compare_normals(cloud.normals, exact);
  EXPECT_EQ(c.flipped_fraction, 0.0);
  EXPECT_LT(c.p95, 10.0);
}

// bunny-500.off: 502 points, where the spanning tree flips 9.8%.
TEST(WindingConsistency, OrientsASparseBunny) {
  MLSURF_REQUIRE_DATA(path, "assignment/bunny-500.off");
  const Point_cloud reference = read_points(path);
  double flipped[2];
  for (int m = 0; m < 2; ++m) {
    Point_cloud cloud = reference;
    Normal_estimation_options o;
    o.orientation = m ? Normal_estimation_options::Orientation::wnnc : Normal_estimation_options::Orientation::mst;
    estimate_normals(cloud, o);
    flipped[m] = compare_normals(cloud.normals, reference.normals).flipped_fraction;
  }
  EXPECT_LE(flipped[1], 0.02) << "mst " << flipped[0];
  EXPECT_LT(flipped[1], 0.5 * flipped[0]);
}

TEST(OrientationConfidence, IsHighWhereNormalsAgreeAndNegativeWhereOneIsFlipped) {
  Point_cloud cloud = sample_shape(*make_sphere(), {4000, 29});
  std::vector<bool> flipped(cloud.size(), false);
  for (std::size_t i = 0; i < cloud.size(); i += 200) cloud.normals[i] = -cloud.normals[i], flipped[i] = true;
  const std::vector<double> confidence = orientation_confidence(cloud.points, cloud.normals);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (flipped[i]) EXPECT_LT(confidence[i], 0.0) << i;
    else EXPECT_GT(confidence[i], 0.2) << i;
  }
}

TEST(OrientationConfidence, RefusesMismatchedAndZeroNormals) {
  Point_cloud cloud = sample_shape(*make_sphere(), {100, 31});
  std::vector<Vector> short_list(cloud.normals.begin(), cloud.normals.end() - 1);
  EXPECT_THROW(orientation_confidence(cloud.points, short_list), Error);
  cloud.normals[7] = CGAL::NULL_VECTOR;
  EXPECT_THROW(orientation_confidence(cloud.points, cloud.normals), Error);
}

// Two square plates a spacing apart, the faces of a thin open slab: the
// global solve gives them opposite, outward normals (the spanning tree
// turns one plate inwards, and at a quarter spacing WNNC does too).
TEST(WindingConsistency, KeepsTwoPlatesASpacingApartOpposite) {
  Point_cloud cloud = test::two_plates(1);
  const std::vector<Vector> outward = cloud.normals;
  Normal_estimation_options o;
  o.orientation = Normal_estimation_options::Orientation::wnnc;
  estimate_normals(cloud, o);
  EXPECT_LT(compare_normals(cloud.normals, outward).flipped_fraction, 0.01);
}
