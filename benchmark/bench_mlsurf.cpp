// Micro-benchmarks: kd-tree queries, the noise estimate, the outlier screen,
// normal orientation, MLS evaluations per method and degree on hound.off,
// the fits that solve a system (RBF, csrbf, MPU), marching cubes, and the
// topology check with the search for small handles.
// Run: build/benchmark/bench_mlsurf
#include <mlsurf/internal/small_handles.h>
#include <mlsurf/io.h>
#include <mlsurf/marching_cubes.h>
#include <mlsurf/mesh_topology.h>
#include <mlsurf/mls_implicit_function.h>
#include <mlsurf/normals.h>
#include <mlsurf/outliers.h>
#include <mlsurf/scale_estimation.h>
#include <mlsurf/shapes.h>
#include <mlsurf/stray_normals.h>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

using namespace mlsurf;

namespace {

// hound.off from ../shared/data, or a built-in torus sample of the same size.
const Point_cloud& input() {
  static const Point_cloud cloud = [] {
    const std::string path = std::string(MLSURF_SHARED_DATA) + "/assignment/hound.off";
    if (std::filesystem::exists(path)) return read_points(path);
    return sample_shape(*make_torus(), {12515, 1});
  }();
  return cloud;
}

// Evaluation points near the surface, where the full fit runs.
std::vector<Point> near_surface(const Point_cloud& cloud, double offset, std::size_t n) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::size_t> pick(0, cloud.size() - 1);
  std::uniform_real_distribution<double> u(-offset, offset);
  std::vector<Point> xs;
  for (std::size_t i = 0; i < n; ++i) xs.push_back(cloud.points[pick(rng)] + Vector(u(rng), u(rng), u(rng)));
  return xs;
}

// Arg 0: CGAL's kd-tree; 1: the brute-force scan the viewer offers, for the ratio.
void BM_kd_tree_radius(benchmark::State& state) {
  const Point_index index(input().points, Point_index::Search(state.range(0)));
  const double r = 10 * mean_spacing(index);
  const auto xs = near_surface(input(), r / 4, 1024);
  std::vector<std::size_t> out;
  std::size_t i = 0;
  for (auto _ : state) {
    index.within_radius(xs[i++ % xs.size()], r, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) ? "brute force" : "kd-tree");
}
BENCHMARK(BM_kd_tree_radius)->Arg(0)->Arg(1);

void BM_kd_tree_nearest(benchmark::State& state) {
  const Point_index index(input().points, Point_index::Search(state.range(0)));
  const auto xs = near_surface(input(), 0.01, 1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(index.nearest(xs[i++ % xs.size()]));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) ? "brute force" : "kd-tree");
}
BENCHMARK(BM_kd_tree_nearest)->Arg(0)->Arg(1);

// The far field's query: the 9 nearest input points, off the surface.
void BM_kd_tree_k_nearest(benchmark::State& state) {
  const Point_index index(input().points, Point_index::Search(state.range(0)));
  const auto xs = near_surface(input(), 0.03, 1024);
  std::vector<std::size_t> out;
  std::size_t i = 0;
  for (auto _ : state) {
    index.k_nearest(xs[i++ % xs.size()], 9, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) ? "brute force" : "kd-tree");
}
BENCHMARK(BM_kd_tree_k_nearest)->Arg(0)->Arg(1);

// The noise estimate every default reconstruction makes: 4000 points' 96
// nearest neighbours and two quadric fits each, whatever the cloud's size.
void BM_estimate_noise(benchmark::State& state) {
  const Point_index index(input().points);
  for (auto _ : state) benchmark::DoNotOptimize(estimate_noise(index).sigma);
  state.SetItemsProcessed(state.iterations() * std::int64_t(std::min<std::size_t>(index.size(), 4000)));
}
BENCHMARK(BM_estimate_noise)->Unit(benchmark::kMillisecond);

// The outlier removal on a clean cloud: the kd-tree and the 4000-point
// screen, which finds nothing, so CGAL's full search does not run.
void BM_remove_outliers_clean(benchmark::State& state) {
  for (auto _ : state) {
    Point_cloud cloud = input();
    benchmark::DoNotOptimize(remove_outliers(cloud));
  }
}
BENCHMARK(BM_remove_outliers_clean)->Unit(benchmark::kMillisecond);

// The stray-normal test on torus samples of 100k and 1M points, screened
// (0: the 4000-point screen alone, which finds nothing on exact normals)
// and on every point (1: what a scan whose screen finds strays pays).
void BM_stray_normals(benchmark::State& state) {
  const Point_cloud cloud = sample_shape(*make_torus(), {std::size_t(state.range(1)), 1});
  const Point_index index(cloud.points);
  Stray_normal_options options;
  if (state.range(0)) options.screen_samples = 0;
  for (auto _ : state) {
    Point_cloud copy = cloud;
    benchmark::DoNotOptimize(replace_stray_normals(copy, index, options));
  }
  state.SetItemsProcessed(state.iterations() * state.range(1));
}
BENCHMARK(BM_stray_normals)->ArgsProduct({{0, 1}, {100000, 1000000}})->Unit(benchmark::kMillisecond);

// Normal estimation (args: configuration, points): 0 the spanning tree, 1
// WNNC, 2 the default (on these dense samples the tree, of jet normals), 3
// the default with PCA normals; on torus samples of 10k, 100k and 1M points:
// WNNC's growth with N, and what the jet costs.
void BM_estimate_normals(benchmark::State& state) {
  const Point_cloud cloud = sample_shape(*make_torus(), {std::size_t(state.range(1)), 1});
  Normal_estimation_options options;
  using Orientation = Normal_estimation_options::Orientation;
  constexpr Orientation orientations[] = {Orientation::mst, Orientation::wnnc, Orientation::automatic,
                                          Orientation::automatic};
  options.orientation = orientations[state.range(0)];
  if (state.range(0) == 3) options.method = Normal_estimation_options::Method::pca;
  for (auto _ : state) {
    Point_cloud copy = cloud;
    estimate_normals(copy, options);
    benchmark::DoNotOptimize(copy.normals.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(1));
}
BENCHMARK(BM_estimate_normals)
    ->ArgsProduct({{0, 1, 2, 3}, {10000, 100000, 1000000}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// The options of a benchmark's args: method (0 constraint, 1 normal, 2 imls,
// 3 rimls, 4 apss, 5 rbf, 6 csrbf, 7 mpu), degree; and its label.
Mls_options benchmark_options(const benchmark::State& state) {
  using Method = Mls_options::Method;
  const Method methods[] = {Method::constraint, Method::normal, Method::imls, Method::rimls,
                            Method::apss,       Method::rbf,    Method::csrbf, Method::mpu};
  Mls_options o;
  o.method = methods[state.range(0)];
  o.degree = int(state.range(1));
  return o;
}

std::string benchmark_label(const benchmark::State& state, const Mls_options& o) {
  return std::string(Mls_options::method_name(o.method)) +
         (state.range(0) < 2 ? " degree " + std::to_string(o.degree) : std::string());
}

// One evaluation of f (through operator()) per iteration; args: method
// and degree as benchmark_options() reads them.
void BM_mls_evaluate(benchmark::State& state) {
  const Mls_options o = benchmark_options(state);
  const Mls_implicit_function_3 f(input(), o);
  const auto xs = near_surface(input(), f.radius() / 4, 1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f(xs[i++ % xs.size()]));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(benchmark_label(state, o));
}
BENCHMARK(BM_mls_evaluate)
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->Args({2, 0})
    ->Args({3, 0})
    ->Args({4, 0})
    ->Args({5, 0})
    ->Args({6, 0})
    ->Args({7, 0})
    ->Unit(benchmark::kMicrosecond);

// Building the function, where the methods that solve a system do their
// work: args method (as benchmark_options(), 5 rbf, 6 csrbf, 7 mpu, or 0
// constraint MLS for the ratio), torus sample size.
void BM_fit(benchmark::State& state) {
  const Point_cloud cloud = sample_shape(*make_torus(), {std::size_t(state.range(1)), 1});
  Mls_options o = benchmark_options(state);
  o.degree = -1;  // the method's own
  for (auto _ : state) {
    const Mls_implicit_function_3 f(cloud, o);
    benchmark::DoNotOptimize(f.radius());
  }
  state.SetItemsProcessed(state.iterations() * state.range(1));
  state.SetLabel(Mls_options::method_name(o.method));
}
BENCHMARK(BM_fit)
    ->ArgsProduct({{0, 5, 6, 7}, {10000, 30000}})
    ->ArgNames({"method", "points"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// Evaluations as the grid makes them: one brick of 8³ nodes, one cell per
// mean spacing, around an input point, through evaluate_cluster() (one
// neighbour search per brick). Time per node; arg: method, degree as above.
void BM_mls_evaluate_brick(benchmark::State& state) {
  const Mls_options o = benchmark_options(state);
  const Mls_implicit_function_3 f(input(), o);
  const double cell = f.mean_spacing();
  std::vector<std::vector<Point>> bricks;
  for (const Point& centre : near_surface(input(), 0, 16)) {
    std::vector<Point> nodes;
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) nodes.push_back(centre + cell * Vector(i - 3.5, j - 3.5, k - 3.5));
    bricks.push_back(std::move(nodes));
  }
  std::vector<double> values(bricks[0].size());
  std::size_t b = 0;
  for (auto _ : state) {
    const std::vector<Point>& nodes = bricks[b++ % bricks.size()];
    f.evaluate_cluster(nodes.data(), nodes.size(), values.data());
    benchmark::DoNotOptimize(values.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(bricks[0].size()));
  state.SetLabel(benchmark_label(state, o));
}
BENCHMARK(BM_mls_evaluate_brick)
    ->ArgsProduct({{0, 1}, {0, 2}})
    ->Args({3, 0})
    ->Args({4, 0})
    ->Unit(benchmark::kMillisecond);

// A torus's signed distance on an n³ grid over [−1, 1]³.
Grid_values torus_values(int n) {
  Grid_3 grid;
  grid.origin = Point(-1, -1, -1);
  grid.cell_size = {2.0 / n, 2.0 / n, 2.0 / n};
  grid.cells = {n, n, n};
  Grid_values values(grid);
  values.allocate_all();
  const auto torus = make_torus(0.6, 0.25);
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) values.set(i, j, k, float(torus->signed_distance(grid.node(i, j, k))));
  return values;
}

void BM_marching_cubes(benchmark::State& state) {
  const Grid_values values = torus_values(int(state.range(0)));
  std::size_t triangles = 0;
  for (auto _ : state) triangles = marching_cubes(values).triangles.size();
  state.counters["triangles"] = double(triangles);
  state.SetItemsProcessed(state.iterations() * std::int64_t(triangles));
}
BENCHMARK(BM_marching_cubes)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

// What the wider radii's search for small handles costs beside the
// topology check that precedes it, on the same mesh: windows of 0.4, a
// torus whose tube is 0.5 thick (none found, every window read).
void BM_small_handles(benchmark::State& state) {
  const Triangle_mesh mesh = marching_cubes(torus_values(int(state.range(0))));
  std::size_t windows = 0;
  for (auto _ : state) windows = internal::Small_handles(mesh, 0.2).windows().size();
  state.counters["windows"] = double(windows);
  state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangles.size()));
}
BENCHMARK(BM_small_handles)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond);

void BM_analyze_topology(benchmark::State& state) {
  const Triangle_mesh mesh = marching_cubes(torus_values(int(state.range(0))));
  int genus = 0;
  for (auto _ : state) genus = analyze_topology(mesh).genus();
  state.counters["genus"] = genus;
  state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangles.size()));
}
BENCHMARK(BM_analyze_topology)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
