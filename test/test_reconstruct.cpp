// The whole pipeline: analytic shapes, the assignment files, determinism, bad input.
#include <mlsurf/error.h>
#include <mlsurf/internal/sorted_points.h>
#include <mlsurf/io.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace mlsurf;

namespace {

// Mean and max |sdf| over the mesh vertices.
std::pair<double, double> vertex_error(const Triangle_mesh& mesh, const Analytic_shape& shape) {
  double sum = 0, worst = 0;
  for (const Point& p : mesh.vertices) {
    const double d = std::abs(shape.signed_distance(p));
    sum += d, worst = std::max(worst, d);
  }
  return {sum / double(mesh.vertices.size()), worst};
}

TEST(Reconstruct, AnalyticShapesCloseAndAccurate) {
  for (const auto& shape : {make_sphere(), make_torus()}) {
    const Point_cloud cloud = sample_shape(*shape, {20000, 31});
    const Reconstruction r = reconstruct_surface(cloud);
    const Mesh_topology& t = r.report.topology;
    EXPECT_TRUE(t.watertight()) << shape->name() << ": " << t.summary();
    EXPECT_EQ(t.components, 1u) << shape->name();
    EXPECT_EQ(t.genus(), shape->genus()) << shape->name();
    const auto [mean, worst] = vertex_error(r.mesh, *shape);
    // In units of the mean sample spacing (0.012 for the sphere).
    EXPECT_LT(mean, 0.2 * r.report.mean_spacing) << shape->name();
    EXPECT_LT(worst, 0.6 * r.report.mean_spacing) << shape->name();
    ASSERT_EQ(r.mesh.normals.size(), r.mesh.vertices.size());
    for (std::size_t i = 0; i < r.mesh.vertices.size(); i += 97) {  // normals point outward
      const Point& p = r.mesh.vertices[i];
      const double e = 1e-4;
      const double outward = shape->signed_distance(p + e * r.mesh.normals[i]) - shape->signed_distance(p);
      EXPECT_GT(outward, 0);
    }
  }
}

// Angle (degrees) between the mesh normals and the exact shape's gradient.
std::pair<double, double> normal_error(const Triangle_mesh& mesh, const Analytic_shape& shape) {
  double sum = 0, worst = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Point& p = mesh.vertices[i];
    const double e = 1e-6;
    const Vector g(shape.signed_distance(p + Vector(e, 0, 0)) - shape.signed_distance(p - Vector(e, 0, 0)),
                     shape.signed_distance(p + Vector(0, e, 0)) - shape.signed_distance(p - Vector(0, e, 0)),
                     shape.signed_distance(p + Vector(0, 0, e)) - shape.signed_distance(p - Vector(0, 0, e)));
    const double c = std::clamp(g * mesh.normals[i] / std::sqrt(g.squared_length()), -1.0, 1.0);
    const double angle = std::acos(c) * 180 / M_PI;
    sum += angle, worst = std::max(worst, angle);
  }
  return {sum / double(mesh.vertices.size()), worst};
}

}  // namespace

TEST(Reconstruct, GridNormalsAreCloseToTheExactGradient) {
  for (const auto& shape : {make_sphere(), make_torus()}) {
    const Point_cloud cloud = sample_shape(*shape, {8000, 35});
    Reconstruction_options o;
    o.grid.resolution = {64, 0, 0};
    const Reconstruction grid = reconstruct_surface(cloud, o);
    o.exact_normals = true;
    const Reconstruction exact = reconstruct_surface(cloud, o);
    ASSERT_EQ(grid.mesh.vertices.size(), exact.mesh.vertices.size());
    const auto [grid_mean, grid_max] = normal_error(grid.mesh, *shape);
    const auto [exact_mean, exact_max] = normal_error(exact.mesh, *shape);
    std::printf("%s normals: grid mean %.3f max %.3f, exact mean %.3f max %.3f degrees\n", shape->name().c_str(),
                grid_mean, grid_max, exact_mean, exact_max);
    // Both are far below a degree on average; the worst vertices are where
    // the MLS surface itself wobbles, and the grid's differences smooth that.
    EXPECT_LT(grid_mean, 0.5) << shape->name();
    EXPECT_LT(exact_mean, 0.5) << shape->name();
    EXPECT_LT(grid_mean, 2 * exact_mean + 0.05) << shape->name();
    EXPECT_LT(grid_max, 10.0) << shape->name();
  }
}

TEST(Reconstruct, SameMeshWithOneAndTwoThreads) {
  // A torus, and a sphere open above z = 0.7, whose hole, wider than the
  // band, the hole front closes (its walk asks f's sign in parallel).
  const Point_cloud torus = sample_shape(*make_torus(), {10000, 32});
  const Point_cloud sphere = sample_shape(*make_sphere(), {10000, 33});
  Point_cloud open_sphere;
  for (std::size_t i = 0; i < sphere.size(); ++i)
    if (sphere.points[i].z() <= 0.7)
      open_sphere.points.push_back(sphere.points[i]), open_sphere.normals.push_back(sphere.normals[i]);
  for (const Point_cloud* cloud : {&torus, static_cast<const Point_cloud*>(&open_sphere)}) {
    Reconstruction_options one, two;
    one.threads = 1;
    two.threads = 2;
    const Reconstruction a = reconstruct_surface(*cloud, one), b = reconstruct_surface(*cloud, two);
    if (cloud == &open_sphere) EXPECT_GT(a.report.hole_front_bricks, 0u);
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
    ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
    for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i) EXPECT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
  }
}

TEST(Reconstruct, ConcurrentCallsFromSeveralThreadsGiveTheSerialMesh) {
  // A library user's threads each reconstruct at once, each with a team of
  // two: nothing is shared between calls, so each gets the mesh of a call
  // made alone (scripts/tsan runs this under ThreadSanitizer).
  const Point_cloud torus = sample_shape(*make_torus(), {5000, 34});
  Reconstruction_options options;
  options.threads = 2;
  const Reconstruction alone = reconstruct_surface(torus, options);
  std::vector<Triangle_mesh> meshes(3);
  std::vector<std::thread> callers;
  for (Triangle_mesh& mesh : meshes)
    callers.emplace_back([&torus, &options, &mesh] { mesh = reconstruct_surface(torus, options).mesh; });
  for (std::thread& caller : callers) caller.join();
  for (const Triangle_mesh& mesh : meshes) {
    EXPECT_EQ(mesh.triangles, alone.mesh.triangles);
    EXPECT_EQ(mesh.vertices, alone.mesh.vertices);
  }
}

#ifdef _OPENMP
// `threads` limits every stage, also the function's construction, whose
// parallel regions take the default team: the progress callback, called in
// each stage on the caller's thread, sees that team; the caller's own
// setting is back afterwards.
TEST(Reconstruct, ThreadsOptionLimitsEveryStageAndIsRestored) {
  const Point_cloud cloud = sample_shape(*make_torus(), {3000, 33});
  omp_set_num_threads(2);
  Reconstruction_options options;
  options.threads = 1;
  std::vector<int> teams;
  options.progress = [&](const std::string&, double) {
    teams.push_back(omp_get_max_threads());
    return true;
  };
  reconstruct_surface(cloud, options);
  ASSERT_FALSE(teams.empty());
  for (std::size_t q = 0; q + 1 < teams.size(); ++q) EXPECT_EQ(teams[q], 1) << "call " << q;  // the last: "done"
  EXPECT_EQ(omp_get_max_threads(), 2);
}
#endif

TEST(Reconstruct, DenseReferenceModeAgreesWithTheBand) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {5000, 33});
  Reconstruction_options dense;
  dense.dense = true;
  const Reconstruction band = reconstruct_surface(cloud), full = reconstruct_surface(cloud, dense);
  EXPECT_LT(band.report.band_nodes, full.report.band_nodes);
  EXPECT_EQ(band.mesh.triangles, full.mesh.triangles);
}

TEST(Reconstruct, InterpolatingProvenNodesKeepsTheMesh) {
  // Nodes whose sign every second node proves are interpolated; the mesh must
  // be the one of exact evaluation (same triangles, vertices within 1e-6).
  const Point_cloud cloud = sample_shape(*make_torus(), {10000, 36});
  Reconstruction_options exact;
  exact.lipschitz = 0;
  exact.grid.resolution = {160, 0, 0};
  Reconstruction_options fast = exact;
  fast.lipschitz = 2;
  const Reconstruction a = reconstruct_surface(cloud, exact), b = reconstruct_surface(cloud, fast);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i)
    EXPECT_LT(std::sqrt(CGAL::squared_distance(a.mesh.vertices[i], b.mesh.vertices[i])), 1e-6);
}

TEST(Reconstruct, ProjectionAndOptionsVariants) {
  const auto shape = make_sphere();
  const Point_cloud cloud = sample_shape(*shape, {10000, 34});
  Reconstruction_options o;
  o.project = true;
  o.mls.degree = 2;
  o.mls.method = Mls_options::Method::normal;
  o.grid.alignment = Grid_options::Alignment::pca;
  o.grid.resolution = {40, 0, 0};
  o.keep_function = true;
  const Reconstruction r = reconstruct_surface(cloud, o);
  EXPECT_TRUE(r.report.topology.watertight());
  for (const Point& p : r.mesh.vertices) ASSERT_LT(std::abs((*r.function)(p)), 1e-3 * r.report.mean_spacing) << p;
  EXPECT_LT(vertex_error(r.mesh, *shape).second, 0.1 * r.report.mean_spacing);
}

TEST(Reconstruct, ProgressCanCancel) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {5000, 35});
  Reconstruction_options o;
  int calls = 0;
  o.progress = [&](const std::string&, double) { return ++calls < 3; };
  EXPECT_THROW(reconstruct_surface(cloud, o), Cancelled);
}

TEST(Reconstruct, RefusesCloudsWithoutASurface) {
  auto expect_error = [](const Point_cloud& c, const std::string& needle) {
    try {
      reconstruct_surface(c);
      ADD_FAILURE() << "expected an error mentioning " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Point_cloud plane, line, same, few;
  for (int i = 0; i < 400; ++i) {
    plane.points.emplace_back(i % 20, i / 20, 0), plane.normals.emplace_back(0, 0, 1);
    line.points.emplace_back(i, 2 * i, 3 * i), line.normals.emplace_back(0, 0, 1);
    same.points.emplace_back(1, 1, 1), same.normals.emplace_back(0, 0, 1);
  }
  few = sample_shape(*make_sphere(), {3, 1});
  expect_error(plane, "plane");
  expect_error(line, "line");
  expect_error(same, "distinct");
  expect_error(few, "distinct");
  Point_cloud no_normals = sample_shape(*make_sphere(), {500, 1});
  no_normals.normals.clear();
  expect_error(no_normals, "no normals");
  Point_cloud zero = sample_shape(*make_sphere(), {500, 1});
  zero.normals[3] = Vector(0, 0, 0);
  zero.invalid_normals = 1;
  expect_error(zero, "1 of 500 points");
  Reconstruction_options bad;
  bad.min_component = 2;
  EXPECT_THROW(reconstruct_surface(sample_shape(*make_sphere(), {500, 1}), bad), Error);
  for (const std::vector<double>& factors : {std::vector<double>{0.8}, std::vector<double>{1.5, 1.2}}) {
    Reconstruction_options narrower;
    narrower.wider_radii = factors;
    EXPECT_THROW(narrower.validate(), Error) << factors.front();
  }
  // Cells larger than the shape: no grid edge meets the surface, and an
  // empty mesh would pass for a result.
  Reconstruction_options coarse;
  coarse.grid.cell_size = 10;
  try {
    reconstruct_surface(sample_shape(*make_sphere(), {500, 1}), coarse);
    ADD_FAILURE() << "expected an error for a grid that misses the surface";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("too coarse"), std::string::npos) << e.what();
  }
}

TEST(Reconstruct, RepeatedPointsAreMergedFirst) {
  // Each point ten times over: the mean nearest-neighbour distance fell to a
  // tenth, the radius with it, and no surface came out. Merged, the mesh is
  // the single copy's, bit for bit.
  const Point_cloud once = sample_shape(*make_torus(), {2000, 3});
  Point_cloud repeated;
  for (int copy = 0; copy < 10; ++copy)
    for (std::size_t i = 0; i < once.size(); ++i)
      repeated.points.push_back(once.points[i]), repeated.normals.push_back(once.normals[i]);
  const Reconstruction r = reconstruct_surface(repeated);
  EXPECT_EQ(r.report.merged_duplicates, 9 * once.size());
  EXPECT_EQ(r.report.points, once.size());
  EXPECT_EQ(r.mesh.vertices, reconstruct_surface(once).mesh.vertices);
  EXPECT_NE(r.report.to_json().find("\"merged_duplicates\": 18000"), std::string::npos);
}

TEST(Reconstruct, InconsistentNormalsAreMeasured) {
  // Half the normals flipped at random: an inside-out mesh in places, which
  // the report must show; consistent normals, thin parts included, must not.
  Point_cloud flipped = sample_shape(*make_torus(), {5000, 23});
  std::mt19937 rng(5);
  for (Vector& n : flipped.normals)
    if (rng() % 2) n = -n;
  const double bad = reconstruct_surface(flipped).report.normal_disagreement;
  EXPECT_GT(bad, 0.3);
  EXPECT_LT(bad, 0.7);
  EXPECT_LT(reconstruct_surface(sample_shape(*make_torus(), {5000, 23})).report.normal_disagreement, 0.01);
  MLSURF_REQUIRE_DATA(path, "assignment/hound.off");  // ears and paws: thin parts with opposite sides close
  EXPECT_LT(reconstruct_surface(read_points(path)).report.normal_disagreement,
            Reconstruction_report::inconsistent_normals / 2);
}

TEST(Reconstruct, TheMeshFollowsTheScale) {
  // From 1e-30 to 1e30 the mesh is the unit-scale one scaled: the same
  // topology and triangles, the vertices within 1e-9 of the extent. Beyond
  // the extents mlsurf takes, a clear error instead of inf or denormals.
  const Point_cloud unit = sample_shape(*make_torus(), {5000, 17});
  const Reconstruction reference = reconstruct_surface(unit);
  const double extent = 2 * 1.25;  // the torus's
  for (double scale : {1e-30, 1e-12, 1e12, 1e30}) {
    Point_cloud scaled = unit;
    for (Point& p : scaled.points) p = Point(p.x() * scale, p.y() * scale, p.z() * scale);
    const Reconstruction r = reconstruct_surface(scaled);
    ASSERT_EQ(r.mesh.triangles, reference.mesh.triangles) << "scale " << scale;
    EXPECT_EQ(r.report.topology.genus(), 1);
    double worst = 0;
    for (std::size_t i = 0; i < r.mesh.vertices.size(); ++i) {
      const Point& v = r.mesh.vertices[i];
      const Point back(v.x() / scale, v.y() / scale, v.z() / scale);
      worst = std::max(worst, std::sqrt(CGAL::squared_distance(back, reference.mesh.vertices[i])));
    }
    EXPECT_LT(worst, 1e-9 * extent) << "scale " << scale;
  }
  for (double scale : {1e-40, 1e40}) {
    Point_cloud scaled = unit;
    for (Point& p : scaled.points) p = Point(p.x() * scale, p.y() * scale, p.z() * scale);
    try {
      reconstruct_surface(scaled);
      ADD_FAILURE() << "scale " << scale << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("scale the points"), std::string::npos) << e.what();
    }
  }
}

TEST(Reconstruct, AssignmentFilesGiveOneClosedManifoldComponent) {
  // Default parameters, no per-file tuning. Not asserted: luigi's genus.
  // hound's mesh is six overlapping shells (body, head, jaw, eyes), with
  // tunnels where they meet at the first radius; the wider ones close them.
  const std::pair<const char*, int> files[] = {{"sphere.off", 0}, {"cat.off", 0},   {"luigi.off", -1},
                                               {"hound.off", 0},  {"horse.off", 0}, {"bunny-1000.off", 0}};
  for (const auto& [name, genus] : files) {
    MLSURF_REQUIRE_DATA(path, std::string("assignment/") + name);
    const Reconstruction r = reconstruct_surface(read_points(path));
    const Mesh_topology& t = r.report.topology;
    EXPECT_TRUE(t.watertight()) << name << ": " << t.summary();
    EXPECT_EQ(t.components, 1u) << name << ": " << t.summary();
    if (genus >= 0) EXPECT_EQ(t.genus(), genus) << name << ": " << t.summary();
  }
}

namespace {

// 40000 samples of a shape with noise of about 1.6 spacings, on which
// constraint MLS at the clean-data radius grows handles.
Point_cloud noisy_sample(const Analytic_shape& shape) {
  Sample_options noisy;
  noisy.count = 40000;
  noisy.noise = 0.005;
  return sample_shape(shape, noisy);
}

// Constraint MLS at the clean-data radius, whatever the noise.
Reconstruction_options constraint_at_clean_radius() {
  Reconstruction_options o;
  o.mls.method = Mls_options::Method::constraint;
  o.mls.noise_radius = 0;
  return o;
}

}  // namespace

TEST(Reconstruct, WiderRadiiCloseTheFitsHandlesButNotTheShapes) {
  // A wider support averages the handles of the fit away, and the run keeps it.
  const Point_cloud cloud = noisy_sample(*make_torus());
  const Reconstruction_options o = constraint_at_clean_radius();
  Reconstruction_options once = o;
  once.wider_radii.clear();
  const Reconstruction plain = reconstruct_surface(cloud, once);
  ASSERT_GT(plain.report.topology.genus(), 1) << plain.report.topology.summary();
  EXPECT_TRUE(plain.report.radius_trials.empty());
  Reconstruction_options keep = o;
  keep.keep_function = true;
  const Reconstruction widened = reconstruct_surface(cloud, keep);
  EXPECT_TRUE(widened.report.topology.watertight()) << widened.report.topology.summary();
  EXPECT_EQ(widened.report.topology.genus(), 1) << widened.report.topology.summary();
  ASSERT_GE(widened.report.radius_trials.size(), 2u);
  EXPECT_EQ(widened.report.radius_trials[0].genus, plain.report.topology.genus());
  EXPECT_DOUBLE_EQ(widened.report.radius_trials[0].radius, plain.report.radius);
  EXPECT_TRUE(widened.report.radius_trials[1].blended) << "the blend around the handles first";
  // It cannot close the torus's own handle, so whole runs at the wider radii follow.
  EXPECT_FALSE(widened.report.radius_trials.back().blended);
  EXPECT_EQ(widened.report.refit_radius, 0);
  EXPECT_GT(widened.report.radius, plain.report.radius);
  EXPECT_EQ(widened.function->radius(), widened.report.radius);
  EXPECT_GT(widened.report.handle_windows, 0u);

  // A torus whose tube is many supports thick has no small handle: its
  // hole is the shape's, and nothing is refitted.
  const Reconstruction torus = reconstruct_surface(sample_shape(*make_torus(), {20000, 7}));
  EXPECT_EQ(torus.report.topology.genus(), 1) << torus.report.topology.summary();
  ASSERT_EQ(torus.report.radius_trials.size(), 1u);
  EXPECT_EQ(torus.report.handle_windows, 0u);
  EXPECT_EQ(torus.report.radius_trials[0].radius, torus.report.radius);

  // A tunnel of the shape two spacings across survives the wider supports:
  // the first radius is kept after one trial that has as many handles.
  const Point_cloud narrow = sample_shape(*make_torus(1.0, 0.97), {20000, 3});
  const Reconstruction kept = reconstruct_surface(narrow);
  EXPECT_LT(2 * 0.03 / kept.report.mean_spacing, 3.0) << "the hole is this many spacings wide";
  EXPECT_EQ(kept.report.topology.genus(), 1) << kept.report.topology.summary();
  ASSERT_EQ(kept.report.radius_trials.size(), 2u);
  EXPECT_EQ(kept.report.radius_trials[1].genus, 1);
  EXPECT_DOUBLE_EQ(kept.report.radius, kept.report.radius_trials[0].radius);
  EXPECT_EQ(kept.report.refit_radius, 0);
}

TEST(Reconstruct, WiderRadiiRefitOnlyTheBricksAroundTheHandles) {
  // Where the blend closes every handle (a noisy sphere's), the grid is the
  // first run's, bit for bit, outside the bricks the refit lists; within
  // them it moves.
  const Point_cloud cloud = noisy_sample(*make_sphere());
  Reconstruction_options once = constraint_at_clean_radius(), widen = once;
  once.wider_radii.clear();
  once.keep_grid = widen.keep_grid = true;
  const Reconstruction plain = reconstruct_surface(cloud, once), widened = reconstruct_surface(cloud, widen);
  ASSERT_GT(widened.report.refit_radius, 0);
  ASSERT_GT(plain.report.topology.genus(), 0);
  ASSERT_EQ(widened.report.topology.genus(), 0);
  EXPECT_GT(widened.report.refit_bricks, 0u);
  EXPECT_LT(widened.report.refit_bricks, widened.report.band_bricks);
  const Grid_values &a = *plain.values, &b = *widened.values;
  ASSERT_EQ(a.brick_count(), b.brick_count());
  std::size_t same = 0, moved = 0;
  for (std::size_t s = 0; s < a.brick_count(); ++s) {
    const auto c = a.brick_coordinates(s);
    const long t = b.slot(c[0], c[1], c[2]);
    ASSERT_GE(t, 0);
    const bool equal = std::equal(a.brick_values(s), a.brick_values(s) + Grid_values::brick_nodes,
                                  b.brick_values(std::size_t(t)),
                                  [](float x, float y) { return x == y || (std::isnan(x) && std::isnan(y)); });
    (equal ? same : moved) += 1;
  }
  EXPECT_GT(moved, 0u);
  EXPECT_LE(moved, widened.report.refit_bricks);
  EXPECT_GE(same, a.brick_count() - widened.report.refit_bricks);
}

TEST(Reconstruct, ACancelledBlendLeavesTheGridAsItWas) {
  // The blend works in the grid in place: cancelled halfway, or after it,
  // the grid must be the first fit's again, bit for bit (the viewer keeps
  // it for the next run).
  const Point_cloud cloud = noisy_sample(*make_sphere());
  Reconstruction_options o = constraint_at_clean_radius();
  Reconstruction first;
  first.report = Reconstruction_report();
  first.function = fit_stage(cloud, o, first.report);
  first.values = sample_stage(cloud, *first.function, o, first.report);
  first.mesh = mesh_stage(*first.values, *first.function, o, first.report);
  ASSERT_GT(first.report.topology.genus(), 0);
  const Grid_values before = *first.values;
  for (const char* stage : {"evaluate", "mesh"}) {
    Reconstruction run = first;
    bool armed = true;
    o.progress = [&](const std::string& s, double) { return !(armed && s == stage); };
    EXPECT_THROW(widen_radius_stage(cloud, o, run), Cancelled) << stage;
    armed = false;
    ASSERT_EQ(first.values->brick_count(), before.brick_count());
    for (std::size_t b = 0; b < before.brick_count(); ++b) {
      const float* x = before.brick_values(b);
      const float* y = static_cast<const Grid_values&>(*first.values).brick_values(b);
      ASSERT_TRUE(std::equal(x, x + Grid_values::brick_nodes, y,
                             [](float p, float q) { return p == q || (std::isnan(p) && std::isnan(q)); }))
          << stage << ": brick " << b;
    }
  }
}

TEST(Reconstruct, ABlendsExactNormalsAgreeWithItsGridAsTheFirstFitsDo) {
  // --exact-normals on a blended grid takes ∇ of (1 − t)·f + t·f′ (its
  // gradient is checked against differences in test_handle_refit): unit
  // normals, as close to the grid's own differences as those of the fit
  // without the blend are to its grid's (the noisy fit's bumps part both).
  const Point_cloud cloud = noisy_sample(*make_sphere());
  auto far_share = [&](bool widen) {
    Reconstruction_options grid = constraint_at_clean_radius(), exact = grid;
    exact.exact_normals = true;
    if (!widen) grid.wider_radii.clear(), exact.wider_radii.clear();
    const Reconstruction a = reconstruct_surface(cloud, grid), b = reconstruct_surface(cloud, exact);
    EXPECT_EQ(b.report.refit_radius > 0, widen);
    EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
    std::size_t far = 0;
    for (std::size_t v = 0; v < b.mesh.vertices.size(); ++v) {
      EXPECT_NEAR(b.mesh.normals[v].squared_length(), 1.0, 1e-9);
      far += a.mesh.normals[v] * b.mesh.normals[v] < std::cos(0.2);
    }
    return double(far) / double(b.mesh.vertices.size());
  };
  EXPECT_LE(far_share(true), far_share(false));
}

TEST(Reconstruct, WiderRadiiStopAtGenusZero) {
  // A sphere's fit grows handles on noise; the first wider run that has
  // none is kept without trying a wider one, since none can have fewer.
  const Reconstruction r = reconstruct_surface(noisy_sample(*make_sphere()), constraint_at_clean_radius());
  ASSERT_EQ(r.report.radius_trials.size(), 2u);
  EXPECT_GT(r.report.radius_trials[0].genus, 0);
  EXPECT_EQ(r.report.radius_trials[1].genus, 0);
  EXPECT_EQ(r.report.topology.genus(), 0) << r.report.topology.summary();
  EXPECT_DOUBLE_EQ(r.report.refit_radius, r.report.radius_trials[1].radius);
  EXPECT_TRUE(r.report.radius_trials[1].blended);
  EXPECT_DOUBLE_EQ(r.report.radius, r.report.radius_trials[0].radius) << "the first fit, blended with the refit";
}

TEST(Reconstruct, EachStageCarriesThePeakMemoryAtItsEnd) {
  const Reconstruction r = reconstruct_surface(sample_shape(*make_torus(), {20000, 7}));
  ASSERT_FALSE(r.report.stages.empty());
  std::size_t before = 0;
  for (const Stage_time& s : r.report.stages) {
    EXPECT_GE(s.peak_bytes, before) << s.name << ": a high-water mark never falls";
    before = s.peak_bytes;
  }
  EXPECT_GT(before, 0u);
  EXPECT_LE(before, r.report.peak_memory_bytes);
  EXPECT_TRUE(std::any_of(r.report.stages.begin(), r.report.stages.end(),
                          [](const Stage_time& s) { return s.name == "topology"; }));
}

TEST(Reconstruct, WhatIsNotKeptIsFreedWithoutChangingTheMesh) {
  // Freeing f before marching cubes and the grid before the topology check
  // must not change a bit of the mesh, with or without the wider radii.
  const Point_cloud cloud = sample_shape(*make_torus(), {20000, 7});
  for (bool widen : {false, true}) {
    Reconstruction_options lean, kept;
    if (!widen) lean.wider_radii.clear(), kept.wider_radii.clear();
    kept.keep_function = kept.keep_grid = true;
    const Reconstruction a = reconstruct_surface(cloud, lean), b = reconstruct_surface(cloud, kept);
    EXPECT_FALSE(a.function);
    EXPECT_FALSE(a.values);
    ASSERT_TRUE(b.function);
    ASSERT_TRUE(b.values);
    EXPECT_EQ(b.function->radius(), b.report.radius);
    EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
    EXPECT_EQ(a.mesh.normals, b.mesh.normals);
    EXPECT_EQ(a.report.topology.summary(), b.report.topology.summary());
  }
}

TEST(Reconstruct, AssignmentSphereIsCloseToItsOwnMesh) {
  MLSURF_REQUIRE_DATA(path, "assignment/sphere.off");
  const Reconstruction r = reconstruct_surface(read_points(path));
  // sphere.off samples the unit sphere (642 points, diagonal 3.46).
  for (const Point& p : r.mesh.vertices)
    EXPECT_NEAR(std::sqrt((p - CGAL::ORIGIN).squared_length()), 1.0, 0.02);
}

TEST(Reconstruct, MemoryLimitFailsBeforeAllocatingAndNamesAResolutionThatFits) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {5000, 36});
  Reconstruction_options o;
  o.grid.resolution = {160, 0, 0};
  const Reconstruction free_run = reconstruct_surface(cloud, o);
  o.memory_limit = free_run.report.grid_memory_bytes / 3;
  try {
    reconstruct_surface(cloud, o);
    FAIL() << "the limit was not enforced";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("memory limit"), std::string::npos) << message;
    EXPECT_EQ(message.find("more than"), std::string::npos) << message;  // the whole need, band included
    const std::size_t at = message.find("--resolution ");
    ASSERT_NE(at, std::string::npos) << message;
    o.grid.resolution = {std::stoi(message.substr(at + 13)), 0, 0};
  }
  const Reconstruction limited = reconstruct_surface(cloud, o);  // the suggestion fits
  EXPECT_LE(limited.report.grid_memory_bytes, o.memory_limit);
  EXPECT_TRUE(limited.report.topology.watertight());
}

// Below what the region labels alone take, the run stops before the band is
// built, and the figure it names is a lower bound: it must not read as the need.
TEST(Reconstruct, MemoryLimitBelowTheRegionLabelsNamesALowerBound) {
  const Point_cloud cloud = sample_shape(*make_sphere(), {5000, 36});
  Reconstruction_options o;
  o.grid.resolution = {160, 0, 0};
  o.memory_limit = 1024;
  try {
    reconstruct_surface(cloud, o);
    FAIL() << "the limit was not enforced";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("the grid needs more than "), std::string::npos) << message;
  }
}

TEST(Reconstruct, TheCleanStagesSortedPointsGiveTheSameFunction) {
  // The clean stage hands its sorted, indexed points to the fit, which then
  // sorts and indexes nothing again: f must be the one made from scratch,
  // and points of another cloud must not be taken.
  Point_cloud cloud = sample_shape(*make_torus(), {5000, 3});
  Reconstruction_options options;
  Reconstruction_report report;
  Point_cloud cleaned;
  std::shared_ptr<const internal::Sorted_points> sorted;
  const Point_cloud& clean = clean_stage(cloud, options, report, cleaned, &sorted);
  ASSERT_TRUE(sorted);
  const auto given = fit_stage(clean, options, report, sorted), fresh = fit_stage(clean, options, report);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 500; ++i) {
    const Point x(u(rng), u(rng), 0.5 * u(rng));
    ASSERT_EQ((*given)(x), (*fresh)(x)) << i;
  }
  Point_cloud other = clean;
  other.points[17] = Point(other.points[17].x() + 1e-3, other.points[17].y(), other.points[17].z());
  const auto refused = fit_stage(other, options, report, sorted), made = fit_stage(other, options, report);
  for (int i = 0; i < 100; ++i) {
    const Point x(u(rng), u(rng), 0.5 * u(rng));
    ASSERT_EQ((*refused)(x), (*made)(x)) << i;
  }
}
