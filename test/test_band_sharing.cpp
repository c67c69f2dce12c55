// The band's evaluation shared between parts (Band_sharing): every part
// ends with the values, and the mesh, of one process alone, each fitting
// from the sites near its own bricks. The parts run
// here as threads of one process, exchanging through memory as
// mlsurf-mpi's ranks do through MPI_Allgatherv.
#include <mlsurf/band_sharing.h>
#include <mlsurf/error.h>
#include <mlsurf/internal/grid_values.h>
#include <mlsurf/internal/site_tile.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/reconstruct.h>
#include <mlsurf/shapes.h>

#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

using namespace mlsurf;
using mlsurf::test::cube_grid;

namespace {

// An all-gather for `parts` threads: each call blocks until every part has
// made its own, then returns all parts' bytes in part order.
class Memory_exchange {
 public:
  explicit Memory_exchange(int parts) : parts_(parts), bytes_(std::size_t(parts)) {}
  Band_sharing sharing(int part) {
    Band_sharing s;
    s.part = part, s.parts = parts_;
    s.all_gather = [this, part](const std::vector<char>& mine) { return gather(part, mine); };
    return s;
  }
  int calls() const { return calls_; }

 private:
  std::vector<char> gather(int part, const std::vector<char>& mine) {
    std::unique_lock<std::mutex> lock(mutex_);
    const int round = round_;
    bytes_[std::size_t(part)] = mine;
    if (++arrived_ == parts_) {
      all_.clear();
      for (const std::vector<char>& b : bytes_) all_.insert(all_.end(), b.begin(), b.end());
      arrived_ = 0, ++round_, ++calls_;
      done_.notify_all();
    } else {
      done_.wait(lock, [&] { return round_ != round; });
    }
    return all_;  // kept until every part has read it: the next round needs them all
  }

  const int parts_;
  std::mutex mutex_;
  std::condition_variable done_;
  std::vector<std::vector<char>> bytes_;
  std::vector<char> all_;
  int arrived_ = 0, round_ = 0, calls_ = 0;
};

// Runs job(part, sharing) on `parts` threads at once; rethrows a failure.
// Returns how many exchanges they made.
int run_parts(int parts, const std::function<void(int, const Band_sharing&)>& job) {
  Memory_exchange exchange(parts);
  std::vector<std::thread> threads;
  std::vector<std::exception_ptr> failures{std::size_t(parts)};
  for (int part = 0; part < parts; ++part)
    threads.emplace_back([&, part] {
      try {
        job(part, exchange.sharing(part));
      } catch (...) {
        failures[std::size_t(part)] = std::current_exception();
      }
    });
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : failures)
    if (e) std::rethrow_exception(e);
  return exchange.calls();
}

bool same_values(const Grid_values& a, const Grid_values& b) {
  if (a.brick_count() != b.brick_count()) return false;
  for (std::size_t s = 0; s < a.brick_count(); ++s)
    for (int q = 0; q < Grid_values::brick_nodes; ++q) {
      const float x = a.brick_values(s)[q], y = b.brick_values(s)[q];
      if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
    }
  return true;
}

}  // namespace

TEST(BandSharing, PartsFillTheSameValuesAsOne) {
  // A sphere steeper than the Lipschitz bound: the unsafe rounds run too,
  // and their nodes fall in every part. 13³ bricks: two parts exchange
  // theirs in more than one round.
  const Grid_3 grid = cube_grid(1.0, 96);
  const Cluster_evaluator f = [](const Point* xs, std::size_t n, double* out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = 3 * (std::sqrt((xs[i] - CGAL::ORIGIN).squared_length()) - 0.7);
  };
  Grid_values one(grid);
  one.allocate_all();
  const std::size_t evaluated = evaluate_bricks(one, {}, f, 1.0, 1);
  for (int parts : {2, 3, 5}) {
    std::vector<Grid_values> results{std::size_t(parts), Grid_values{grid}};
    std::vector<std::size_t> counts(std::size_t(parts), 0);
    const int exchanges = run_parts(parts, [&](int part, const Band_sharing& sharing) {
      Grid_values& v = results[std::size_t(part)];
      v.allocate_all();
      counts[std::size_t(part)] = evaluate_bricks(v, {}, f, 1.0, 1, {}, sharing);
    });
    EXPECT_GE(exchanges, 3);  // the bricks in two rounds, then the unsafe nodes' rounds
    for (int part = 0; part < parts; ++part) {
      EXPECT_TRUE(same_values(one, results[std::size_t(part)])) << parts << " parts, part " << part;
      // All parts count all evaluations, a few more than one process's:
      // a brick's face nodes owned by another part are evaluated again.
      EXPECT_EQ(counts[std::size_t(part)], counts[0]);
      EXPECT_GE(counts[std::size_t(part)], evaluated);
      EXPECT_LT(counts[std::size_t(part)], evaluated * 1.3);
    }
  }
}

TEST(BandSharing, TilesFillTheSameValuesAsOne) {
  // One process's bricks in tiles one after another, each from an evaluator
  // made for it alone; and two parts of two tiles each.
  const Grid_3 grid = cube_grid(1.0, 96);
  const Cluster_evaluator f = [](const Point* xs, std::size_t n, double* out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = 3 * (std::sqrt((xs[i] - CGAL::ORIGIN).squared_length()) - 0.7);
  };
  Grid_values one(grid);
  one.allocate_all();
  evaluate_bricks(one, {}, f, 1.0, 1);
  // The last pass gets `f`, the tiles their own; a tile's evaluator used
  // after its tile would be a bug.
  const Cluster_evaluator refused = [](const Point*, std::size_t, double*) { FAIL() << "no tile's evaluator here"; };
  Grid_values tiled(grid);
  tiled.allocate_all();
  std::vector<std::size_t> seen;
  Band_sharing three;
  three.tiles = 3;
  Brick_tiles tiles;
  int live = 0;  // tile evaluators not yet dropped
  tiles.make = [&](const std::vector<std::size_t>& slots) -> Cluster_evaluator {
    seen.insert(seen.end(), slots.begin(), slots.end());
    EXPECT_EQ(live, 0) << "a tile made before the last was dropped";
    auto alive = std::shared_ptr<int>(&++live, [](int* count) { --*count; });
    return [f, alive](const Point* xs, std::size_t n, double* out) { f(xs, n, out); };
  };
  evaluate_bricks(tiled, {}, f, 1.0, 1, {}, three, tiles);
  EXPECT_EQ(live, 0);
  EXPECT_TRUE(same_values(one, tiled));
  std::sort(seen.begin(), seen.end());
  ASSERT_EQ(seen.size(), one.brick_count());  // every brick in one tile
  for (std::size_t s = 0; s < seen.size(); ++s) EXPECT_EQ(seen[s], s);
  Brick_tiles none;
  EXPECT_THROW(evaluate_bricks(tiled, {}, refused, 1.0, 1, {}, three, none), Error);

  std::vector<Grid_values> parts{2, Grid_values{grid}};
  run_parts(2, [&](int part, const Band_sharing& sharing) {
    Band_sharing two_tiles = sharing;
    two_tiles.tiles = 2;
    Brick_tiles own;
    own.make = [&](const std::vector<std::size_t>&) { return f; };
    parts[std::size_t(part)].allocate_all();
    evaluate_bricks(parts[std::size_t(part)], {}, f, 1.0, 1, {}, two_tiles, own);
  });
  for (const Grid_values& v : parts) EXPECT_TRUE(same_values(one, v));
}

TEST(BandSharing, TilesReconstructTheSameMeshAsOne) {
  // In one process, each tile fitting from the sites near its bricks alone:
  // the mesh of the run without tiles, vertex for vertex. APSS on a noisy
  // torus, constraint MLS on the box.
  Sample_options noisy{20000, 7};
  noisy.noise = 0.003;
  for (const Point_cloud& cloud : {sample_shape(*make_torus(), noisy), sample_shape(*make_box(), {15000, 3})}) {
    Reconstruction_options options;
    options.threads = 2;
    options.band_sharing.tiles = 1;
    const Reconstruction one = reconstruct_surface(cloud, options);
    ASSERT_TRUE(one.report.topology.watertight());
    EXPECT_EQ(one.report.tiles, 1);
    options.band_sharing.tiles = 5;
    const Reconstruction tiled = reconstruct_surface(cloud, options);
    EXPECT_EQ(tiled.report.tiles, 5);
    EXPECT_GT(tiled.report.tile_sites_most, 0u);
    EXPECT_LT(tiled.report.tile_sites_most, one.report.constraints / 2);  // no tile held half the sites
    EXPECT_GE(tiled.report.part_sites, one.report.constraints);           // every site in some tile
    EXPECT_TRUE(tiled.mesh.vertices == one.mesh.vertices);
    EXPECT_TRUE(tiled.mesh.triangles == one.mesh.triangles);
  }
}

TEST(BandSharing, TilesChosenByTheProcesssShareOfThePoints) {
  Reconstruction_options options;  // tiles 0: chosen
  EXPECT_EQ(options.band_sharing_for(12515).tiles, 1);
  EXPECT_EQ(options.band_sharing_for(249999).tiles, 1);
  EXPECT_EQ(options.band_sharing_for(250000).tiles, 2);
  EXPECT_EQ(options.band_sharing_for(1000000).tiles, 8);
  EXPECT_EQ(options.band_sharing_for(100000000).tiles, Band_sharing::most_tiles);
  options.band_sharing.parts = 2;  // each rank tiles its half
  options.band_sharing.all_gather = [](const std::vector<char>& b) { return b; };
  EXPECT_EQ(options.band_sharing_for(1000000).tiles, 4);
  options.band_sharing.parts = 1;
  options.exact_normals = true;  // f asked at every vertex: the whole index
  EXPECT_EQ(options.band_sharing_for(1000000).tiles, 1);
  options.exact_normals = false;
  options.mls.method = Mls_options::Method::rbf;  // one global function: nothing to tile
  EXPECT_EQ(options.band_sharing_for(1000000).tiles, 1);
  options.mls.method = Mls_options::Method::apss;
  options.band_sharing.tiles = 3;  // as asked
  EXPECT_EQ(options.band_sharing_for(1000).tiles, 3);
  EXPECT_EQ(options.band_sharing_for(10000000).tiles, 3);
}

TEST(BandSharing, PartsReconstructTheSameMeshAsOne) {
  // A noisy torus (APSS, chosen for the noise) and an exact sample of the
  // box (constraint MLS, sharp edges), each part fitting from the sites
  // near its bricks; against one process of two threads.
  struct Case {
    Point_cloud cloud;
    const char* name;
  };
  Sample_options noisy{20000, 7};
  noisy.noise = 0.003;
  std::vector<Case> cases;
  cases.push_back({sample_shape(*make_torus(), noisy), "noisy torus"});
  cases.push_back({sample_shape(*make_box(), {15000, 3}), "box"});
  for (const Case& c : cases) {
    Reconstruction_options options;
    options.threads = 2;
    const Reconstruction one = reconstruct_surface(c.cloud, options);
    ASSERT_TRUE(one.report.topology.watertight()) << c.name;
    for (int parts : {2, 3}) {
      std::vector<Triangle_mesh> meshes{std::size_t(parts)};
      std::vector<int> reported(std::size_t(parts), 0);
      std::vector<std::size_t> sites(std::size_t(parts), 0);
      run_parts(parts, [&](int part, const Band_sharing& sharing) {
        Reconstruction_options shared = options;
        shared.threads = 1;
        shared.band_sharing = sharing;
        const Reconstruction r = reconstruct_surface(c.cloud, shared);
        meshes[std::size_t(part)] = r.mesh;
        reported[std::size_t(part)] = r.report.band_parts;
        sites[std::size_t(part)] = r.report.part_sites;
      });
      for (int part = 0; part < parts; ++part) {
        const Triangle_mesh& m = meshes[std::size_t(part)];
        EXPECT_EQ(reported[std::size_t(part)], parts);
        // Each part fitted from the sites near its own bricks alone.
        EXPECT_GT(sites[std::size_t(part)], 0u) << c.name;
        EXPECT_LT(sites[std::size_t(part)], one.report.constraints) << c.name << ", " << parts << " parts";
        ASSERT_EQ(m.vertices.size(), one.mesh.vertices.size()) << c.name << ", " << parts << " parts, part " << part;
        ASSERT_EQ(m.triangles.size(), one.mesh.triangles.size()) << c.name;
        EXPECT_TRUE(m.vertices == one.mesh.vertices) << c.name << ", " << parts << " parts, part " << part;
        EXPECT_TRUE(m.triangles == one.mesh.triangles) << c.name << ", " << parts << " parts, part " << part;
      }
    }
  }
}

TEST(BandSharing, RejectsAPartOutsideTheParts) {
  Band_sharing sharing;
  sharing.parts = 2, sharing.part = 2;
  sharing.all_gather = [](const std::vector<char>& b) { return b; };
  EXPECT_THROW(sharing.validate(), Error);
  sharing.part = 1, sharing.all_gather = nullptr;
  EXPECT_THROW(sharing.validate(), Error);
  Reconstruction_options options;
  options.band_sharing.parts = 0;
  EXPECT_THROW(options.validate(), Error);
  options.band_sharing.parts = 1, options.band_sharing.tiles = -1;
  EXPECT_THROW(options.validate(), Error);
  // Tiles need a local fit and sites indexed near each tile.
  options.band_sharing.tiles = 2;
  EXPECT_NO_THROW(options.validate());
  options.mls.method = Mls_options::Method::rbf;
  EXPECT_THROW(options.validate(), Error);
  options.mls.method = Mls_options::Method::constraint;
  options.mls.neighbour_search = Point_index::Search::brute_force;
  EXPECT_THROW(options.validate(), Error);
}

TEST(BandSharing, APartsFunctionIsTheWholeFunction) {
  // Built as one of two parts, f makes its sites where a query asks, or
  // takes them from a tile near a region: either way the value and the
  // gradient one process's f gives, bit for bit. Constraint MLS (the parts
  // exchange the offsets' ε) and APSS (its sites are the points).
  Sample_options noisy{8000, 4};
  noisy.noise = 0.002;
  const Point_cloud clean = sample_shape(*make_torus(), {8000, 4}), rough = sample_shape(*make_torus(), noisy);
  for (const Mls_options::Method method : {Mls_options::Method::constraint, Mls_options::Method::apss}) {
    Mls_options options;
    options.method = method;
    const Point_cloud& cloud = method == Mls_options::Method::apss ? rough : clean;
    const Mls_implicit_function_3 whole(cloud, options);
    std::vector<std::unique_ptr<Mls_implicit_function_3>> parts(2);
    const int exchanges = run_parts(2, [&](int part, const Band_sharing& sharing) {
      parts[std::size_t(part)] = std::make_unique<Mls_implicit_function_3>(cloud, options, sharing);
    });
    // The spacing searches (nearest and k-th distances), and the offsets' ε.
    EXPECT_EQ(exchanges, method == Mls_options::Method::constraint ? 3 : 2);
    const Mls_implicit_function_3& f = *parts[1];
    ASSERT_TRUE(f.sites_on_request());
    EXPECT_EQ(f.site_count(), whole.site_count());
    EXPECT_EQ(f.dropped_offsets(), whole.dropped_offsets());
    // Points near the surface, inside and out, and beyond the support.
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1.6, 1.6);
    std::vector<Point> xs;
    for (int i = 0; i < 400; ++i) xs.emplace_back(u(rng), u(rng), 0.6 * u(rng));
    for (std::size_t i = 0; i < 400; ++i) xs.push_back(cloud.points[i * 17] + 0.01 * cloud.normals[i * 17]);
    for (const Point& x : xs) {
      Vector g_whole, g_part;
      const double a = whole.value_and_gradient(x, &g_whole), b = f.value_and_gradient(x, &g_part);
      ASSERT_EQ(a, b) << x;
      ASSERT_EQ(g_whole, g_part) << x;
      ASSERT_EQ(whole.beyond_support(x), f.beyond_support(x)) << x;
    }
    // A tile of the half x > 0: the same values there from its sites alone,
    // which are fewer than the fit's.
    const auto tile = f.sites_near([](const Point& x, double r) { return x.x() > -r; });
    std::vector<Point> right;
    for (const Point& x : xs)
      if (x.x() > 0) right.push_back(x);
    std::vector<double> from_tile(right.size()), from_whole(right.size());
    for (std::size_t i = 0; i < right.size(); ++i) {
      f.evaluate_cluster(&right[i], 1, &from_tile[i], *tile);
      from_whole[i] = whole(right[i]);
    }
    EXPECT_TRUE(from_tile == from_whole) << Mls_options::method_name(method);
  }
}
