// Metrics against cases with known answers: parallel squares at a known
// distance, a half-covered reference, flipped orientation, self-intersections.
#include <mlsurf/error.h>
#include <mlsurf/io.h>
#include <mlsurf/metrics.h>
#include <mlsurf/internal/peak_memory.h>

#include "test_support.h"

#include <cmath>
#include <vector>

using namespace mlsurf;

namespace {

// The rectangle [0, w] × [0, 1] at height z, two triangles facing +z (or −z).
Triangle_mesh rectangle(double w, double z, bool up = true) {
  Triangle_mesh m;
  m.vertices = {Point(0, 0, z), Point(w, 0, z), Point(w, 1, z), Point(0, 1, z)};
  if (up) m.triangles = {{0, 1, 2}, {0, 2, 3}};
  else m.triangles = {{0, 2, 1}, {0, 3, 2}};
  return m;
}

Triangle_mesh tetrahedron(double shift = 0) {
  Triangle_mesh m;
  m.vertices = {Point(shift, 0, 0), Point(1 + shift, 0, 0), Point(shift, 1, 0), Point(shift, 0, 1)};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

Metric_options options(std::size_t samples = 20000) {
  Metric_options o;
  o.samples = samples;
  return o;
}

}  // namespace

TEST(Metrics, ParallelSquaresAreExactlyTheirDistanceApart) {
  const double d = 0.0075;
  const Surface_metrics m = compare_meshes(rectangle(1, d), rectangle(1, 0), options());
  EXPECT_EQ(m.distance, "point-to-triangle");
  EXPECT_DOUBLE_EQ(m.reference_size, 1.0);
  for (const One_way_distance* w : {&m.accuracy, &m.completeness}) {
    EXPECT_NEAR(w->mean, d, 1e-12);
    EXPECT_NEAR(w->rms, d, 1e-12);
    EXPECT_NEAR(w->max, d, 1e-12);
    EXPECT_NEAR(w->normal_consistency, 1.0, 1e-12);
  }
  EXPECT_NEAR(m.chamfer_l1, d, 1e-12);
  EXPECT_NEAR(m.chamfer_l2, d * d, 1e-14);
  EXPECT_NEAR(m.hausdorff, d, 1e-12);
  EXPECT_EQ(m.f_score_at(0.005).f, 0.0);  // τ = 0.005 < d
  EXPECT_EQ(m.f_score_at(0.01).f, 1.0);
  EXPECT_EQ(m.f_score_at(0.02).f, 1.0);
  EXPECT_THROW(m.f_score_at(0.03), Error);
}

TEST(Metrics, HalfCoveredReferenceLosesHalfItsRecall) {
  // Reconstruction [0,1]×[0,1] inside the reference [0,2]×[0,1]: perfect
  // accuracy; completeness over the uncovered half is x − 1, mean ¼ overall,
  // recall at τ = 1% of 2 is ½ + ½·0.02.
  const Surface_metrics m = compare_meshes(rectangle(1, 0), rectangle(2, 0), options(100000));
  EXPECT_LT(m.accuracy.max, 1e-12);
  EXPECT_NEAR(m.completeness.mean, 0.25, 0.005);
  EXPECT_NEAR(m.completeness.max, 1.0, 0.001);
  const F_score& f = m.f_score_at(0.01);
  EXPECT_DOUBLE_EQ(f.tau, 0.02);
  EXPECT_EQ(f.precision, 1.0);
  EXPECT_NEAR(f.recall, 0.51, 0.006);
  EXPECT_NEAR(f.f, 2 * 0.51 / 1.51, 0.006);
}

TEST(Metrics, FlippedOrientationShowsOnlyInTheOrientedConsistency) {
  const Surface_metrics m = compare_meshes(rectangle(1, 0, false), rectangle(1, 0), options());
  EXPECT_NEAR(m.normal_consistency, 1.0, 1e-12);
  EXPECT_NEAR(m.accuracy.oriented_normal_consistency, -1.0, 1e-12);
  EXPECT_NEAR(m.completeness.oriented_normal_consistency, -1.0, 1e-12);
}

TEST(Metrics, AMeshAgainstItselfIsPerfectAndAShiftedOneIsNot) {
  const Surface_metrics same = compare_meshes(tetrahedron(), tetrahedron(), options());
  EXPECT_LT(same.hausdorff, 1e-12);
  EXPECT_EQ(same.f_score_at(0.005).f, 1.0);
  const Surface_metrics shifted = compare_meshes(tetrahedron(0.1), tetrahedron(), options());
  EXPECT_GT(shifted.chamfer_l1, 0.01);
  EXPECT_LE(shifted.hausdorff, 0.1 + 1e-12);  // no point moved farther than the shift
  EXPECT_LT(shifted.f_score_at(0.01).f, 0.9);
}

TEST(Metrics, SamplingFloorIsSmallPositiveAndShrinksWithMoreSamples) {
  const Surface_metrics coarse = sampling_floor(tetrahedron(), options(2000));
  const Surface_metrics fine = sampling_floor(tetrahedron(), options(50000));
  EXPECT_EQ(fine.distance, "point-to-point");
  EXPECT_GT(fine.chamfer_l1, 0);
  // Nearest-sample distance scales as 1/√n: 25× the samples, ~5× smaller.
  EXPECT_NEAR(coarse.chamfer_l1 / fine.chamfer_l1, 5.0, 1.0);
  EXPECT_GT(fine.f_score_at(0.01).f, 0.99);
}

TEST(Metrics, SelfIntersectionsAreCounted) {
  EXPECT_EQ(count_self_intersections(tetrahedron()), 0u);
  Triangle_mesh crossing = tetrahedron();
  const std::uint32_t base = std::uint32_t(crossing.vertices.size());
  // A horizontal triangle through the tetrahedron cuts its three side faces...
  crossing.vertices.insert(crossing.vertices.end(),
                           {Point(-1, -1, 0.2), Point(3, -1, 0.2), Point(-1, 3, 0.2)});
  crossing.triangles.push_back({base, base + 1, base + 2});
  EXPECT_EQ(count_self_intersections(crossing), 3u);
  // ...and a triangle far away cuts nothing.
  Triangle_mesh apart = tetrahedron();
  apart.vertices.insert(apart.vertices.end(), {Point(5, 5, 5), Point(6, 5, 5), Point(5, 6, 5)});
  apart.triangles.push_back({base, base + 1, base + 2});
  EXPECT_EQ(count_self_intersections(apart), 0u);
}

TEST(Metrics, RefusesMeshesWithoutArea) {
  Triangle_mesh empty;
  EXPECT_THROW(compare_meshes(empty, tetrahedron(), options()), Error);
  EXPECT_THROW(compare_meshes(tetrahedron(), empty, options()), Error);
  Metric_options bad = options();
  bad.f_score_fractions = {0};
  EXPECT_THROW(compare_meshes(tetrahedron(), tetrahedron(), bad), Error);
}

TEST(Metrics, ResultsDoNotDependOnTheThreadCount) {
  Metric_options one = options(), two = options();
  one.threads = 1, two.threads = 2;
  const Surface_metrics a = compare_meshes(tetrahedron(0.05), tetrahedron(), one);
  const Surface_metrics b = compare_meshes(tetrahedron(0.05), tetrahedron(), two);
  EXPECT_EQ(a.chamfer_l1, b.chamfer_l1);
  EXPECT_EQ(a.hausdorff, b.hausdorff);
  EXPECT_EQ(a.to_json(), b.to_json());
}

TEST(PeakMemory, SeesALargeAllocationAndResets) {
  ASSERT_TRUE(reset_peak_memory());
  const std::size_t before = peak_memory_bytes();
  {
    std::vector<char> block(256u << 20, 1);  // touched, so resident
    EXPECT_GE(peak_memory_bytes(), before + (200u << 20));
  }
  ASSERT_TRUE(reset_peak_memory());
  EXPECT_LT(peak_memory_bytes(), before + (100u << 20));
}
