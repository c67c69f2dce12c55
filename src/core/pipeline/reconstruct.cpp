#include <mlsurf/error.h>
#include <mlsurf/internal/far_field_pockets.h>
#include <mlsurf/internal/sorted_points.h>
#include <mlsurf/marching_cubes.h>
#include <mlsurf/normals.h>
#include <mlsurf/internal/narrow_band.h>
#include <mlsurf/outliers.h>
#include <mlsurf/internal/peak_memory.h>
#include <mlsurf/internal/post_process.h>
#include <mlsurf/internal/site_tile.h>
#include <mlsurf/internal/handle_refit.h>
#include <mlsurf/internal/small_handles.h>
#include <mlsurf/internal/statistics.h>
#include <mlsurf/point_cloud.h>
#include <mlsurf/point_index.h>
#include <mlsurf/reconstruct.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <mlsurf/internal/threads.h>

namespace mlsurf {

void Reconstruction_options::validate() const {
  mls.validate();
  grid.validate();
  if (!(min_component >= 0 && min_component <= 1))
    throw Error("min_component is a fraction of the largest component, in [0, 1]");
  if (threads < 0 || threads > max_threads)
    throw Error("threads must be 0 (all cores) or 1.." + std::to_string(max_threads) +
                ": more threads than cores only add overhead");
  if (!(lipschitz >= 0) || !std::isfinite(lipschitz)) throw Error("lipschitz must be 0 (off) or positive");
  outliers.validate();
  stray_normals.validate();
  band_sharing.validate();
  if (band_sharing.tiles > 1 && !mls.sites_split_by_region())
    throw Error(mls.neighbour_search == Point_index::Search::brute_force
                    ? std::string("tiles index the sites near each tile, which the brute-force search does not: use 1 tile")
                    : std::string("tiles split the band of a local fit; ") + Mls_options::method_name(mls.method) +
                          " fits one global function: use 1 tile");
  for (std::size_t i = 0; i < wider_radii.size(); ++i)
    if (!(wider_radii[i] > (i ? wider_radii[i - 1] : 1.0)) || !std::isfinite(wider_radii[i]))
      throw Error("wider_radii must be factors above 1, each larger than the one before");
}

Band_sharing Reconstruction_options::band_sharing_for(std::size_t points) const {
  // Where f is asked after the band (at every vertex, or by the caller), a
  // whole index answers each query faster than sites made for it.
  const bool f_after_the_band = keep_function || project || exact_normals;
  Band_sharing sharing = band_sharing;
  if (!mls.sites_split_by_region() || (band_sharing.tiles == 0 && f_after_the_band))
    sharing.tiles = 1;
  else
    sharing.tiles = band_sharing.tiles_for(points);
  return sharing;
}

double Reconstruction_report::total_seconds() const {
  double total = 0;
  for (const Stage_time& s : stages) total += s.seconds;
  return total;
}

std::string Reconstruction_report::to_json() const {
  std::ostringstream s;
  s.precision(10);
  s << "{\n  \"method\": \"" << method << "\",\n  \"automatic_method\": " << (automatic_method ? "true" : "false")
    << ",\n  \"noise\": " << noise << ",\n  \"noise_growth\": " << noise_growth
    << ",\n  \"normal_disagreement\": " << normal_disagreement << ",\n  \"points\": " << points << ",\n  \"constraints\": " << constraints
    << ",\n  \"dropped_offsets\": " << dropped_offsets << ",\n  \"rbf_centres\": " << rbf_centres
    << ",\n  \"rbf_residual\": " << rbf_residual << ",\n  \"rbf_accuracy\": " << rbf_accuracy
    << ",\n  \"rbf_rounds\": " << rbf_rounds << ",\n  \"mpu_cells\": " << mpu_cells << ",\n  \"mpu_sharp_cells\": " << mpu_sharp_cells
    << ",\n  \"mpu_error\": " << mpu_error << ",\n  \"mpu_tolerance\": " << mpu_tolerance
    << ",\n  \"mpu_depth\": " << mpu_depth << ",\n  \"csrbf_iterations\": " << csrbf_iterations
    << ",\n  \"csrbf_residual\": " << csrbf_residual << ",\n  \"mean_spacing\": " << mean_spacing
    << ",\n  \"diagonal\": " << diagonal << ",\n  \"radius\": " << radius << ",\n  \"support\": " << support
    << ",\n  \"radius_trials\": [";
  for (std::size_t i = 0; i < radius_trials.size(); ++i)
    s << (i ? ", " : "") << "{\"radius\": " << radius_trials[i].radius << ", \"genus\": " << radius_trials[i].genus
      << ", \"blended\": " << (radius_trials[i].blended ? "true" : "false") << "}";
  s << "]"
    << ",\n  \"handle_windows\": " << handle_windows << ",\n  \"refit_radius\": " << refit_radius
    << ",\n  \"refit_bricks\": " << refit_bricks << ",\n  \"hole_margin\": " << hole_margin
    << ",\n  \"grid_cells\": [" << grid_cells[0] << ", " << grid_cells[1] << ", " << grid_cells[2]
    << "],\n  \"grid_nodes\": " << grid_nodes << ",\n  \"band_nodes\": " << band_nodes
    << ",\n  \"evaluations\": " << evaluations << ",\n  \"band_bricks\": " << band_bricks << ",\n  \"band_parts\": " << band_parts << ",\n  \"part_sites\": " << part_sites
    << ",\n  \"tiles\": " << tiles << ",\n  \"tile_sites_most\": " << tile_sites_most
    << ",\n  \"hole_front_bricks\": " << hole_front_bricks
    << ",\n  \"grid_memory_bytes\": " << grid_memory_bytes
    << ",\n  \"merged_duplicates\": " << merged_duplicates << ",\n  \"removed_outliers\": " << removed_outliers << ",\n  \"replaced_normals\": " << replaced_normals << ",\n  \"removed_components\": " << removed_components << ",\n  \"far_field_pockets\": " << far_field_pockets
    << ",\n  \"peak_memory_bytes\": " << peak_memory_bytes
    << ",\n  \"stages\": {";
  for (std::size_t i = 0; i < stages.size(); ++i)
    s << (i ? ", " : "") << "\"" << stages[i].name << "\": " << stages[i].seconds;
  s << "},\n  \"stage_peak_memory_bytes\": {";
  for (std::size_t i = 0; i < stages.size(); ++i)
    s << (i ? ", " : "") << "\"" << stages[i].name << "\": " << stages[i].peak_bytes;
  s << "},\n  \"total_seconds\": " << total_seconds() << ",\n  \"mesh\": " << topology.to_json() << "\n}\n";
  return s.str();
}

namespace {

// The grid: cells sized over the data's box padded by the support (what
// --resolution counts), cropped to a spacing beyond the data. A closed
// surface stays within that; a hole's closure at the data's edge (a scan's
// open base) is cut flat there instead of bulging up to a support past it
// (cat.off: 171 units below its base, 3.6 spacings; F@1% 0.774 -> 0.789).
Grid_3 grid_for(const Point_cloud& cloud, const Mls_implicit_function_3& function, const Grid_options& options) {
  return make_grid(cloud.points, options, function.support_radius(), function.mean_spacing(),
                   function.mean_spacing());
}

// Nodes of the given bricks (all allocated ones when empty) inside the grid.
std::size_t count_nodes_inside(const Grid_3& grid, const std::vector<std::uint64_t>& keys, const Grid_values& values) {
  auto inside = [&](std::uint64_t key) {
    const auto b = Grid_values::decode(key);
    std::size_t n = 1;
    for (int a = 0; a < 3; ++a)
      n *= std::size_t(std::clamp(grid.cells[a] + 1 - b[a] * Grid_values::brick, 0, Grid_values::brick));
    return n;
  };
  std::size_t total = 0;
  if (keys.empty())
    for (std::size_t s = 0; s < values.brick_count(); ++s) total += inside(values.key(s));
  else
    for (std::uint64_t key : keys) total += inside(key);
  return total;
}

// Bricks of the whole grid, allocated or not.
std::size_t grid_bricks(const Grid_values& values) {
  const auto n = values.brick_counts();
  return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
}

// build_narrow_band()'s region label (an int) and hole-front state (a byte)
// per brick of the whole grid.
std::size_t labels_and_front_bytes(const Grid_values& values) { return grid_bricks(values) * (sizeof(int) + 1); }

// The grid's storage: every brick (dense), or the band's and shell's bricks
// and the region labels; the band into *narrow when it is not null.
std::size_t grid_memory(const Grid_3& grid, const Point_cloud& cloud, const Mls_implicit_function_3& function,
                        bool dense, Narrow_band* narrow) {
  const Grid_values shape(grid);
  if (dense) return Grid_values::memory_bytes(grid_bricks(shape));
  Solid_test in_solid;
  if (function.options().cap_holes)
    in_solid = [&](const std::vector<Point>& xs, std::vector<char>& inside) { function.negative(xs, inside); };
  Narrow_band band = build_narrow_band(
      grid, cloud.points, function.support_radius(), [&](const Point& x) { return function.far_field(x); }, in_solid);
  const std::size_t bytes = Grid_values::memory_bytes(band.band.size(), band.shell.size()) + labels_and_front_bytes(shape);
  if (narrow) *narrow = std::move(band);
  return bytes;
}

// "12.3 MiB", "512 KiB", "80 B": a size in the unit that shows it.
std::string byte_size(std::size_t bytes) {
  char text[32];
  if (bytes >= (std::size_t(1) << 30)) std::snprintf(text, sizeof text, "%.1f GiB", double(bytes) / 1073741824.0);
  else if (bytes >= (std::size_t(1) << 20)) std::snprintf(text, sizeof text, "%.1f MiB", double(bytes) / 1048576.0);
  else if (bytes >= 1024) std::snprintf(text, sizeof text, "%.1f KiB", double(bytes) / 1024.0);
  else std::snprintf(text, sizeof text, "%zu B", bytes);
  return text;
}

// Throws when `bytes` exceed the limit, naming a resolution that fits: from
// memory ∝ resolution³ (the band is as wide as the support in space, so its
// thickness in cells grows with the resolution), checked and lowered until
// the grid at that resolution fits (bricks round the band up, so the
// estimate alone can miss). `lower_bound`: `bytes` counts the region labels
// only, the band not yet built, so the whole grid needs more.
void require_memory(std::size_t bytes, const Grid_3& grid, const Point_cloud& cloud,
                    const Mls_implicit_function_3& function, const Reconstruction_options& options,
                    bool lower_bound = false) {
  const std::size_t limit = options.memory_limit;
  if (limit == 0 || bytes <= limit) return;
  const int longest = std::max({grid.cells[0], grid.cells[1], grid.cells[2]});
  // The resolution this grid was made at: its cells across the padded box
  // (grid_for), the crop's and the padding cells aside.
  const Grid_3 uncropped = make_grid(cloud.points, options.grid, function.support_radius(), function.mean_spacing());
  const int resolution = std::max({uncropped.cells[0], uncropped.cells[1], uncropped.cells[2]}) - 2;
  Grid_options smaller = options.grid;
  smaller.cell_size = 0;
  int fits = std::max(2, int(resolution * std::cbrt(double(limit) / double(bytes)) * 0.95));
  std::size_t fitted_bytes = bytes, least_bytes = bytes;  // a coarse grid's floor can exceed a finer one's need
  for (int attempt = 0; attempt < 30; ++attempt) {
    smaller.resolution = {fits, 0, 0};
    fitted_bytes = grid_memory(grid_for(cloud, function, smaller), cloud, function, options.dense, nullptr);
    least_bytes = std::min(least_bytes, fitted_bytes);
    if (fitted_bytes <= limit || fits == 2) break;
    fits = std::max(2, std::min(fits - 1, int(fits * 0.9)));
  }
  const std::string needs = "the grid needs " + std::string(lower_bound ? "more than " : "") + byte_size(bytes) +
                            " at resolution " + std::to_string(resolution) +
                            " (" + std::to_string(longest) + " cells along its longest side), over the memory limit of " +
                            byte_size(limit);
  if (fitted_bytes > limit)  // not even the coarsest grid fits
    throw Error(needs + "; no coarser grid fits either (the least any needs is " + byte_size(least_bytes) +
                "): raise --memory-limit to at least that");
  throw Error(needs + "; try --resolution " + std::to_string(fits) + " or less, or raise --memory-limit");
}

class Stopwatch {
 public:
  explicit Stopwatch(Reconstruction_report& report) : report_(report) {}
  void lap(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    report_.stages.push_back({name, std::chrono::duration<double>(now - last_).count(), peak_memory_bytes()});
    last_ = now;
  }

 private:
  Reconstruction_report& report_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// near(x, r) for the sites of a shared run's part: true where x lies
// within r of a node of one of `slots`' bricks (each a closed box of 8
// cells a side, in the grid's frame).
std::function<bool(const Point&, double)> near_bricks(const Grid_values& values, const std::vector<std::size_t>& slots) {
  constexpr int B = Grid_values::brick;
  const Grid_3 grid = values.grid();
  const std::array<int, 3> counts = values.brick_counts();
  auto owned = std::make_shared<std::vector<char>>(std::size_t(counts[0]) * std::size_t(counts[1]) * std::size_t(counts[2]), 0);
  auto at = [counts](int i, int j, int k) { return (std::size_t(k) * std::size_t(counts[1]) + std::size_t(j)) * std::size_t(counts[0]) + std::size_t(i); };
  // The bricks' bounding box, in cells: most points of a tile's query lie
  // far outside it, and are told so without a look at any brick.
  std::array<double, 3> first = {double(counts[0]), double(counts[1]), double(counts[2])}, last = {0, 0, 0};
  for (std::size_t slot : slots) {
    const auto b = values.brick_coordinates(slot);
    (*owned)[at(b[0], b[1], b[2])] = 1;
    for (int a = 0; a < 3; ++a)
      first[a] = std::min(first[a], double(b[a] * B)), last[a] = std::max(last[a], double(b[a] * B + B));
  }
  return [grid, counts, owned, at, first, last](const Point& x, double r) {
    const std::array<double, 3> t = grid.to_grid(x);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double reach = r / grid.cell_size[a] + 1e-6;  // in cells, and a hair for the frame's rounding
      if (t[a] + reach + 1 < first[a] || t[a] - reach - 1 > last[a]) return false;  // surely far, a cell to spare
      lo[a] = int(std::clamp(std::floor((t[a] - reach) / B), 0.0, double(counts[a] - 1)));
      hi[a] = int(std::clamp(std::floor((t[a] + reach) / B), 0.0, double(counts[a] - 1)));
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          if (!(*owned)[at(i, j, k)]) continue;
          const int b[3] = {i, j, k};
          double d2 = 0;
          for (int a = 0; a < 3; ++a) {
            const double first = double(b[a] * B), last = double(std::min(b[a] * B + B, grid.cells[a]));
            const double gap = std::max({first - t[a], t[a] - last, 0.0}) * grid.cell_size[a];
            d2 += gap * gap;
          }
          if (d2 < (r + 1e-6 * grid.cell_size[0]) * (r + 1e-6 * grid.cell_size[0])) return true;
        }
    return false;
  };
}

// Fills `values`' bricks `keys` (all when empty) with f, in the parts and
// tiles of the options' band sharing for `points` points: each part or tile
// from the sites near its own bricks, the last pass's few nodes from sites
// made on request. Returns the evaluations; sets the report's sites and tiles.
std::size_t fill_bricks(Grid_values& values, const std::vector<std::uint64_t>& keys,
                        const Mls_implicit_function_3& function, const Reconstruction_options& options,
                        std::size_t points, Reconstruction_report& report) {
  std::shared_ptr<const internal::Site_tile> tile;
  const Band_sharing sharing = options.band_sharing_for(points);
  const bool tiled = function.sites_on_request() && sharing.tiles > 1;
  if (function.sites_on_request() && !tiled)
    tile = function.sites_near(near_bricks(values, part_slots(values, keys, sharing)));
  report.part_sites = tile ? tile->index->size() : 0;
  report.tiles = tiled ? sharing.tiles : 1;
  report.tile_sites_most = 0;
  Brick_tiles tiles;
  if (tiled)
    tiles.make = [&](const std::vector<std::size_t>& slots) -> Cluster_evaluator {
      std::shared_ptr<const internal::Site_tile> own = function.sites_near(near_bricks(values, slots));
      report.part_sites += own->index->size();
      report.tile_sites_most = std::max(report.tile_sites_most, own->index->size());
      return [&function, own](const Point* xs, std::size_t n, double* out) { function.evaluate_cluster(xs, n, out, *own); };
    };
  return evaluate_bricks(
      values, keys,
      [&](const Point* xs, std::size_t n, double* out) {
        if (tile)
          function.evaluate_cluster(xs, n, out, *tile);
        else
          function.evaluate_cluster(xs, n, out);
      },
      options.dense ? 0.0 : options.lipschitz, options.threads,
      [&](std::size_t done, std::size_t total) {
        return !options.progress || options.progress("evaluate", double(done) / double(total));
      },
      sharing, tiles);
}

void report_progress(const Reconstruction_options& options, const std::string& stage, double fraction) {
  if (options.progress && !options.progress(stage, fraction)) throw Cancelled();
}

}  // namespace

std::shared_ptr<const Mls_implicit_function_3> fit_stage(const Point_cloud& cloud,
                                                         const Reconstruction_options& options,
                                                         Reconstruction_report& report,
                                                         std::shared_ptr<const internal::Sorted_points> sorted) {
  options.validate();
  const Scoped_team_size team(options.threads);
  Stopwatch watch(report);
  report_progress(options, "fit", 0);
  const Band_sharing sharing = options.band_sharing_for(cloud.size());
  auto function = std::make_shared<const Mls_implicit_function_3>(
      cloud, options.mls, sharing.sites_on_request() ? &sharing : nullptr, std::move(sorted));
  release_free_memory();  // the construction's scratch, before the grid is allocated
  watch.lap("fit");
  report.method = Mls_options::method_name(function->options().method);
  report.automatic_method = options.mls.method == Mls_options::Method::automatic;
  report.noise = function->noise().is_noise() ? function->noise().sigma : 0;
  report.noise_growth = function->noise().growth();
  report.normal_disagreement = function->normal_disagreement();
  report.points = cloud.size();
  report.constraints = function->site_count();
  report.dropped_offsets = function->dropped_offsets();
  if (const Rbf_interpolant* rbf = function->rbf()) {
    report.rbf_centres = rbf->centre_count();
    report.rbf_residual = rbf->max_residual();
    report.rbf_accuracy = rbf->accuracy();
    report.rbf_rounds = rbf->rounds();
  }
  report.csrbf_iterations = function->csrbf_iterations();
  report.csrbf_residual = function->csrbf_residual();
  if (const Mpu_function* mpu = function->mpu()) {
    report.mpu_cells = mpu->cell_count();
    report.mpu_sharp_cells = mpu->sharp_cell_count();
    report.mpu_error = mpu->max_error();
    report.mpu_tolerance = mpu->tolerance();
    report.mpu_depth = mpu->depth();
  }
  report.mean_spacing = function->mean_spacing();
  report.diagonal = function->diagonal();
  report.radius = function->radius();
  report.support = function->support_radius();
  report.hole_margin = function->hole_margin();
  return function;
}

std::shared_ptr<Grid_values> sample_stage(const Point_cloud& cloud, const Mls_implicit_function_3& function,
                                          const Reconstruction_options& options, Reconstruction_report& report) {
  options.validate();
  const Scoped_team_size team(options.threads);
  Stopwatch watch(report);
  // The band: every node within the support of an input point gets the full
  // fit, as far as the grid reaches (a spacing and a cell or two beyond the
  // data, grid_for): no closed surface lies farther out.
  const double band = function.support_radius();
  const Grid_3 grid = grid_for(cloud, function, options.grid);
  auto values = std::make_shared<Grid_values>(grid);
  Narrow_band narrow;
  // The region labels first: they alone follow the grid's volume, so a far
  // too fine grid fails before the band is even built.
  if (!options.dense) require_memory(labels_and_front_bytes(*values), grid, cloud, function, options, true);
  require_memory(grid_memory(grid, cloud, function, options.dense, &narrow), grid, cloud, function, options);
  if (options.dense)
    values->allocate_all();
  else
    allocate_narrow_band(*values, narrow, band);
  report.grid_cells = grid.cells;
  report.grid_nodes = grid.node_count();
  report.band_bricks = options.dense ? values->brick_count() : narrow.band.size();
  report.hole_front_bricks = narrow.hole_front.size();
  report.band_nodes = count_nodes_inside(grid, options.dense ? std::vector<std::uint64_t>() : narrow.band, *values);
  report.grid_memory_bytes = values->memory_bytes();
  watch.lap("grid");

  report.evaluations = fill_bricks(*values, narrow.band, function, options, cloud.size(), report);
  report.band_parts = options.band_sharing_for(cloud.size()).parts;
  watch.lap("evaluate");
  // The hole front's zero crossings lie beyond the support too, but they
  // close a hole: no pocket grows into them.
  const Far_field_pockets pockets = remove_far_field_pockets(
      *values, [&](const Point& x) { return function.beyond_support(x); }, 1 << 16, options.threads,
      [&](const Point* xs, std::size_t n, double* out) {  // scattered nodes: one search each, not a cluster's
        for (std::size_t i = 0; i < n; ++i) out[i] = function(xs[i]);
      },
      narrow.hole_front);
  report.far_field_pockets = pockets.pockets;
  values->raise_boundary(float(band));
  watch.lap("far_field");
  return values;
}

namespace {

// What the projection and exact normals ask of the function the grid
// samples: values with gradients, and gradients at clusters of points.
struct Surface_queries {
  Value_and_gradient value_and_gradient;
  Cluster_gradient gradients;
};

Surface_queries queries_of(const Mls_implicit_function_3& function) {
  return {[&function](const Point& x, Vector* g) { return function.value_and_gradient(x, g); },
          [&function](const Point* xs, std::size_t n, Vector* g) { function.evaluate_cluster(xs, n, nullptr, g); }};
}

// The same of the grid a Handle_refit blended: g = (1 − t)·f + t·f′, whose
// gradient is (1 − t)·∇f + t·∇f′ + (f′ − f)·∇t.
Surface_queries blended_queries(const Mls_implicit_function_3& first, const Mls_implicit_function_3& refit,
                                const internal::Handle_refit& region) {
  Surface_queries q;
  q.value_and_gradient = [&](const Point& x, Vector* g) {
    if (!(region.weight(x) > 0)) return first.value_and_gradient(x, g);
    Vector g0, g1;
    const double f0 = first.value_and_gradient(x, g ? &g0 : nullptr);
    const double f1 = refit.value_and_gradient(x, g ? &g1 : nullptr);
    return region.blend(x, f0, f1, g0, g1, g);
  };
  q.gradients = [&](const Point* xs, std::size_t n, Vector* g) {
    std::vector<double> weights(n);
    for (std::size_t i = 0; i < n; ++i) weights[i] = region.weight(xs[i]);
    if (std::none_of(weights.begin(), weights.end(), [](double t) { return t > 0; }))
      return first.evaluate_cluster(xs, n, nullptr, g);  // most clusters lie away from the handles
    std::vector<double> f0(n), f1(n);
    std::vector<Vector> g0(n), g1(n);
    first.evaluate_cluster(xs, n, f0.data(), g0.data());
    refit.evaluate_cluster(xs, n, f1.data(), g1.data());
    for (std::size_t i = 0; i < n; ++i) {
      if (weights[i] > 0)
        region.blend(xs[i], f0[i], f1[i], g0[i], g1[i], &g[i]);
      else
        g[i] = g0[i];
    }
  };
  return q;
}

// Marching cubes, small components, projection and vertex normals: what
// mesh_stage() does before the topology check. `queries` may be null
// when neither the projection nor exact normals need them.
Triangle_mesh surface_stage(const Grid_values& values, const Surface_queries* queries,
                            const Reconstruction_options& options, Reconstruction_report& report) {
  Stopwatch watch(report);
  report_progress(options, "mesh", 0);
  Triangle_mesh mesh = marching_cubes(values, 0.0, options.threads);
  if (mesh.triangles.empty()) {  // an empty mesh is no reconstruction: say why rather than write it
    const Grid_3& grid = values.grid();
    const double cell = std::max({grid.cell_size[0], grid.cell_size[1], grid.cell_size[2]});
    char message[320];
    std::snprintf(message, sizeof message, "no surface came out: f changes sign across no grid edge (cells of %g, "
                  "the data %g across); %s", cell, report.diagonal,
                  4 * cell > report.diagonal ? "the grid is too coarse: raise --resolution or lower --cell-size"
                                             : "check the normals, or try --estimate-normals");
    throw Error(message);
  }
  report.removed_components = remove_small_components(mesh, options.min_component);
  watch.lap("marching_cubes");

  const Grid_3& grid = values.grid();
  if (options.project) {
    const double cell = std::min({grid.cell_size[0], grid.cell_size[1], grid.cell_size[2]});
    project_to_surface(mesh, queries->value_and_gradient, 5, 0.5 * cell, options.threads);
    watch.lap("project");
  }
  if (options.exact_normals) {
    const double brick_size =
        Grid_values::brick * std::max({grid.cell_size[0], grid.cell_size[1], grid.cell_size[2]});
    compute_vertex_normals(mesh, queries->gradients, brick_size, options.threads);
  } else {
    compute_grid_normals(mesh, values, options.threads);
  }
  watch.lap("normals");
  return mesh;
}

void topology_stage(const Triangle_mesh& mesh, const Reconstruction_options& options, Reconstruction_report& report) {
  Stopwatch watch(report);
  report.topology = analyze_topology(mesh, options.threads);
  watch.lap("topology");
}

}  // namespace

Triangle_mesh mesh_stage(const Grid_values& values, const Mls_implicit_function_3& function,
                         const Reconstruction_options& options, Reconstruction_report& report) {
  options.validate();
  const Scoped_team_size team(options.threads);
  const Surface_queries queries = queries_of(function);
  Triangle_mesh mesh = surface_stage(values, &queries, options, report);
  topology_stage(mesh, options, report);
  return mesh;
}

const Point_cloud& clean_stage(const Point_cloud& input, const Reconstruction_options& options,
                               Reconstruction_report& report, Point_cloud& cleaned,
                               std::shared_ptr<const internal::Sorted_points>* sorted_out) {
  const Point_cloud* points = &input;
  Stopwatch watch(report);
  report.merged_duplicates = report.removed_outliers = report.replaced_normals = 0;
  if (count_duplicates(input.points) > 0) {  // copy only a cloud that needs merging
    cleaned = input;
    report.merged_duplicates = merge_duplicate_points(cleaned);
    points = &cleaned;
    if (cleaned.size() < 4)
      throw Error("only " + std::to_string(cleaned.size()) + " distinct points; a surface needs at least 4");
  }
  watch.lap("duplicates");
  options.validate();
  const Scoped_team_size team(options.threads);
  const bool strays = options.replace_stray_normals && points->has_normals();
  if (!options.remove_outliers && !strays) return *points;
  // One kd-tree for both screens and the fit, over the points in the fit's
  // Hilbert order; made again only where outliers went. The screens see
  // the cloud in that order, and what they change goes back to the
  // caller's order.
  auto sorted = std::make_shared<internal::Sorted_points>(points->points, options.mls.neighbour_search);
  const Point_index* index = &sorted->index;
  Point_cloud in_order;  // *points in the index's order, while the screens run
  in_order.points = sorted->index.points();
  in_order.normals = internal::in_order(points->normals, sorted->order);
  in_order.invalid_normals = points->invalid_normals;
  std::unique_ptr<Point_index> unsorted;  // of the cloud the outliers left
  if (options.remove_outliers) {
    // The screen takes its sample from the cloud, in the caller's order, and
    // only distances from the index: the sample does not follow the sort.
    if (may_have_outliers(*points, *index, options.outliers)) {  // copy only a cloud that needs cleaning
      if (points != &cleaned) cleaned = input;
      Outlier_options screened = options.outliers;
      screened.screen_samples = 0;  // the screen has run
      report.removed_outliers = remove_outliers(cleaned, screened);
      if (report.removed_outliers) {
        points = &cleaned;
        sorted.reset();
        in_order = Point_cloud();
        if (strays) index = (unsorted = std::make_unique<Point_index>(points->points)).get();
      }
    }
    watch.lap("outliers");
  }
  if (strays) {
    Stray_normal_options stray = options.stray_normals;
    if (stray.plane_k == 0) stray.plane_k = Normal_estimation_options::auto_k(*index);  // once for both
    const Point_cloud& screened = sorted ? in_order : *points;
    if (may_have_stray_normals(screened, *index, stray)) {  // copy only a cloud that needs it
      if (points != &cleaned) cleaned = input;
      stray.screen_samples = 0;  // the screen has run
      if (sorted) {
        report.replaced_normals = replace_stray_normals(in_order, *index, stray);
        for (std::size_t q = 0; q < sorted->order.size(); ++q) cleaned.normals[sorted->order[q]] = in_order.normals[q];
        cleaned.invalid_normals = in_order.invalid_normals;
      } else {
        report.replaced_normals = replace_stray_normals(cleaned, *index, stray);
      }
      points = &cleaned;
    }
    watch.lap("stray_normals");
  }
  if (sorted_out) *sorted_out = std::move(sorted);
  return *points;
}

namespace {

// The methods whose handles a wider radius closes without losing the
// shape: not rbf and mpu, which have no radius, nor normal MLS and IMLS,
// whose degree-0 fits shrink thin parts as the support grows (hound.off:
// F@1% 0.973 at 6 spacings, 0.927 at 8; constraint MLS 0.9724 and 0.9713).
bool widens_without_shrinking(Mls_options::Method method) {
  using M = Mls_options::Method;
  return method != M::rbf && method != M::mpu && method != M::normal && method != M::imls;
}

// The cells over which a wider fit blends into the first around the
// handles. The fits differ by a fraction of a spacing there, and a wider
// ramp reaches more bricks for nothing: 2, 4 and 8 cells give hound.off
// Chamfer-L1 0.001348, 0.001358 and 0.001373 and daratech's 10-view scan
// 0.0393 and 0.0397 (2 and 8).
constexpr double refit_ramp_cells = 2;

// The stages after clean_stage(), into `result`. What the options do not
// keep goes as soon as no later stage needs it: f before marching cubes
// (unless the projection or exact normals use it), the grid before the
// topology check unless the wider radii may blend into it.
void fit_sample_mesh(const Point_cloud& cloud, const Reconstruction_options& options, Reconstruction& result,
                     std::shared_ptr<const internal::Sorted_points> sorted = nullptr) {
  result.function = fit_stage(cloud, options, result.report, std::move(sorted));
  result.values = sample_stage(cloud, *result.function, options, result.report);
  const Scoped_team_size team(options.threads);
  const bool f_after_the_band = options.keep_function || options.project || options.exact_normals;
  if (!f_after_the_band) result.function.reset();
  release_free_memory();
  const Surface_queries queries = result.function ? queries_of(*result.function) : Surface_queries{};
  result.mesh = surface_stage(*result.values, result.function ? &queries : nullptr, options, result.report);
  // The wider radii may blend into the grid, but only where the mesh has
  // handles: elsewhere it goes before the topology check, as it would
  // without them (the 1M-point sample at 1024: 222 MiB at that peak).
  const bool widens = !options.wider_radii.empty() &&
                      widens_without_shrinking(Mls_options::parse_method(result.report.method)) &&
                      internal::closed_mesh_genus(result.mesh) > 0;
  if (!options.keep_function && !(widens && f_after_the_band)) result.function.reset();
  if (!options.keep_grid && !widens) result.values.reset();
  release_free_memory();
  topology_stage(result.mesh, options, result.report);
}

// Options for a refit at `factor` times `radius`.
Reconstruction_options wider_options(const Reconstruction_options& options, double radius, double factor) {
  Reconstruction_options wider = options;
  wider.mls.radius = Relative_length{Relative_length::Unit::absolute, radius * factor};
  wider.mls.noise_radius = 0;  // the radius above is the noise rule's already
  wider.wider_radii.clear();
  return wider;
}

// Whether a wider run's mesh has fewer handles than `best` without losing
// its closure or gaining components.
bool fewer_handles(const Mesh_topology& run, const Mesh_topology& best) {
  return run.watertight() && run.genus() < best.genus() && run.components <= best.components;
}

// Runs `trial(factor, run)` for each factor in turn, keeping a run into
// `kept` while it has fewer handles than the best so far, stopping at the
// first that has not or at genus 0; each radius tried goes into `trials`.
// A trial that fails (over the memory limit, say) ends the search.
// Returns whether a run was kept.
template <class Trial>
bool search_wider_radii(const std::vector<double>& factors, const Reconstruction_report& first,
                        std::vector<Reconstruction_report::Radius_trial>& trials, Reconstruction& kept,
                        const Trial& trial) {
  bool changed = false;
  for (double factor : factors) {
    Reconstruction run;
    try {
      trial(factor, run);
    } catch (const Cancelled&) {
      throw;
    } catch (const Error&) {
      break;
    }
    trials.push_back({first.radius * factor, run.report.topology.genus(), false});
    if (!fewer_handles(run.report.topology, changed ? kept.report.topology : first.topology)) break;
    kept = std::move(run);
    changed = true;
    if (kept.report.topology.genus() == 0) break;  // no wider run can have fewer handles
  }
  return changed;
}

}  // namespace

bool widen_radius_stage(const Point_cloud& cloud, const Reconstruction_options& options, Reconstruction& result) {
  options.validate();
  result.report.radius_trials.clear();
  result.report.refit_radius = 0;
  result.report.refit_bricks = 0;
  if (options.wider_radii.empty() || !widens_without_shrinking(Mls_options::parse_method(result.report.method)) ||
      !result.report.topology.watertight() || result.report.topology.genus() <= 0)
    return false;
  if (!result.values) throw Error("widen_radius_stage needs the first run's grid (Reconstruction::values)");
  if ((options.project || options.exact_normals) && !result.function)
    throw Error("widen_radius_stage needs the first run's function for the projection or exact normals");
  const Scoped_team_size team(options.threads);
  Stopwatch watch(result.report);  // result.report is assigned to, not replaced: the watch stays on it
  const double radius = result.report.radius;
  std::vector<Reconstruction_report::Radius_trial> trials{{radius, result.report.topology.genus(), false}};
  // The handles a wider support closes are small: a tunnel between two
  // sheets a support or two apart, a hole in a membrane. A mesh whose
  // handles are all larger, the shape's own, is not refitted.
  const internal::Small_handles handles(result.mesh, result.report.support * options.wider_radii.back(),
                                        options.threads);
  result.report.handle_windows = handles.windows().size();
  auto finish = [&](bool changed) {
    watch.lap("wider_radii");
    result.report.radius_trials = std::move(trials);
    return changed;
  };
  if (handles.empty()) return finish(false);

  // First the widest fit around the handles alone, blended into the first
  // fit in place (internal::Handle_refit): only the bricks there are
  // evaluated again, and the rest keeps the first fit's detail, so the
  // blend need not look for the narrowest radius that closes them. The grid
  // holds the blend; what it replaced waits beside it, and goes back
  // unless the blend is kept (also on an error or a cancel).
  const std::shared_ptr<Grid_values> values = result.values;
  const Reconstruction_report first = result.report;
  const Grid_3 grid = values->grid();
  const double cell = std::max({grid.cell_size[0], grid.cell_size[1], grid.cell_size[2]});
  const internal::Handle_refit region(handles, refit_ramp_cells * cell);
  const std::vector<std::uint64_t> keys = region.bricks(*values);
  std::unique_ptr<Grid_values> replaced;  // the first fit's values of the bricks the blend holds
  struct Put_back {
    Grid_values& grid;
    const std::vector<std::uint64_t>& keys;
    std::unique_ptr<Grid_values>& replaced;
    ~Put_back() {
      if (replaced) internal::Handle_refit::swap(grid, *replaced, keys);
    }
  } put_back{*values, keys, replaced};
  const double widest = options.wider_radii.back();
  Reconstruction blended;
  bool blend_helped = false;
  try {
    const Reconstruction_options wider = wider_options(options, radius, widest);
    blended.report = first;
    blended.report.stages.clear();
    Reconstruction_report scratch = first;  // the refit's own fit, sites and tiles
    std::shared_ptr<const Mls_implicit_function_3> refit = fit_stage(cloud, wider, scratch);
    auto blend = std::make_unique<Grid_values>(grid);
    blend->allocate(keys);
    fill_bricks(*blend, keys, *refit, wider, cloud.size(), scratch);
    region.blend(*values, *blend, keys, options.threads);
    internal::Handle_refit::swap(*values, *blend, keys);
    replaced = std::move(blend);
    values->raise_boundary(float(first.support));  // a no-op outside the blend: raised already
    blended.report.refit_radius = refit->radius();
    blended.report.refit_bricks = keys.size();
    if (!result.function) refit.reset();  // nothing asks f′ after the grid: it goes before marching cubes
    const Surface_queries queries =
        result.function ? blended_queries(*result.function, *refit, region) : Surface_queries{};
    result.mesh = {};  // made again from the grid if the blend is not kept: one mesh at a time
    release_free_memory();
    blended.mesh = surface_stage(*values, result.function ? &queries : nullptr, options, blended.report);
    topology_stage(blended.mesh, options, blended.report);
    trials.push_back({radius * widest, blended.report.topology.genus(), true});
    blend_helped = fewer_handles(blended.report.topology, first.topology);
    if (blend_helped) replaced.reset();  // the blend stays
  } catch (const Cancelled&) {
    throw;
  } catch (const Error&) {  // the refit over the memory limit, say: the first run stays
  }
  if (replaced) internal::Handle_refit::swap(*values, *replaced, keys), replaced.reset();
  if (!blend_helped && result.mesh.triangles.empty()) {  // the first mesh again, the same from the same grid
    Reconstruction_report again = first;
    const Surface_queries queries = result.function ? queries_of(*result.function) : Surface_queries{};
    result.mesh = surface_stage(*values, result.function ? &queries : nullptr, options, again);
  }
  // Where the blend closes every handle it is kept, and where it closes
  // none they are the shape's. Where it closes some, the others may lie
  // beyond the windows or need the wider band and sign decisions of a
  // whole run (daratech's scans with the scanner's normals): refit whole.
  if (!blend_helped) return finish(false);
  blended.function = result.function;
  blended.values = values;
  blended.report.stages = std::move(result.report.stages);
  result = std::move(blended);
  if (result.report.topology.genus() == 0) return finish(true);

  // Only the blend's mesh (and what the options keep) waits beside the
  // whole runs, each of which holds its own f and grid.
  std::shared_ptr<Grid_values> blend_values = options.keep_grid ? result.values : nullptr;
  std::shared_ptr<const Mls_implicit_function_3> blend_function = options.keep_function ? result.function : nullptr;
  result.values.reset();
  result.function.reset();
  release_free_memory();
  Reconstruction whole;
  const bool whole_helped =
      search_wider_radii(options.wider_radii, first, trials, whole, [&](double factor, Reconstruction& run) {
        run.report.merged_duplicates = first.merged_duplicates;
        run.report.removed_outliers = first.removed_outliers;
        run.report.replaced_normals = first.replaced_normals;
        run.report.handle_windows = first.handle_windows;
        fit_sample_mesh(cloud, wider_options(options, radius, factor), run);
      });
  if (whole_helped && whole.report.topology.genus() <= result.report.topology.genus()) {
    whole.report.stages = std::move(result.report.stages);
    result = std::move(whole);
  } else {
    result.values = std::move(blend_values);
    result.function = std::move(blend_function);
  }
  return finish(true);
}

Reconstruction reconstruct_surface(const Point_cloud& input, const Reconstruction_options& options) {
  Reconstruction result;
  Point_cloud cleaned;
  std::shared_ptr<const internal::Sorted_points> sorted;
  const Point_cloud& cloud = clean_stage(input, options, result.report, cleaned, &sorted);
  // The fit takes the sorted points over, and frees them with f: the wider
  // radii's refits sort and index again rather than keep them beside the
  // mesh (the 1M-point sample at 1024: 75 MiB more at the peak).
  fit_sample_mesh(cloud, options, result, std::move(sorted));
  widen_radius_stage(cloud, options, result);
  if (!options.keep_function) result.function.reset();
  if (!options.keep_grid) result.values.reset();
  result.report.peak_memory_bytes = peak_memory_bytes();
  report_progress(options, "done", 1);
  return result;
}

}  // namespace mlsurf
