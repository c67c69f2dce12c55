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
  // A torus 6 across with a tube 2 thick, and one 0.4 across, far apart;
  // windows of 1 (blocks of 0.5) hold all of the small one and cut the
  // large one's tube nowhere whole.
  const Triangle_mesh large = torus_mesh(48, 16, 2, 1), small = torus_mesh(24, 12, 0.15, 0.05, Vector(10, 0, 0));
  const Small_handles none(large, 0.5);
  EXPECT_TRUE(none.empty()) << none.windows().size() << " windows: the large torus's hole is no small handle";
  const Small_handles found(joined(large, small), 0.5, 1);
  ASSERT_FALSE(found.empty());
  for (const Point& corner : found.windows()) {  // each window holds some of the small torus, none of the large
    EXPECT_GT(corner.x() + 1.0, 10 - 0.2) << corner;
    EXPECT_LT(corner.x(), 10 + 0.2) << corner;
    EXPECT_LT(std::abs(corner.y() + 0.5), 0.7) << corner;
    EXPECT_LT(std::abs(corner.z() + 0.5), 0.55) << corner;
  }
  // The same windows on any number of threads.
  const Small_handles twice(joined(large, small), 0.5, 2);
  ASSERT_EQ(twice.windows().size(), found.windows().size());
  for (std::size_t w = 0; w < found.windows().size(); ++w) EXPECT_EQ(twice.windows()[w], found.windows()[w]);
  // Windows of 3 hold a piece of the large torus's tube whole, a tube
  // whose two ends meet outside the window: a handle, though no window
  // holds one of its own.
  EXPECT_FALSE(Small_handles(large, 1.5).empty());
  // A window as large as the large torus finds its hole too.
  EXPECT_FALSE(Small_handles(large, 7.0).empty());
  // A coordinate that is not a number leaves nothing to cut into blocks.
  Triangle_mesh broken = small;
  broken.vertices[3] = Point(std::nan(""), 0, 0);
  EXPECT_TRUE(Small_handles(broken, 0.5).empty());
}

TEST(SmallHandles, ClosedMeshGenusFromTheEulerCharacteristic) {
  const Triangle_mesh torus = torus_mesh(24, 12, 2, 1);
  EXPECT_EQ(internal::closed_mesh_genus(torus), 1);
  EXPECT_EQ(internal::closed_mesh_genus(joined(torus, torus_mesh(24, 12, 0.15, 0.05, Vector(10, 0, 0)))), 2)
      << "two tori, two components";
  Triangle_mesh tetrahedron;
  tetrahedron.vertices = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0, 0, 1), Point(5, 5, 5)};
  tetrahedron.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};  // the last vertex unused
  EXPECT_EQ(internal::closed_mesh_genus(tetrahedron), 0);
  EXPECT_EQ(internal::closed_mesh_genus(joined(torus, tetrahedron)), 1);
}
