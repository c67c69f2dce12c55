// The point-based fits RIMLS and APSS, on the sites in support.
#include <mlsurf/internal/support_sites.h>

#include <cmath>
#include <cstddef>

namespace mlsurf::internal {

double rimls(const Support_sites& nb, double s, double sigma_r, double sigma_n, int iterations, double threshold,
             double* gradient) {
  double f = 0, grad[3] = {0, 0, 0};
  for (int iteration = 0; iteration <= iterations; ++iteration) {
    double sum_w = 0, sum_wf = 0, sum_gw[3] = {0, 0, 0}, sum_gwf[3] = {0, 0, 0}, sum_wn[3] = {0, 0, 0};
    for (std::size_t q = 0; q < nb.count; ++q) {
      const double d = nb.d[q], n[3] = {nb.dd[0][q], nb.dd[1][q], nb.dd[2][q]};
      double alpha = 1;
      if (iteration > 0) {  // the first pass is plain IMLS
        const double r = (d - f) / sigma_r;
        double dn2 = 0;
        for (int k = 0; k < 3; ++k) dn2 += (n[k] - grad[k]) * (n[k] - grad[k]);
        alpha = std::exp(-r * r - dn2 / (sigma_n * sigma_n));
      }
      const double w = alpha * nb.w[q];
      sum_w += w, sum_wf += w * d;
      for (int k = 0; k < 3; ++k) {
        const double gw = alpha * nb.g[q] * (-nb.u[k][q] * s);  // ∇w = g (x − c)
        sum_gw[k] += gw, sum_gwf[k] += gw * d, sum_wn[k] += w * n[k];
      }
    }
    if (!(sum_w > 0)) break;  // every neighbour rejected: keep the last estimate
    const double previous = f;
    f = sum_wf / sum_w;
    for (int k = 0; k < 3; ++k) grad[k] = (sum_gwf[k] - f * sum_gw[k] + sum_wn[k]) / sum_w;
    if (iteration > 0 && std::abs(f - previous) < threshold) break;
  }
  if (gradient)
    for (int k = 0; k < 3; ++k) gradient[k] = grad[k];
  return f;
}

bool apss(const Support_sites& nb, double s, double& distance) {
  // Weighted moments in the scaled frame centred on x (x is the origin).
  double W = 0, p[3] = {0, 0, 0}, nrm[3] = {0, 0, 0}, pp = 0, pn = 0;
  for (std::size_t q = 0; q < nb.count; ++q) {
    const double w = nb.w[q], u[3] = {nb.u[0][q], nb.u[1][q], nb.u[2][q]};
    const double n[3] = {nb.dd[0][q], nb.dd[1][q], nb.dd[2][q]};
    W += w;
    for (int k = 0; k < 3; ++k) p[k] += w * u[k], nrm[k] += w * n[k];
    pp += w * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    pn += w * (u[0] * n[0] + u[1] * n[1] + u[2] * n[2]);
  }
  if (!(W > 0)) return false;
  for (int k = 0; k < 3; ++k) p[k] /= W, nrm[k] /= W;
  pp /= W, pn /= W;
  const double p_dot_n = p[0] * nrm[0] + p[1] * nrm[1] + p[2] * nrm[2], p2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
  const double spread = pp - p2;  // weighted variance of the positions
  if (!(spread > 1e-14)) return false;
  // u(y) = u0 + ul·y + uq |y|², with ∇u fitted to the normals (β = ½, as in the paper).
  const double uq = 0.5 * (pn - p_dot_n) / spread;
  double ul[3];
  for (int k = 0; k < 3; ++k) ul[k] = nrm[k] - 2 * uq * p[k];
  const double u0 = -(ul[0] * p[0] + ul[1] * p[1] + ul[2] * p[2]) - uq * pp;
  // Distance from the origin to {u = 0}: 2u / (|∇u| + √(|∇u|² − 4 uq u)),
  // exact for a sphere, u/|∇u| in the plane limit uq → 0.
  const double g = std::sqrt(ul[0] * ul[0] + ul[1] * ul[1] + ul[2] * ul[2]);
  const double root = std::sqrt(std::fmax(0.0, g * g - 4 * uq * u0));
  if (!(g + root > 0)) return false;
  distance = s * 2 * u0 / (g + root);
  return std::isfinite(distance);
}

}  // namespace mlsurf::internal
