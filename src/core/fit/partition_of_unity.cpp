// Multi-level partition of unity: the octree of local fits and their blend.
#include <mlsurf/error.h>
#include <mlsurf/internal/small_ldlt.h>
#include <mlsurf/partition_of_unity.h>
#include <mlsurf/point_index.h>
#include <mlsurf/weights.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mlsurf {

void Mpu_options::validate() const {
  if (!(tolerance.value > 0) || !std::isfinite(tolerance.value)) throw Error("the MPU tolerance must be positive");
  if (min_points < 6) throw Error("the MPU needs at least 6 points per ball (a quadric has 6 coefficients)");
  if (!(ball >= 0.5) || !(ball <= 4)) throw Error("the MPU ball must be 0.5 to 4 cell diagonals");
  if (max_depth < 1 || max_depth > 20) throw Error("the MPU depth must be 1 to 20");
  if (!(sharp_angle >= 0) || !(sharp_angle < 90)) throw Error("the MPU sharp angle must be 0 (off) to below 90 degrees");
}

namespace {

constexpr double pi = 3.14159265358979323846;

Eigen::Vector3d vec(const Point& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d vec(const Vector& v) { return {v.x(), v.y(), v.z()}; }

// A cell's local fit. The bivariate quadric: Q(x) = (x − o)·n − h(u, v),
// (u, v) = ((x − o)·e₁, (x − o)·e₂)/R and h = c₀ + c₁u + c₂v + c₃u² +
// c₄uv + c₅v². The general quadric (`general`): Q(x) = R q(d), d = (x −
// o)/R, q = c₀ + c₁dx + c₂dy + c₃dz + c₄dx² + c₅dy² + c₆dz² + c₇dxdy +
// c₈dxdz + c₉dydz, fitted to q(pᵢ) = 0 and ∇q(pᵢ) = nᵢ, which a sphere or
// a cylinder meets exactly.
//
// At a crease or a corner (`pieces`, Ohtake's sharp features): one height
// function per sheet, Q = max of them where the sheets meet convexly (the
// solid is the intersection of their insides), min where concavely (the
// union), so the fit keeps the edge sharp.
struct Local_fit {
  Eigen::Vector3d o, n, e1, e2;
  double c[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  double R = 1;
  bool general = false;
  std::vector<Local_fit> pieces;
  bool intersection = true;  // of the pieces: max; otherwise min

  double value(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const {
    if (!pieces.empty()) {
      std::size_t chosen = 0;
      double q = pieces[0].value(x, nullptr);
      for (std::size_t k = 1; k < pieces.size(); ++k) {
        const double qk = pieces[k].value(x, nullptr);
        if (intersection ? qk > q : qk < q) q = qk, chosen = k;
      }
      if (gradient) pieces[chosen].value(x, gradient);
      return q;
    }
    if (general) {
      const Eigen::Vector3d d = (x - o) / R;
      if (gradient)
        *gradient = Eigen::Vector3d(c[1] + 2 * c[4] * d.x() + c[7] * d.y() + c[8] * d.z(),
                                    c[2] + 2 * c[5] * d.y() + c[7] * d.x() + c[9] * d.z(),
                                    c[3] + 2 * c[6] * d.z() + c[8] * d.x() + c[9] * d.y());
      return R * (c[0] + c[1] * d.x() + c[2] * d.y() + c[3] * d.z() + c[4] * d.x() * d.x() + c[5] * d.y() * d.y() +
                  c[6] * d.z() * d.z() + c[7] * d.x() * d.y() + c[8] * d.x() * d.z() + c[9] * d.y() * d.z());
    }
    const Eigen::Vector3d d = x - o;
    const double u = d.dot(e1) / R, v = d.dot(e2) / R;
    const double h = c[0] + c[1] * u + c[2] * v + c[3] * u * u + c[4] * u * v + c[5] * v * v;
    if (gradient) {
      const double hu = c[1] + 2 * c[3] * u + c[4] * v, hv = c[2] + c[4] * u + 2 * c[5] * v;
      *gradient = n - (hu * e1 + hv * e2) / R;
    }
    return d.dot(n) - h;
  }
};

// The largest Taubin distance |Q|/‖∇Q‖ of `fit` at the points `near`.
double fitting_error(const Local_fit& fit, const Point_index& index, const std::vector<std::size_t>& near) {
  double error = 0;
  for (std::size_t i : near) {
    Eigen::Vector3d g;
    const double q = fit.value(vec(index.point(i)), &g);
    error = std::max(error, std::abs(q) / std::max(g.norm(), 1e-12));
  }
  return error;
}

// The general quadric through the points and along their normals, with
// weights w; false where the system is singular.
bool fit_general_quadric(const Point_index& index, const std::vector<Vector>& normals,
                         const std::vector<std::size_t>& near, const std::vector<double>& w, Local_fit& fit) {
  Eigen::Matrix<double, 10, 10> M = Eigen::Matrix<double, 10, 10>::Zero();
  Eigen::Matrix<double, 10, 1> rhs = Eigen::Matrix<double, 10, 1>::Zero();
  for (std::size_t q = 0; q < near.size(); ++q) {
    const Eigen::Vector3d d = (vec(index.point(near[q])) - fit.o) / fit.R, n = vec(normals[near[q]]);
    // The value row and the three gradient rows.
    const double rows[4][10] = {
        {1, d.x(), d.y(), d.z(), d.x() * d.x(), d.y() * d.y(), d.z() * d.z(), d.x() * d.y(), d.x() * d.z(), d.y() * d.z()},
        {0, 1, 0, 0, 2 * d.x(), 0, 0, d.y(), d.z(), 0},
        {0, 0, 1, 0, 0, 2 * d.y(), 0, d.x(), 0, d.z()},
        {0, 0, 0, 1, 0, 0, 2 * d.z(), 0, d.x(), d.y()}};
    const double targets[4] = {0, n.x(), n.y(), n.z()};
    for (int r = 0; r < 4; ++r)
      for (int i = 0; i < 10; ++i) {
        rhs[i] += w[q] * rows[r][i] * targets[r];
        for (int j = 0; j <= i; ++j) M(i, j) += w[q] * rows[r][i] * rows[r][j];
      }
  }
  internal::Small_ldlt<10> ldlt;
  if (!ldlt.factor(M, 1e-12)) return false;
  const Eigen::Matrix<double, 10, 1> x = ldlt.solve(rhs);
  if (!x.allFinite()) return false;
  for (int i = 0; i < 10; ++i) fit.c[i] = x[i];
  fit.general = true;
  return true;
}

// The weighted least-squares heights over the plane of `fit` (o, n, e₁, e₂,
// R set), at the highest degree the points carry: a quadric, a plane, or the
// plane through o.
void fit_heights(const Point_index& index, const std::vector<std::size_t>& near, const std::vector<double>& w,
                 Local_fit& fit) {
  const double R = fit.R;
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t q = 0; q < near.size(); ++q) {
    const Eigen::Vector3d d = vec(index.point(near[q])) - fit.o;
    const double u = d.dot(fit.e1) / R, v = d.dot(fit.e2) / R;
    const double b[6] = {1, u, v, u * u, u * v, v * v};
    for (int i = 0; i < 6; ++i) {
      rhs[i] += w[q] * b[i] * d.dot(fit.n);
      for (int j = 0; j <= i; ++j) M(i, j) += w[q] * b[i] * b[j];
    }
  }
  bool solved = false;
  {
    internal::Small_ldlt<6> ldlt;
    if (near.size() >= 6 && ldlt.factor(M, 1e-10)) {
      const Eigen::Matrix<double, 6, 1> x = ldlt.solve(rhs);
      for (int i = 0; i < 6; ++i) fit.c[i] = x[i];
      solved = x.allFinite();
    }
  }
  if (!solved) {
    internal::Small_ldlt<3> ldlt;
    const Eigen::Matrix<double, 3, 3> M3 = M.topLeftCorner<3, 3>();
    if (near.size() >= 3 && ldlt.factor(M3, 1e-10)) {
      const Eigen::Matrix<double, 3, 1> x = ldlt.solve(Eigen::Matrix<double, 3, 1>(rhs.head<3>()));
      for (int i = 0; i < 6; ++i) fit.c[i] = i < 3 ? x[i] : 0;
      solved = x.allFinite();
    }
  }
  if (!solved) {
    for (double& coefficient : fit.c) coefficient = 0;
    fit.c[0] = rhs[0] / M(0, 0);
  }
}

// Ohtake's sharp features: the ball's normals fall into two clusters (a
// crease) or three (a corner) whose means lie at least `sharp_angle` apart;
// each cluster gets its own height function, and the pieces combine by max
// where every pair meets convexly (each cluster's centroid below the
// other's plane) or by min where every pair meets concavely; the pieces
// share the ball's radius fit.R. False where the normals do not cluster so,
// two clusters face more than 150° apart, a cluster has fewer than 6
// points, or the pieces meet both ways.
bool fit_sharp_feature(const Point_index& index, const std::vector<Vector>& normals,
                       const std::vector<std::size_t>& near, const std::vector<double>& w, double sharp_angle,
                       Local_fit& fit) {
  const double separated = std::cos(sharp_angle * pi / 180);
  // Seeds: the normal farthest from the ball's mean, then the one farthest
  // from that; a third where a normal lies far from both clusters' means.
  std::vector<Eigen::Vector3d> means;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t q = 0; q < near.size(); ++q) mean += w[q] * vec(normals[near[q]]);
  const auto farthest_from = [&](const std::vector<Eigen::Vector3d>& from) {
    std::size_t best = 0;
    double lowest = HUGE_VAL;
    for (std::size_t q = 0; q < near.size(); ++q) {
      double nearest = -HUGE_VAL;
      for (const Eigen::Vector3d& m : from) nearest = std::max(nearest, vec(normals[near[q]]).dot(m));
      if (w[q] > 0 && nearest < lowest) lowest = nearest, best = q;
    }
    return std::make_pair(best, lowest);
  };
  means.push_back(vec(normals[near[farthest_from({mean.normalized()}).first]]));
  means.push_back(vec(normals[near[farthest_from({means[0]}).first]]));
  // Cluster means lie within the normals' cone: where its widest pair is
  // narrower than the angle, as in most balls of a smooth shape, no
  // clusters are far enough apart.
  if (!(means[0].dot(means[1]) < separated)) return false;
  std::vector<int> cluster(near.size());
  // Lloyd's steps on the unit normals, first with two clusters, then with a
  // third where some normal lies farther than the angle from both.
  for (int round = 0; round < 2; ++round) {
    for (int step = 0; step < 4; ++step) {
      for (std::size_t q = 0; q < near.size(); ++q) {
        int best = 0;
        for (int k = 1; k < int(means.size()); ++k)
          if (vec(normals[near[q]]).dot(means[std::size_t(k)]) > vec(normals[near[q]]).dot(means[std::size_t(best)])) best = k;
        cluster[q] = best;
      }
      for (Eigen::Vector3d& m : means) m.setZero();
      for (std::size_t q = 0; q < near.size(); ++q) means[std::size_t(cluster[q])] += w[q] * vec(normals[near[q]]);
      for (Eigen::Vector3d& m : means) {
        if (!(m.norm() > 0)) return false;
        m.normalize();
      }
    }
    if (round == 1) break;
    const auto [far, closeness] = farthest_from(means);
    if (!(closeness < separated)) break;
    means.push_back(vec(normals[near[far]]));
  }
  // Sheets facing nearly opposite ways are two sides of a thin part, which
  // splitting separates: no crease of a solid turns by more than 150°.
  const double opposite = std::cos(150 * pi / 180);
  for (std::size_t a = 0; a < means.size(); ++a)
    for (std::size_t b = a + 1; b < means.size(); ++b) {
      const double cosine = means[a].dot(means[b]);
      if (!(cosine < separated) || !(cosine > opposite)) return false;
    }
  // Each cluster's height function over its own plane.
  fit.pieces.assign(means.size(), Local_fit());
  for (std::size_t k = 0; k < means.size(); ++k) {
    std::vector<std::size_t> members;
    std::vector<double> weights;
    Eigen::Vector3d o = Eigen::Vector3d::Zero();
    double total = 0;
    for (std::size_t q = 0; q < near.size(); ++q)
      if (cluster[q] == int(k) && w[q] > 0) {
        members.push_back(near[q]), weights.push_back(w[q]);
        o += w[q] * vec(index.point(near[q])), total += w[q];
      }
    if (members.size() < 6) return false;
    Local_fit& piece = fit.pieces[k];
    piece.o = o / total, piece.n = means[k], piece.R = fit.R;
    piece.e1 = piece.n.unitOrthogonal(), piece.e2 = piece.n.cross(piece.e1);
    fit_heights(index, members, weights, piece);
  }
  bool convex = true, concave = true;
  for (std::size_t a = 0; a < means.size(); ++a)
    for (std::size_t b = 0; b < means.size(); ++b)
      if (a != b) {
        const double side = (fit.pieces[b].o - fit.pieces[a].o).dot(fit.pieces[a].n);
        convex = convex && side < 0, concave = concave && side > 0;
      }
  if (convex == concave) return false;
  fit.intersection = convex;
  return true;
}

}  // namespace

struct Mpu_function::State {
  Mpu_options options;
  double tolerance = 0, reach = 0, max_error = 0;
  int depth = 0;
  std::size_t sharp_cells = 0;
  struct Cell {
    Eigen::Vector3d centre;
    double half = 0;          // half the side
    int children = -1;        // index of the first of eight, or −1 for a leaf
    int fit = -1;             // index into fits, or −1
    double reach = 0;         // the largest ball radius in the subtree (for pruning)
  };
  std::vector<Cell> cells;
  std::vector<Local_fit> fits;

  // The blend at x from the subtree of cell `c`.
  void blend(int c, const Eigen::Vector3d& x, double& sw, double& swq, Eigen::Vector3d* sg, Eigen::Vector3d* swg) const {
    const Cell& cell = cells[std::size_t(c)];
    // Prune: x farther from the cell's box than any ball in it reaches.
    const Eigen::Vector3d d = ((x - cell.centre).cwiseAbs().array() - cell.half).max(0.0).matrix();
    if (d.squaredNorm() >= cell.reach * cell.reach) return;
    if (cell.children >= 0) {
      for (int k = 0; k < 8; ++k) blend(cell.children + k, x, sw, swq, sg, swg);
      return;
    }
    if (cell.fit < 0) return;
    const Local_fit& fit = fits[std::size_t(cell.fit)];
    const double r2 = (x - cell.centre).squaredNorm();
    if (r2 >= fit.R * fit.R) return;
    double w, g;
    wendland_weight(r2, fit.R, w, g);
    Eigen::Vector3d gq;
    const double q = fit.value(x, sg ? &gq : nullptr);
    sw += w, swq += w * q;
    if (sg) {
      const Eigen::Vector3d gw = g * (x - cell.centre);  // ∇w
      *sg += gw;
      *swg += gw * q + w * gq;  // ∇(wQ)
    }
  }
};

namespace {

// The most points a ball may hold for a sharp-feature fit.
constexpr std::size_t sharp_points = 1000;

// What fitting one cell found.
struct Cell_result {
  bool fitted = false;
  bool split = false;
  bool sharp = false;  // the fit is a crease's or a corner's
  double error = 0;
  Local_fit fit;
};

// The bivariate quadric of the points in the ball of the cell (centre,
// half side), grown to min_points where it holds fewer.
Cell_result fit_cell(const Point_index& index, const std::vector<Vector>& normals, const Mpu_options& options,
                     double tolerance, double reach, const Eigen::Vector3d& centre, double half, int depth,
                     std::vector<std::size_t>& near) {
  Cell_result result;
  const Point c(centre.x(), centre.y(), centre.z());
  double R = options.ball * 2 * half * std::sqrt(3.0);
  const double nearest = (vec(index.point(index.nearest(c))) - centre).norm();
  if (nearest > R + reach) return result;  // too far from the data to matter
  index.within_radius(c, R, near);
  bool grown = false;
  if (near.size() < options.min_points) {
    index.k_nearest(c, options.min_points, near);
    double farthest = 0;
    for (std::size_t i : near) farthest = std::max(farthest, (vec(index.point(i)) - centre).norm());
    R = farthest * 1.05;
    grown = true;
  }
  if (grown) {
    // A grown ball does not split, and on a sparse sample it reaches across
    // thin parts: it fits the sheet of the point nearest its centre only,
    // the points whose normals agree with that point's.
    const Eigen::Vector3d towards = vec(normals[near.front()]);
    near.erase(std::remove_if(near.begin(), near.end(), [&](std::size_t i) { return !(vec(normals[i]).dot(towards) > 0); }),
               near.end());
  }
  // Weights, the mean normal and the weighted centroid.
  Eigen::Vector3d mean_normal = Eigen::Vector3d::Zero(), o = Eigen::Vector3d::Zero();
  double total = 0;
  std::vector<double> w(near.size());
  for (std::size_t q = 0; q < near.size(); ++q) {
    const double r2 = (vec(index.point(near[q])) - centre).squaredNorm();
    double slope;
    w[q] = 0;
    if (r2 < R * R) wendland_weight(r2, R, w[q], slope);
    total += w[q];
    mean_normal += w[q] * vec(normals[near[q]]);
    o += w[q] * vec(index.point(near[q]));
  }
  if (!(total > 0) || !(mean_normal.norm() > 1e-6 * total)) {
    result.split = !grown && depth < options.max_depth;
    if (!result.split) {
      // Normals that cancel at the deepest level: the nearest point's plane.
      const std::size_t i = index.nearest(c);
      result.fit.o = vec(index.point(i));
      result.fit.n = vec(normals[i]).normalized();
      result.fit.e1 = result.fit.n.unitOrthogonal(), result.fit.e2 = result.fit.n.cross(result.fit.e1);
      result.fit.R = R;
      result.fitted = true;
    }
    return result;
  }
  Local_fit& fit = result.fit;
  fit.n = mean_normal.normalized();
  fit.o = o / total;
  fit.e1 = fit.n.unitOrthogonal(), fit.e2 = fit.n.cross(fit.e1);
  fit.R = R;
  // Two sheets or a crease in the ball: its normals more than 90° apart.
  bool consistent = true;
  for (std::size_t i : near) consistent = consistent && vec(normals[i]).dot(fit.n) > 0;
  fit_heights(index, near, w, fit);
  result.error = fitting_error(fit, index, near);
  // Where the height function does not fit one sheet, the general quadric
  // may: it keeps a sphere or a cylinder whole instead of splitting it.
  if (consistent && result.error > tolerance && near.size() >= 10) {
    Local_fit general = fit;
    if (fit_general_quadric(index, normals, near, w, general)) {
      const double error = fitting_error(general, index, near);
      if (error <= tolerance && error < 0.01 * result.error) fit = general, result.error = error;
    }
  }
  // Where neither fits, the ball may hold a crease or a corner; tested only
  // in balls of at most sharp_points points: a larger ball with a crease
  // splits down to one anyway, and on a smooth shape the coarse levels' wide
  // balls, whose normals spread far, are where the cluster test over every
  // point cost the most (a sixth of the 1M bunny's build).
  if (options.sharp_angle > 0 && result.error > tolerance && !grown && near.size() <= sharp_points) {
    Local_fit sharp;
    sharp.R = R;
    if (fit_sharp_feature(index, normals, near, w, options.sharp_angle, sharp)) {
      const double error = fitting_error(sharp, index, near);
      if (error <= tolerance) fit = std::move(sharp), result.error = error, consistent = true, result.sharp = true;
    }
  }
  result.split = !grown && depth < options.max_depth && (!consistent || result.error > tolerance);
  result.fitted = !result.split;
  return result;
}

}  // namespace

Mpu_function::Mpu_function(const std::vector<Point>& points, const std::vector<Vector>& normals,
                           const Mpu_options& options, double spacing, double diagonal, double reach,
                           double noise)
    : Mpu_function(Point_index(points), normals, options, spacing, diagonal, reach, noise) {}

Mpu_function::Mpu_function(const Point_index& index, const std::vector<Vector>& normals, const Mpu_options& options,
                           double spacing, double diagonal, double reach, double noise)
    : state_(std::make_unique<State>()) {
  const std::vector<Point>& points = index.points();
  options.validate();
  if (normals.size() != points.size()) throw Error("the MPU needs one normal per point");
  if (points.size() < options.min_points)
    throw Error("the MPU needs at least " + std::to_string(options.min_points) + " points");
  State& s = *state_;
  s.options = options;
  s.tolerance = std::max(options.tolerance.resolve(spacing, diagonal), 4 * noise);
  // On noise a ball averages it only with the points within about 5σ
  // (Normal_estimation_options::auto_k()'s count).
  if (noise > 0 && spacing > 0)
    s.options.min_points = std::max(s.options.min_points,
                                    std::size_t(std::min(25 * pi * std::pow(noise / spacing, 2), 400.0)));
  s.reach = reach;
  Eigen::AlignedBox3d box;
  for (const Point& p : points) box.extend(vec(p));
  State::Cell root;
  root.centre = box.center();
  root.half = 0.5 * box.sizes().maxCoeff() * 1.01 + 1e-12;
  s.cells.push_back(root);
  // Level by level, the cells of a level in parallel; their children are
  // appended in cell order, so the tree is the same at any thread count.
  std::vector<int> level{0};
  for (int depth = 0; !level.empty(); ++depth) {
    std::vector<Cell_result> results(level.size());
    const std::ptrdiff_t count = std::ptrdiff_t(level.size());
#pragma omp parallel
    {
      std::vector<std::size_t> near;
#pragma omp for schedule(dynamic, 16)
      for (std::ptrdiff_t q = 0; q < count; ++q) {
        const State::Cell& cell = s.cells[std::size_t(level[std::size_t(q)])];
        results[std::size_t(q)] = fit_cell(index, normals, s.options, s.tolerance, reach, cell.centre, cell.half, depth, near);
      }
    }
    std::vector<int> next;
    for (std::size_t q = 0; q < level.size(); ++q) {
      const int c = level[q];
      const Cell_result& r = results[q];
      if (r.split) {
        const int first = int(s.cells.size());
        s.cells[std::size_t(c)].children = first;
        const double half = s.cells[std::size_t(c)].half / 2;
        const Eigen::Vector3d centre = s.cells[std::size_t(c)].centre;
        for (int k = 0; k < 8; ++k) {
          State::Cell child;
          child.half = half;
          child.centre = centre + half * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
          s.cells.push_back(child);
          next.push_back(first + k);
        }
      } else if (r.fitted) {
        s.cells[std::size_t(c)].fit = int(s.fits.size());
        s.cells[std::size_t(c)].reach = r.fit.R;
        s.fits.push_back(r.fit);
        s.max_error = std::max(s.max_error, r.error);
        s.sharp_cells += r.sharp;
        s.depth = std::max(s.depth, depth);
      }
    }
    level = std::move(next);
  }
  // Each cell's reach: the largest ball in its subtree, children first.
  for (std::size_t c = s.cells.size(); c-- > 0;) {
    State::Cell& cell = s.cells[c];
    if (cell.children >= 0)
      for (int k = 0; k < 8; ++k) cell.reach = std::max(cell.reach, s.cells[std::size_t(cell.children + k)].reach);
  }
  if (s.fits.empty()) throw Error("the MPU found no cell to fit");
}

Mpu_function::~Mpu_function() = default;
Mpu_function::Mpu_function(Mpu_function&&) noexcept = default;
Mpu_function& Mpu_function::operator=(Mpu_function&&) noexcept = default;

bool Mpu_function::evaluate(const Point& x, double& value, Vector* gradient) const {
  double sw = 0, swq = 0;
  Eigen::Vector3d sg = Eigen::Vector3d::Zero(), swg = Eigen::Vector3d::Zero();
  state_->blend(0, vec(x), sw, swq, gradient ? &sg : nullptr, gradient ? &swg : nullptr);
  if (!(sw > 0)) return false;
  value = swq / sw;
  if (gradient) {
    const Eigen::Vector3d g = (swg - value * sg) / sw;
    *gradient = Vector(g.x(), g.y(), g.z());
  }
  return true;
}

std::size_t Mpu_function::cell_count() const { return state_->fits.size(); }
double Mpu_function::max_error() const { return state_->max_error; }
std::size_t Mpu_function::sharp_cell_count() const { return state_->sharp_cells; }
double Mpu_function::tolerance() const { return state_->tolerance; }
int Mpu_function::depth() const { return state_->depth; }

}  // namespace mlsurf
