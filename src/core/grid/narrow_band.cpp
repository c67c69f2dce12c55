#include <mlsurf/internal/narrow_band.h>

#include <algorithm>
#include <cmath>

namespace mlsurf {

namespace {

constexpr int B = Grid_values::brick;

// Bricks whose nodes can lie within `radius` of some point (ball bounding
// box), in increasing key order. Marked in a flag per brick of the grid (the
// region labels below take an int per brick anyway): sorting the ~20 keys
// each point touches, to drop the duplicates, was most of this stage.
std::vector<std::uint64_t> bricks_near_points(const Grid_3& grid, const std::array<int, 3>& counts,
                                              const std::vector<Point>& points, double radius) {
  auto linear = [&](int i, int j, int k) { return (std::size_t(i) * counts[1] + j) * counts[2] + k; };
  std::vector<char> near(std::size_t(counts[0]) * counts[1] * counts[2], 0);
  const std::ptrdiff_t n = std::ptrdiff_t(points.size());
  // In parallel: threads may set the same flag, to the same value, so the
  // stores are atomic (relaxed) and the flags the same at any team size.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < n; ++q) {
    const Point& p = points[std::size_t(q)];
    const auto g = grid.to_grid(p);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double r = radius / grid.cell_size[a];
      lo[a] = std::clamp(int(std::floor((g[a] - r) / B)), 0, counts[a] - 1);
      hi[a] = std::clamp(int(std::floor((g[a] + r) / B)), 0, counts[a] - 1);
    }
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k) __atomic_store_n(&near[linear(i, j, k)], char(1), __ATOMIC_RELAXED);
  }
  std::vector<std::uint64_t> keys;  // i, then j, then k: increasing key
  for (int i = 0; i < counts[0]; ++i)
    for (int j = 0; j < counts[1]; ++j)
      for (int k = 0; k < counts[2]; ++k)
        if (near[linear(i, j, k)]) keys.push_back(Grid_values::brick_key(i, j, k));
  return keys;
}

// The regions of non-band bricks (6-connected): −1 band, 1.. regions, the
// ones that touch the grid's boundary first (1..outer).
struct Regions {
  std::vector<int> label;  // by Brick_lattice::index
  int outer = 0;
  int count = 0;
};

// Brick coordinates and a linear index over the whole grid's bricks.
struct Brick_lattice {
  std::array<int, 3> n;
  std::size_t total() const { return std::size_t(n[0]) * n[1] * n[2]; }
  std::size_t index(const std::array<int, 3>& b) const { return (std::size_t(b[2]) * n[1] + b[1]) * n[0] + b[0]; }
  bool contains(const std::array<int, 3>& b) const {
    return b[0] >= 0 && b[1] >= 0 && b[2] >= 0 && b[0] < n[0] && b[1] < n[1] && b[2] < n[2];
  }
  bool on_boundary(const std::array<int, 3>& b) const {
    for (int a = 0; a < 3; ++a)
      if (b[a] == 0 || b[a] == n[a] - 1) return true;
    return false;
  }
  template <class Visit>  // visit(neighbour) for the 6 face neighbours inside the grid
  void for_each_face_neighbour(const std::array<int, 3>& b, Visit visit) const {
    for (int a = 0; a < 3; ++a)
      for (int step : {-1, 1}) {
        std::array<int, 3> c = b;
        c[a] += step;
        if (contains(c)) visit(c);
      }
  }
  template <class Visit>  // visit(neighbour) for the 26 neighbours inside the grid
  void for_each_neighbour(const std::array<int, 3>& b, Visit visit) const {
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          const std::array<int, 3> c{b[0] + di, b[1] + dj, b[2] + dk};
          if ((di || dj || dk) && contains(c)) visit(c);
        }
  }
};

Regions label_regions(const Brick_lattice& lattice, const std::vector<std::uint64_t>& band) {
  Regions r;
  r.label.assign(lattice.total(), 0);
  for (std::uint64_t key : band) r.label[lattice.index(Grid_values::decode(key))] = -1;
  std::vector<std::array<int, 3>> stack;
  auto flood = [&](const std::array<int, 3>& start) {
    if (r.label[lattice.index(start)] != 0) return;
    ++r.count;
    stack.push_back(start);
    r.label[lattice.index(start)] = r.count;
    while (!stack.empty()) {
      const auto c = stack.back();
      stack.pop_back();
      lattice.for_each_face_neighbour(c, [&](const std::array<int, 3>& d) {
        int& l = r.label[lattice.index(d)];
        if (l == 0) l = r.count, stack.push_back(d);
      });
    }
  };
  const auto& n = lattice.n;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (lattice.on_boundary({i, j, k})) flood({i, j, k});
  r.outer = r.count;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) flood({i, j, k});
  return r;
}

Point brick_centre(const Grid_3& grid, const std::array<int, 3>& b) {
  return grid.node(long(b[0]) * B + B / 2, long(b[1]) * B + B / 2, long(b[2]) * B + B / 2);
}

// A hole in the sample wider than the band lets the outer region reach into
// the shape, and the inside of the band's surface then meets "outside" (a
// 50k-point bunny sample with one hole of 0.05 diagonals came out as a shell
// one band thick, F@1% 0.72). f closes such a hole beyond the band (the far
// field's tangent planes, cut by the hole cap where they run on), but only
// where it is evaluated. So: the bricks of the outer region on both sides of
// its surface there, found from the band outwards along it (in-bricks,
// in_solid, beside out-bricks or the grid's boundary, and those out-bricks):
// they join the band, get the full evaluation, and cut the leaked inside off
// the outer region. The walk visits only bricks beside the band or beside the
// front, so its cost follows the surfaces, not the volume; the solid is asked
// a layer at a time (in parallel, in_solid's own), and the bricks found do
// not depend on the threads.
std::vector<std::uint64_t> hole_front(const Grid_3& grid, const Brick_lattice& lattice, const Regions& regions,
                                      const std::vector<std::uint64_t>& band, const Solid_test& in_solid) {
  enum : unsigned char { queued = 1, known = 2, inside = 4, front = 8 };
  std::vector<unsigned char> state(lattice.total(), 0);
  auto outer = [&](const std::array<int, 3>& b) {
    const int l = regions.label[lattice.index(b)];
    return l > 0 && l <= regions.outer;
  };
  std::vector<std::array<int, 3>> layer, next, asked;
  auto enqueue = [&](const std::array<int, 3>& c, std::vector<std::array<int, 3>>& into) {
    unsigned char& s = state[lattice.index(c)];
    if (outer(c) && !(s & queued)) s |= queued, into.push_back(c);
  };
  for (std::uint64_t key : band) lattice.for_each_neighbour(Grid_values::decode(key), [&](auto c) { enqueue(c, layer); });
  std::vector<Point> xs;
  std::vector<char> answers;
  auto learn_sides = [&](const std::vector<std::array<int, 3>>& bricks) {
    xs.clear(), asked.clear();
    for (const auto& b : bricks)
      if (!(state[lattice.index(b)] & known)) asked.push_back(b), xs.push_back(brick_centre(grid, b));
    in_solid(xs, answers);
    for (std::size_t q = 0; q < asked.size(); ++q) state[lattice.index(asked[q])] |= known | (answers[q] ? inside : 0);
  };
  std::vector<std::uint64_t> result;
  auto mark = [&](const std::array<int, 3>& b) {
    unsigned char& s = state[lattice.index(b)];
    if (s & front) return;
    s |= front;
    result.push_back(Grid_values::brick_key(b[0], b[1], b[2]));
    lattice.for_each_neighbour(b, [&](auto c) { enqueue(c, next); });
  };
  std::vector<std::array<int, 3>> sides;
  while (!layer.empty()) {
    learn_sides(layer);
    sides.clear();
    for (const auto& b : layer)
      if (state[lattice.index(b)] & inside)
        lattice.for_each_face_neighbour(b, [&](const std::array<int, 3>& c) {
          if (outer(c)) sides.push_back(c);
        });
    learn_sides(sides);
    next.clear();
    for (const auto& b : layer) {
      if (!(state[lattice.index(b)] & inside)) continue;
      bool beside_outside = lattice.on_boundary(b);  // the grid's boundary is outside
      lattice.for_each_face_neighbour(b, [&](const std::array<int, 3>& c) {
        if (!outer(c) || (state[lattice.index(c)] & inside)) return;
        beside_outside = true;
        mark(c);
      });
      if (beside_outside) mark(b);
    }
    std::swap(layer, next);
  }
  std::sort(result.begin(), result.end());
  return result;
}

}  // namespace

Narrow_band build_narrow_band(const Grid_3& grid, const std::vector<Point>& points, double radius,
                              const std::function<double(const Point&)>& far_field, const Solid_test& in_solid) {
  const Brick_lattice lattice{Grid_values(grid).brick_counts()};
  Narrow_band result;
  result.band = bricks_near_points(grid, lattice.n, points, radius);
  Regions regions = label_regions(lattice, result.band);
  if (in_solid) {
    result.hole_front = hole_front(grid, lattice, regions, result.band, in_solid);
    if (!result.hole_front.empty()) {
      std::vector<std::uint64_t> merged(result.band.size() + result.hole_front.size());
      std::merge(result.band.begin(), result.band.end(), result.hole_front.begin(), result.hole_front.end(),
                 merged.begin());
      result.band = std::move(merged);
      regions = label_regions(lattice, result.band);
    }
  }

  // The shell: non-band bricks next to the band (26-neighbourhood).
  std::vector<std::uint64_t> shell;
  for (std::uint64_t key : result.band)
    lattice.for_each_neighbour(Grid_values::decode(key), [&](const std::array<int, 3>& c) {
      if (regions.label[lattice.index(c)] > 0) shell.push_back(Grid_values::brick_key(c[0], c[1], c[2]));
    });
  std::sort(shell.begin(), shell.end());
  shell.erase(std::unique(shell.begin(), shell.end()), shell.end());

  // Enclosed regions vote with the far field at their shell bricks' centres
  // (the far fields in parallel, the votes counted in order).
  std::vector<signed char> vote(shell.size(), 0);
  const std::ptrdiff_t shell_count = std::ptrdiff_t(shell.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t q = 0; q < shell_count; ++q) {
    const auto b = Grid_values::decode(shell[std::size_t(q)]);
    if (regions.label[lattice.index(b)] <= regions.outer) continue;
    vote[std::size_t(q)] = far_field(brick_centre(grid, b)) >= 0 ? 1 : -1;
  }
  std::vector<long> votes(std::size_t(regions.count) + 1, 0);
  for (std::size_t q = 0; q < shell.size(); ++q)
    votes[std::size_t(regions.label[lattice.index(Grid_values::decode(shell[q]))])] += vote[q];
  result.shell = std::move(shell);
  result.shell_sign.reserve(result.shell.size());
  for (std::uint64_t key : result.shell) {
    const int l = regions.label[lattice.index(Grid_values::decode(key))];
    result.shell_sign.push_back(l <= regions.outer || votes[std::size_t(l)] >= 0 ? 1 : -1);
  }
  return result;
}

void allocate_narrow_band(Grid_values& values, const Narrow_band& band, double shell_magnitude) {
  std::vector<std::pair<std::uint64_t, float>> shell;
  shell.reserve(band.shell.size());
  for (std::size_t q = 0; q < band.shell.size(); ++q)
    shell.emplace_back(band.shell[q], float(band.shell_sign[q] * shell_magnitude));
  values.allocate(band.band, shell);
}

}  // namespace mlsurf
