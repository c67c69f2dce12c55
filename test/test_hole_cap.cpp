// The winding number against brute force and its own derivative, and the hole
// cap it gives the MLS function: open ends closed near their rim, outliers'
// phantom shells gone, outside pockets inside the solid filled, closed
// samples unchanged.
#include <mlsurf/internal/threads.h>
#include <mlsurf/internal/winding_number.h>

#include <mlsurf/io.h>
#include <mlsurf/metrics.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>
#include <mlsurf/virtual_scan.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace mlsurf;

namespace {

// w(x) as the plain sum over every point (areas from the same 8th neighbour).
double brute_force_winding(const Point_cloud& cloud, const Point& x) {
  const Point_index index(cloud.points, Point_index::Search::brute_force);
  double w = 0;
  std::vector<std::size_t> nn;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    index.k_nearest(cloud.points[i], 9, nn);
    const double area = M_PI * CGAL::squared_distance(cloud.points[i], cloud.points[nn.back()]) / 8;
    const Vector r = cloud.points[i] - x;
    const double rho = r.squared_length() + area / M_PI;
    w += area * (r * cloud.normals[i]) / (4 * M_PI * rho * std::sqrt(rho));
  }
  return w;
}

// The sides of a box 0.2 × 0.2 × 3 along z, its two ends left unsampled: an
// open tube, its opening narrower than the band around the points.
Point_cloud open_tube(std::size_t count) {
  const auto box = make_box(0.1, 0.1, 1.5);
  const Point_cloud all = sample_shape(*box, {count, 7});
  Point_cloud tube;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (std::abs(all.normals[i].z()) < 0.5) {
      tube.points.push_back(all.points[i]);
      tube.normals.push_back(all.normals[i]);
    }
  return tube;
}

// A unit sphere with a small disc of points inside it, normals along +x:
// the fragment of an inner shell, as where hound.off's shells overlap. On
// the disc's +x side the fit says outside as far as the disc's sites reach.
Point_cloud sphere_with_inner_disc() {
  Point_cloud cloud = sample_shape(*make_sphere(), {4000, 3});
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i < 400; ++i) {
    const double r = 0.1 * std::sqrt(unit(random)), angle = 2 * M_PI * unit(random);
    cloud.points.emplace_back(0, r * std::cos(angle), r * std::sin(angle));
    cloud.normals.emplace_back(1, 0, 0);
  }
  return cloud;
}

Mls_options cap_without_fill() {
  Mls_options o;
  o.fill_pockets = false;
  return o;
}

Mls_options no_cap() {
  Mls_options o;
  o.cap_holes = false;
  return o;
}

// ∇f(x) against central differences of f, step 1e-6.
void expect_gradient_near_central_differences(const Mls_implicit_function_3& f, const Point& x) {
  Vector g;
  f.value_and_gradient(x, &g);
  const double e = 1e-6;
  for (int a = 0; a < 3; ++a) {
    const Vector step(a == 0 ? e : 0, a == 1 ? e : 0, a == 2 ? e : 0);
    EXPECT_NEAR(g[a], (f(x + step) - f(x - step)) / (2 * e), 0.02 + 0.02 * std::abs(g[a])) << x << " axis " << a;
  }
}

// The vertices with |z| below `z`, sorted.
std::vector<Point> vertices_below(const Triangle_mesh& mesh, double z) {
  std::vector<Point> out;
  for (const Point& p : mesh.vertices)
    if (std::abs(p.z()) < z) out.push_back(p);
  std::sort(out.begin(), out.end());
  return out;
}

// 20000 samples of the unit sphere, those above z = `top` left out.
Point_cloud sphere_open_above(double top) {
  const Point_cloud all = sample_shape(*make_sphere(), {20000, 11});
  Point_cloud open;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all.points[i].z() <= top) open.points.push_back(all.points[i]), open.normals.push_back(all.normals[i]);
  return open;
}

double max_abs_z(const Triangle_mesh& mesh) {
  double z = 0;
  for (const Point& p : mesh.vertices) z = std::max(z, std::abs(p.z()));
  return z;
}

internal::Winding_number winding_number(const Point_cloud& cloud) {
  const Point_index index(cloud.points);
  return internal::Winding_number(cloud.points, cloud.normals,
                                  kth_neighbour_distances(index, internal::Winding_number::area_neighbours));
}

}  // namespace

TEST(WindingNumber, InsideOneOutsideZeroAndNearBruteForce) {
  const auto sphere = make_sphere();
  const Point_cloud cloud = sample_shape(*sphere, {4000, 3});
  const internal::Winding_number w = winding_number(cloud);
  EXPECT_NEAR(w(Point(0, 0, 0)), 1.0, 0.25);
  EXPECT_NEAR(w(Point(0.3, -0.2, 0.4)), 1.0, 0.25);
  EXPECT_NEAR(w(Point(2, 1, 0)), 0.0, 0.02);
  EXPECT_NEAR(w(Point(0, 0, -1.3)), 0.0, 0.05);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  for (int q = 0; q < 40; ++q) {
    const Point x(u(rng), u(rng), u(rng));
    EXPECT_NEAR(w(x), brute_force_winding(cloud, x), 0.08) << x;
  }
}

// The tree is built in parallel subtrees into a layout fixed by the counts,
// so w(x) is the same bits whatever the team.
TEST(WindingNumber, ABatchHasTheBitsOfSingleQueries) {
  // The cap sums a cluster's winding numbers in one traversal; a node's
  // value must not depend on its cluster, or on its lane in it.
  const Point_cloud cloud = sample_shape(*make_torus(), {3000, 4});
  const internal::Winding_number w = winding_number(cloud);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<Point> xs;
  for (int q = 0; q < 37; ++q) xs.emplace_back(u(rng), u(rng), 0.3 * u(rng));
  std::vector<double> batch(xs.size());
  std::vector<Vector> gradients(xs.size());
  w.evaluate(xs.data(), xs.size(), batch.data(), gradients.data());
  for (std::size_t q = 0; q < xs.size(); ++q) {
    Vector g;
    EXPECT_EQ(batch[q], w(xs[q], &g)) << xs[q];
    EXPECT_EQ(gradients[q], g) << xs[q];
    std::vector<double> rest(xs.size() - q);  // the same query in another lane
    w.evaluate(xs.data() + q, rest.size(), rest.data(), nullptr);
    EXPECT_EQ(rest[0], batch[q]) << xs[q];
  }
}

TEST(WindingNumber, SameBitsAtAnyThreadCount) {
  const auto torus = make_torus();
  const Point_cloud cloud = sample_shape(*torus, {20000, 7});
  std::vector<Point> probes;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.8, 1.8);
  for (int q = 0; q < 200; ++q) probes.emplace_back(u(rng), u(rng), u(rng) / 3);
  std::vector<double> first;
  for (int threads : {1, 2, 3, 7}) {
    const Scoped_team_size team(threads);
    const internal::Winding_number w = winding_number(cloud);
    std::vector<double> values;
    for (const Point& x : probes) values.push_back(w(x));
    if (first.empty()) first = values;
    for (std::size_t q = 0; q < probes.size(); ++q) ASSERT_EQ(values[q], first[q]) << threads << " threads, " << probes[q];
  }
}

TEST(WindingNumber, GradientMatchesCentralDifferences) {
  const auto torus = make_torus();
  const Point_cloud cloud = sample_shape(*torus, {3000, 4});
  const internal::Winding_number w = winding_number(cloud);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1.8, 1.8);
  for (int q = 0; q < 40; ++q) {
    const Point x(u(rng), u(rng), u(rng) / 3);
    Vector g;
    w(x, &g);
    const double e = 1e-6;
    for (int a = 0; a < 3; ++a) {
      const Vector step(a == 0 ? e : 0, a == 1 ? e : 0, a == 2 ? e : 0);
      // The traversal is fixed per point, so tiny steps can switch a node
      // between its expansion and its points: a loose tolerance.
      EXPECT_NEAR(g[a], (w(x + step) - w(x - step)) / (2 * e), 1e-3 + 0.02 * std::abs(g[a])) << x << " axis " << a;
    }
  }
}

TEST(HoleCap, ClosesAnOpenTubeNearItsEnds) {
  // Without the cap the fit carries the tube's walls on past its open ends by
  // about a support radius; with it each end closes where w falls to ¼,
  // about 0.58 half-widths beyond the rim (on the axis of a round tube of
  // radius R, w = ½(1 − z/√(z² + R²))).
  // Two small balls beyond the ends keep them inside the data's box, which
  // the grid would otherwise cut a spacing or so past the rims (make_grid's
  // reach); they come out as small components and are removed.
  Point_cloud tube = open_tube(6000);
  for (double end : {-2.0, 2.0}) {
    const auto ball = make_sphere(0.05);
    const Point_cloud samples = sample_shape(*ball, {200, 9});
    for (std::size_t i = 0; i < samples.size(); ++i) {
      tube.points.push_back(samples.points[i] + Vector(0.6, 0, end));
      tube.normals.push_back(samples.normals[i]);
    }
  }
  Reconstruction_options capped, open;
  capped.mls.radius = open.mls.radius = {Relative_length::Unit::spacing, 10};  // a band wider than the opening
  open.mls.cap_holes = false;
  capped.keep_grid = true;
  const Reconstruction with = reconstruct_surface(tube, capped), without = reconstruct_surface(tube, open);
  const double cell = with.values->grid().cell_size[2];
  EXPECT_TRUE(with.report.topology.watertight()) << with.report.topology.summary();
  EXPECT_EQ(with.report.topology.components, 1u) << with.report.topology.summary();
  EXPECT_EQ(with.report.topology.genus(), 0) << with.report.topology.summary();
  EXPECT_GT(max_abs_z(without.mesh), 1.5 + 0.8 * without.report.support);
  EXPECT_LT(max_abs_z(with.mesh), 1.5 + 0.6 * 0.1 + 2 * cell);
  // Away from the ends the walls are the fit's: g = f wherever f ≥ d − δ,
  // which leaves out only nodes the fit puts deep inside next to a gap in
  // the sample, and there the cap pulls the surface towards the data.
  const auto box = make_box(0.1, 0.1, 1.5);
  auto error = [&](const Triangle_mesh& mesh, double& worst) {
    double sum = 0;
    worst = 0;
    const std::vector<Point> walls = vertices_below(mesh, 1.3);
    for (const Point& p : walls) {
      sum += std::abs(box->signed_distance(p));
      worst = std::max(worst, std::abs(box->signed_distance(p)));
    }
    return sum / double(walls.size());
  };
  double worst_with = 0, worst_without = 0;
  EXPECT_LE(error(with.mesh, worst_with), error(without.mesh, worst_without));
  EXPECT_LE(worst_with, worst_without);
  const std::vector<Point> a = vertices_below(with.mesh, 1.3), b = vertices_below(without.mesh, 1.3);
  std::vector<Point> moved;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(moved));
  EXPECT_LT(moved.size(), a.size() / 1000);
}

TEST(HoleCap, ClosesHolesWiderThanTheBand) {
  // A unit sphere with its cap z > 0.8 unsampled: an opening of radius 0.6,
  // four supports wide. Before the hole front (build_narrow_band()) the
  // outside reached in through it, and the mesh was a shell one band thick
  // (volume 1.83 of the ball's 4.19, its inner wall 0.084 inside the
  // sphere); now the hole closes and the solid is the ball's, its cap
  // where the rim's tangent planes meet, cut flat by the grid's box just
  // above the rim (the opening is at the data's edge; see
  // AnOpeningAtTheDataEdgeClosesFlatThere).
  const Point_cloud open = sphere_open_above(0.8);
  const Reconstruction r = reconstruct_surface(open, {});
  ASSERT_GT(0.6, 2 * r.report.support);
  EXPECT_GT(r.report.hole_front_bricks, 0u);
  EXPECT_TRUE(r.report.topology.watertight()) << r.report.topology.summary();
  EXPECT_EQ(r.report.topology.components, 1u) << r.report.topology.summary();
  EXPECT_EQ(r.report.topology.genus(), 0) << r.report.topology.summary();
  const double ball = 4 * M_PI / 3;
  EXPECT_GT(test::signed_volume(r.mesh), 0.95 * ball);
  EXPECT_LT(test::signed_volume(r.mesh), 1.05 * ball);
  for (const Point& p : r.mesh.vertices) {
    const double radial = std::sqrt((p - CGAL::ORIGIN).squared_length());
    if (p.z() < 0.7) ASSERT_LT(std::abs(radial - 1), 0.02) << p;  // where sampled: the sphere
    ASSERT_LT(p.z(), 1.3) << p;
  }
}

TEST(HoleCap, AnOpeningAtTheDataEdgeClosesFlatThere) {
  // The same sphere open above z = 0.8, as a scan's open base: the grid's
  // box ends a spacing and a cell or two past the data (make_grid's reach),
  // so the closure is cut flat just above the rim. Without the crop it
  // bulged up to z = 0.89 (F@1% on cat.off, open at its base: 0.774 ->
  // 0.789).
  const Point_cloud open = sphere_open_above(0.8);
  Reconstruction_options keep_grid;
  keep_grid.keep_grid = true;
  const Reconstruction r = reconstruct_surface(open, keep_grid);
  ASSERT_TRUE(r.report.topology.watertight()) << r.report.topology.summary();
  const double cell = r.values->grid().cell_size[2];
  double top = -1;
  for (const Point& p : r.mesh.vertices) top = std::max(top, p.z());
  EXPECT_GT(top, 0.8);
  EXPECT_LT(top, 0.8 + r.report.mean_spacing + 2 * cell);
  // Flat: every vertex above the rim and a cell inside the sphere lies on
  // the cut, within half a cell of its top (the mirrored nodes' values).
  std::size_t on_cut = 0;
  for (const Point& p : r.mesh.vertices)
    if (p.z() > 0.8 && (p - CGAL::ORIGIN).squared_length() < (1 - cell) * (1 - cell)) {
      ++on_cut;
      ASSERT_GT(p.z(), top - 0.5 * cell) << p;
    }
  EXPECT_GT(on_cut, 100u);
}

TEST(HoleCap, OutliersGrowNoPhantomShells) {
  // Outliers with random normals: without the cap their fits extrapolate
  // into sheets that join the sphere into one shell of genus 18; with it the
  // sphere comes out alone, and each outlier at most as a blob of its own.
  const auto sphere = make_sphere();
  const Point_cloud cloud = test::noisy_sphere_with_outliers();
  Reconstruction_options o;
  o.min_component = 0.99;  // the largest component only
  o.remove_outliers = false;  // the cap alone must hold
  const Reconstruction r = reconstruct_surface(cloud, o);
  EXPECT_EQ(r.report.topology.genus(), 0) << r.report.topology.summary();
  double worst = 0;
  for (const Point& p : r.mesh.vertices) worst = std::max(worst, std::abs(sphere->signed_distance(p)));
  EXPECT_LT(worst, 0.05);
}

TEST(HoleCap, LeavesClosedSamplesAlone) {
  const auto torus = make_torus();
  const Point_cloud cloud = sample_shape(*torus, {8000, 9});
  Reconstruction_options open;
  open.mls.cap_holes = false;
  const Reconstruction with = reconstruct_surface(cloud, {}), without = reconstruct_surface(cloud, open);
  ASSERT_EQ(with.mesh.vertices.size(), without.mesh.vertices.size());
  for (std::size_t i = 0; i < with.mesh.vertices.size(); ++i) ASSERT_EQ(with.mesh.vertices[i], without.mesh.vertices[i]);
}

TEST(HoleCap, GradientMatchesCentralDifferencesWhereItCaps) {
  // Beyond the tube's open end, where g is the cap rather than the fit.
  const Point_cloud tube = open_tube(12000);
  const Mls_implicit_function_3 f(tube);
  Mls_options open;
  open.cap_holes = false;
  const Mls_implicit_function_3 fit(tube, open);
  int capped = 0;
  for (double z = 1.52; z < 1.8; z += 0.02) {
    const Point x(0.02, -0.01, z);  // near the axis, away from the walls' extension (f = 0)
    if (f(x) == fit(x)) continue;
    ++capped;
    EXPECT_GT(f(x), fit(x));
    expect_gradient_near_central_differences(f, x);
  }
  EXPECT_GT(capped, 3);
}

TEST(HoleCap, NegativeGivesTheSignsOfTheFunction) {
  // negative() settles points beyond the support by the winding number
  // alone where it can; its answers must be f's signs anyway: random points
  // around and far beyond an open tube, where the cap, the fill and the far
  // field all decide somewhere.
  const Point_cloud tube = open_tube(6000);
  const Mls_implicit_function_3 f(tube);
  std::mt19937 random(12);
  std::uniform_real_distribution<double> across(-0.6, 0.6), along(-2.5, 2.5);
  std::vector<Point> xs;
  for (int i = 0; i < 4000; ++i) xs.emplace_back(across(random), across(random), along(random));
  std::vector<char> inside;
  f.negative(xs, inside);
  ASSERT_EQ(inside.size(), xs.size());
  std::size_t negatives = 0, beyond = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    ASSERT_EQ(bool(inside[i]), f(xs[i]) < 0) << xs[i];
    negatives += inside[i] != 0;
    beyond += f.beyond_support(xs[i]);
  }
  EXPECT_GT(negatives, 30u);  // the tube holds 1.7% of the box
  EXPECT_GT(beyond, 1000u);
}

TEST(HoleCap, FillsOutsidePocketsInsideTheSolid) {
  // On the disc's axis, inside the sphere and farther than the margin δ from
  // the disc, the plain fit is positive (a pocket of outside in the solid);
  // the winding number there is about 1 (the sphere's, less the small disc's
  // solid angle), so the capped function is negative.
  const Point_cloud cloud = sphere_with_inner_disc();
  const Mls_implicit_function_3 f(cloud), fit(cloud, no_cap());
  const double margin = f.hole_margin();
  ASSERT_GT(margin, 0);
  int pocket = 0;
  for (double x = 1.5 * margin; x < 0.5; x += 0.02) {
    const Point p(x, 0.01, -0.01);
    pocket += fit(p) > 0;
    EXPECT_LT(f(p), 0) << p;
  }
  EXPECT_GT(pocket, 3);  // the fit did grow the pocket
  const Mls_implicit_function_3 cap_only(cloud, cap_without_fill());  // the hole cap alone leaves it
  EXPECT_EQ(cap_only(Point(0.3, 0.01, -0.01)), fit(Point(0.3, 0.01, -0.01)));
  // Near the data nothing changes: the disc's own zero set stays.
  for (double x = -0.3 * margin; x <= 0.3 * margin; x += 0.1 * margin) {
    const Point p(x, 0.02, 0.01);
    EXPECT_EQ(f(p), fit(p)) << p;
  }
}

TEST(HoleCap, GradientMatchesCentralDifferencesWhereItFills) {
  const Point_cloud cloud = sphere_with_inner_disc();
  const Mls_implicit_function_3 f(cloud), fit(cloud, no_cap());
  int filled = 0;
  for (double x = 0.15; x < 0.5; x += 0.03) {
    const Point p(x, 0.013, -0.007);
    if (f(p) == fit(p)) continue;
    ++filled;
    EXPECT_LT(f(p), fit(p));
    expect_gradient_near_central_differences(f, p);
  }
  EXPECT_GT(filled, 3);
}

TEST(HoleCap, AScansUnseenConcaveRegionsAreFilledNotDented) {
  // Five views of the bunny leave the underside and the hollow behind the
  // hind leg unseen. There the far field's tangent planes from the rims meet
  // inside the solid and carve a dent 0.6% of the diagonal deep, where w is
  // 0.6 to 0.75; the pocket fill's far level (w > 0.6 beyond 1½ supports)
  // fills it. With the fill at w > ¾ everywhere the mesh's precision at 1%
  // of the size was 0.9910.
  MLSURF_REQUIRE_DATA(path, "meshes/bunny.off");
  const Triangle_mesh bunny = read_mesh(path);
  Scan_options scan;
  scan.views = 5;
  const Reconstruction r = reconstruct_surface(scan_mesh(bunny, scan).cloud, {});
  ASSERT_TRUE(r.report.topology.watertight()) << r.report.topology.summary();
  EXPECT_EQ(r.report.topology.genus(), 0) << r.report.topology.summary();
  Metric_options metrics;
  metrics.samples = 50000;
  const F_score f = compare_meshes(r.mesh, bunny, metrics).f_score_at(0.01);
  EXPECT_GT(f.precision, 0.9935);
  EXPECT_GT(f.recall, 0.995);
}
