// The global RBF and its greedy centre selection.
#include <mlsurf/error.h>
#include <mlsurf/rbf.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/QR>

#include "target_clones.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mlsurf {

void Rbf_options::validate() const {
  if (!(accuracy.value > 0) || !std::isfinite(accuracy.value)) throw Error("the RBF accuracy must be positive");
  if (initial_centres < 5) throw Error("the RBF needs at least 5 initial centres");
  if (max_centres < initial_centres) throw Error("the RBF's centre limit is below its initial centres");
}

Rbf_options::Kernel Rbf_options::parse_kernel(const std::string& name) {
  if (name == "biharmonic") return Kernel::biharmonic;
  if (name == "triharmonic") return Kernel::triharmonic;
  if (name == "thin-plate") return Kernel::thin_plate;
  throw Error("unknown RBF kernel '" + name + "' (biharmonic, triharmonic or thin-plate)");
}

const char* Rbf_options::kernel_name(Kernel kernel) {
  switch (kernel) {
    case Kernel::triharmonic: return "triharmonic";
    case Kernel::thin_plate: return "thin-plate";
    default: return "biharmonic";
  }
}

namespace {

using Kernel = Rbf_options::Kernel;

double phi(Kernel kernel, double r2) {
  switch (kernel) {
    case Kernel::triharmonic: return r2 * std::sqrt(r2);
    case Kernel::thin_plate: return r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0;
    default: return std::sqrt(r2);
  }
}

// The sign that makes ±Q₂ᵀAQ₂ positive definite: (−1)^m for a kernel
// conditionally positive definite of order m (r: 1; r³ and r² log r: 2).
double definite_sign(Kernel kernel) { return kernel == Kernel::biharmonic ? -1.0 : 1.0; }

// Σ_j λ_j φ(‖x − c_j‖) over the centres (one array per coordinate, so the
// loop runs a vector at a time), and Σ_j λ_j φ'(r)/r (x − c_j) into
// gradient[3] when given.
MLSURF_TARGET_CLONES double kernel_sum(Kernel kernel, const double* cx, const double* cy, const double* cz,
                                       const double* lambda, std::size_t n, const double* x, double* gradient) {
  double sum = 0, gx = 0, gy = 0, gz = 0;
  const double x0 = x[0], x1 = x[1], x2 = x[2];
  if (kernel == Kernel::biharmonic && !gradient) {
#pragma omp simd reduction(+ : sum)
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = x0 - cx[j], dy = x1 - cy[j], dz = x2 - cz[j];
      sum += lambda[j] * std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    return sum;
  }
  for (std::size_t j = 0; j < n; ++j) {
    const double dx = x0 - cx[j], dy = x1 - cy[j], dz = x2 - cz[j];
    const double r2 = dx * dx + dy * dy + dz * dz, r = std::sqrt(r2);
    double value, slope;  // φ(r) and φ'(r)/r
    switch (kernel) {
      case Kernel::triharmonic: value = r2 * r, slope = 3 * r; break;
      case Kernel::thin_plate:
        value = r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0;
        slope = r2 > 0 ? std::log(r2) + 1 : 0.0;
        break;
      default: value = r, slope = r > 0 ? 1 / r : 0.0; break;
    }
    sum += lambda[j] * value;
    const double s = lambda[j] * slope;
    gx += s * dx, gy += s * dy, gz += s * dz;
  }
  if (gradient) gradient[0] = gx, gradient[1] = gy, gradient[2] = gz;
  return sum;
}

}  // namespace

struct Rbf_interpolant::State {
  Rbf_options options;
  double accuracy = 0, max_residual = 0;
  int rounds = 0;
  // Positions are mapped to (x − origin) / scale.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double scale = 1;
  std::vector<double> cx, cy, cz, lambda;
  double polynomial[4] = {0, 0, 0, 0};  // a, b

  Eigen::Vector3d local(const Point& p) const {
    return (Eigen::Vector3d(p.x(), p.y(), p.z()) - origin) / scale;
  }
  // s at a local position; ∇s (local) into gradient[3] when given.
  double at(const Eigen::Vector3d& u, double* gradient) const {
    double s = kernel_sum(options.kernel, cx.data(), cy.data(), cz.data(), lambda.data(), lambda.size(), u.data(),
                          gradient);
    s += polynomial[0] + polynomial[1] * u.x() + polynomial[2] * u.y() + polynomial[3] * u.z();
    if (gradient)
      for (int k = 0; k < 3; ++k) gradient[k] += polynomial[1 + k];
    return s;
  }
  // Fits λ and the polynomial to the values at `centres` (local positions).
  void fit(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& values);
};

void Rbf_interpolant::State::fit(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& values) {
  const Eigen::Index n = Eigen::Index(centres.size()), m = n - 4;
  Eigen::MatrixXd A(n, n);
#pragma omp parallel for schedule(dynamic, 16)
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) A(i, j) = phi(options.kernel, (centres[i] - centres[j]).squaredNorm());
  Eigen::MatrixXd P(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) P.row(i) << 1, centres[i].x(), centres[i].y(), centres[i].z();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(P);
  const Eigen::MatrixXd R = qr.matrixQR().topLeftCorner(4, 4).triangularView<Eigen::Upper>();
  for (int k = 0; k < 4; ++k)
    if (!(std::abs(R(k, k)) > 1e-10 * std::abs(R(0, 0))))
      throw Error("the RBF's centres lie on a plane; a degree-1 polynomial is not determined by them");
  const Eigen::Map<const Eigen::VectorXd> d(values.data(), n);
  // A becomes QᵀAQ in place; its trailing block is Q₂ᵀAQ₂.
  A.applyOnTheLeft(qr.householderQ().adjoint());
  A.applyOnTheRight(qr.householderQ());
  const double sign = definite_sign(options.kernel);
  const Eigen::VectorXd e = qr.householderQ().adjoint() * d;
  Eigen::MatrixXd K = sign * A.bottomRightCorner(m, m);
  A.resize(0, 0);
  Eigen::VectorXd mu;
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() == Eigen::Success) {
    mu = llt.solve(sign * e.tail(m));
  } else {  // numerically semi-definite: a pivoted factorisation
    Eigen::LDLT<Eigen::MatrixXd> ldlt(K);
    if (ldlt.info() != Eigen::Success) throw Error("the RBF system is singular: centres too close together");
    mu = ldlt.solve(sign * e.tail(m));
  }
  K.resize(0, 0);
  Eigen::VectorXd padded = Eigen::VectorXd::Zero(n);
  padded.tail(m) = mu;
  const Eigen::VectorXd l = qr.householderQ() * padded;  // λ = Q₂μ
  cx.resize(std::size_t(n)), cy.resize(std::size_t(n)), cz.resize(std::size_t(n)), lambda.resize(std::size_t(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    cx[std::size_t(i)] = centres[i].x(), cy[std::size_t(i)] = centres[i].y(), cz[std::size_t(i)] = centres[i].z();
    lambda[std::size_t(i)] = l[i];
  }
  // R c = Q₁ᵀ(d − Aλ), Aλ summed afresh (A is gone: two n × n matrices
  // at most, not three).
  Eigen::VectorXd rest(n);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < n; ++i)
    rest[i] = d[i] - kernel_sum(options.kernel, cx.data(), cy.data(), cz.data(), lambda.data(), lambda.size(),
                                centres[i].data(), nullptr);
  rest = qr.householderQ().adjoint() * rest;
  const Eigen::Vector4d c = R.triangularView<Eigen::Upper>().solve(rest.head(4));
  if (!l.allFinite() || !c.allFinite()) throw Error("the RBF fit is not finite: centres too close together");
  for (int k = 0; k < 4; ++k) polynomial[k] = c[k];
}

Rbf_interpolant::Rbf_interpolant(const std::vector<Point>& positions, const std::vector<double>& values,
                                 const Rbf_options& options, double spacing, double diagonal)
    : state_(std::make_unique<State>()) {
  options.validate();
  if (positions.size() != values.size()) throw Error("the RBF needs one value per position");
  if (positions.size() < 5) throw Error("the RBF needs at least 5 positions");
  State& s = *state_;
  s.options = options;
  s.accuracy = options.accuracy.resolve(spacing, diagonal);
  Eigen::AlignedBox3d box;
  for (const Point& p : positions) box.extend(Eigen::Vector3d(p.x(), p.y(), p.z()));
  s.origin = box.center();
  s.scale = std::max(box.diagonal().norm() / 2, 1e-300);
  const std::size_t count = positions.size();
  std::vector<Eigen::Vector3d> local(count);
  for (std::size_t i = 0; i < count; ++i) local[i] = s.local(positions[i]);

  // The first centres: runs of three consecutive positions (a point and its
  // two offsets, in Constraint_set's order) at even strides.
  std::vector<char> is_centre(count, 0);
  std::vector<std::size_t> chosen;
  if (count <= options.initial_centres) {
    chosen.resize(count);
    std::iota(chosen.begin(), chosen.end(), std::size_t(0));
  } else {
    const std::size_t runs = options.initial_centres / 3;
    for (std::size_t k = 0; k < runs; ++k) {
      const std::size_t start = k * (count - 3) / std::max<std::size_t>(runs - 1, 1);
      for (std::size_t q = start; q < start + 3; ++q) chosen.push_back(q);
    }
  }
  for (std::size_t i : chosen) is_centre[i] = 1;
  std::vector<double> residual(count);
  for (;;) {
    std::vector<Eigen::Vector3d> centres;
    std::vector<double> centre_values;
    for (std::size_t i = 0; i < count; ++i)
      if (is_centre[i]) centres.push_back(local[i]), centre_values.push_back(values[i]);
    s.fit(centres, centre_values);
    ++s.rounds;
    const std::ptrdiff_t total = std::ptrdiff_t(count);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t i = 0; i < total; ++i)
      residual[std::size_t(i)] = std::abs(s.at(local[std::size_t(i)], nullptr) - values[std::size_t(i)]);
    s.max_residual = *std::max_element(residual.begin(), residual.end());
    if (s.max_residual <= s.accuracy || centres.size() >= std::min(options.max_centres, count)) break;
    // Add as many centres as there are (the system doubles each round,
    // within the limit): in each of that many runs of consecutive
    // constraints, the worst fitted one above the accuracy, or every one
    // above it where they are fewer. The runs spread the new centres over the
    // surface (the constraints come in the points' spatial order); the worst
    // ones overall crowd where the fit is hardest and leave the rest of the
    // surface as it was.
    std::vector<std::size_t> above;
    for (std::size_t i = 0; i < count; ++i)
      if (!is_centre[i] && residual[i] > s.accuracy) above.push_back(i);
    const std::size_t room = std::min(options.max_centres, count) - centres.size();
    const std::size_t add = std::min(std::max<std::size_t>(centres.size(), 100), room);
    if (above.empty() || add == 0) break;
    if (above.size() <= add) {
      for (std::size_t i : above) is_centre[i] = 1;
      continue;
    }
    for (std::size_t run = 0; run < add; ++run) {
      const std::size_t begin = run * count / add, end = (run + 1) * count / add;
      std::size_t worst = count;
      for (std::size_t i = begin; i < end; ++i)
        if (!is_centre[i] && residual[i] > s.accuracy && (worst == count || residual[i] > residual[worst])) worst = i;
      if (worst < count) is_centre[worst] = 1;
    }
  }
}

Rbf_interpolant::~Rbf_interpolant() = default;
Rbf_interpolant::Rbf_interpolant(Rbf_interpolant&&) noexcept = default;
Rbf_interpolant& Rbf_interpolant::operator=(Rbf_interpolant&&) noexcept = default;

double Rbf_interpolant::value(const Point& x, Vector* gradient) const {
  double g[3];
  const double v = state_->at(state_->local(x), gradient ? g : nullptr);
  if (gradient) *gradient = Vector(g[0], g[1], g[2]) / state_->scale;
  return v;
}

std::size_t Rbf_interpolant::centre_count() const { return state_->lambda.size(); }
double Rbf_interpolant::max_residual() const { return state_->max_residual; }
double Rbf_interpolant::accuracy() const { return state_->accuracy; }
int Rbf_interpolant::rounds() const { return state_->rounds; }

}  // namespace mlsurf
