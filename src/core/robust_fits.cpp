// The point-based fits RIMLS and APSS, on the gathered neighbourhood.
#include "neighbour.h"

#include <cmath>
#include <cstddef>

namespace mlsurf::internal {

double rimls(const Neighbour* nb, std::size_t n, double s, double sigma_r, double sigma_n, int iterations,
             double threshold, double* gradient) {
  double f = 0, grad[3] = {0, 0, 0};
  for (int iteration = 0; iteration <= iterations; ++iteration) {
    double sum_w = 0, sum_wf = 0, sum_gw[3] = {0, 0, 0}, sum_gwf[3] = {0, 0, 0}, sum_wn[3] = {0, 0, 0};
    for (std::size_t q = 0; q < n; ++q) {
      const Neighbour& p = nb[q];
      double alpha = 1;
      if (iteration > 0) {  // the first pass is plain IMLS
        const double r = (p.d - f) / sigma_r;
        double dn2 = 0;
        for (int k = 0; k < 3; ++k) dn2 += (p.dd[k] - grad[k]) * (p.dd[k] - grad[k]);
        alpha = std::exp(-r * r - dn2 / (sigma_n * sigma_n));
      }
      const double w = alpha * p.w;
      sum_w += w, sum_wf += w * p.d;
      for (int k = 0; k < 3; ++k) {
        const double gw = alpha * p.g * (-p.u[k] * s);  // ∇w = g (x − c)
        sum_gw[k] += gw, sum_gwf[k] += gw * p.d, sum_wn[k] += w * p.dd[k];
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

bool apss(const Neighbour* nb, std::size_t n, double s, double& distance) {
  // Weighted moments in the scaled frame centred on x (x is the origin).
  double W = 0, p[3] = {0, 0, 0}, nrm[3] = {0, 0, 0}, pp = 0, pn = 0;
  for (std::size_t q = 0; q < n; ++q) {
    const Neighbour& c = nb[q];
    const double w = c.w;
    W += w;
    for (int k = 0; k < 3; ++k) p[k] += w * c.u[k], nrm[k] += w * c.dd[k];
    pp += w * (c.u[0] * c.u[0] + c.u[1] * c.u[1] + c.u[2] * c.u[2]);
    pn += w * (c.u[0] * c.dd[0] + c.u[1] * c.dd[1] + c.u[2] * c.dd[2]);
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
