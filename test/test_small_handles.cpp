// Where a mesh has handles smaller than a block: patch_genus on surfaces
// with boundary whose answer is known, and Small_handles on tori of two sizes.
#include <mlsurf/internal/small_handles.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <cmath>
#include <numeric>

using namespace mlsurf;
using mlsurf::test::torus_mesh;
using internal::patch_genus;
using internal::Small_handles;

namespace {

// The triangles of `mesh` whose first vertex passes `keep`.
template <class Keep>
std::vector<std::uint32_t> triangles_where(const Triangle_mesh& mesh, Keep keep) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    if (keep(mesh.triangles[t][0])) out.push_back(t);
  return out;
}

Triangle_mesh joined(Triangle_mesh a, const Triangle_mesh& b) {
  const auto offset = std::uint32_t(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

}  // namespace

TEST(SmallHandles, PatchGenusCountsTheHandlesOfSurfacesWithBoundary) {
  const int n = 24, m = 12;
  const Triangle_mesh t = torus_mesh(n, m, 2, 1);
  std::vector<std::uint32_t> all(t.triangles.size());
  std::iota(all.begin(), all.end(), 0u);
  EXPECT_EQ(patch_genus(t, all), 1) << "the closed torus";
  std::vector<std::uint32_t> punctured(all.begin() + 1, all.end());
  EXPECT_EQ(patch_genus(t, punctured), 1) << "one triangle out: a handle with one boundary loop";
  EXPECT_EQ(patch_genus(t, triangles_where(t, [&](std::uint32_t v) { return v / m < n / 2; })), 0)
      << "half the ring: a tube, two boundary loops";
  EXPECT_EQ(patch_genus(t, triangles_where(t, [&](std::uint32_t v) { return v / m != 0; })), 0)
      << "the ring cut once: one tube";
  EXPECT_EQ(patch_genus(t, triangles_where(t, [&](std::uint32_t v) { return v % m != 0; })), 0)
      << "cut along the other way: an annulus";
  EXPECT_EQ(patch_genus(t, triangles_where(t, [&](std::uint32_t v) { return (v / m) % 4 != 0; })), 0)
      << "six pieces of tube";
  // Two triangles that share only a vertex: two disks, not one pinched surface.
  Triangle_mesh bowtie;
  bowtie.vertices = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(-1, 0, 0), Point(0, -1, 0)};
  bowtie.triangles = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_EQ(patch_genus(bowtie, {0, 1}), 0);
  EXPECT_EQ(patch_genus(t, {}), 0);
}

TEST(SmallHandles, FindsTheHandleSmallerThanABlockAndNotTheLargerOne) {
  // A torus 6 across and one 0.6 across, far apart.
  const Triangle_mesh large = torus_mesh(48, 16, 2, 1), small = torus_mesh(24, 12, 0.2, 0.1, Vector(10, 0, 0));
  const Triangle_mesh both = joined(large, small);
  const Small_handles none(large, 1.0);
  EXPECT_TRUE(none.empty()) << none.windows() << " windows: the large torus's hole is no small handle";
  const Small_handles found(both, 1.0, 1);
  ASSERT_FALSE(found.empty());
  for (const Point& p : small.vertices) EXPECT_EQ(found.weight(p, 0.5), 1.0) << p;
  for (const Point& p : large.vertices) EXPECT_EQ(found.weight(p, 0.5), 0.0) << p;
  // The weight falls linearly beyond the windows, to 0 at the ramp.
  const double beyond = found.weight(Point(10, 0, 1.5), 1.0);
  EXPECT_GT(beyond, 0.0);
  EXPECT_LT(beyond, 1.0);
  EXPECT_TRUE(found.near(Point(10.5, 0.5, 1.5), Point(11, 1, 2), 1.0));
  EXPECT_FALSE(found.near(Point(0, 0, 0), Point(1, 1, 1), 1.0));
  // The same windows on any number of threads.
  EXPECT_EQ(Small_handles(both, 1.0, 2).windows(), found.windows());
  // A block as large as the large torus finds its hole too.
  EXPECT_FALSE(Small_handles(large, 7.0).empty());
}
