// A site in the support of an evaluation point, as the local fits see it.
#pragma once
#include <cstddef>

namespace mlsurf::internal {

struct Neighbour {
  double u[3];   // (c − x) / s, s the support radius
  double w, g;   // weight, and ∇ₓw = g (x − c)
  double d;      // right-hand side at x: a constraint value, or (x − p)·n
  double dd[3];  // ∂d/∂x: the point's normal for point-based methods, else zero
};

/// RIMLS (Öztireli, Guennebaud, Gross 2009) at the evaluation point from its
/// neighbours' plane distances d and normals dd. sigma_r is in the units of
/// d, sigma_n unitless; iterates until f moves less than `threshold` or
/// `iterations` refits. ∇f (robust weights held constant, as in the paper)
/// into *gradient when not null.
double rimls(const Neighbour* nb, std::size_t n, double s, double sigma_r, double sigma_n, int iterations,
             double threshold, double* gradient);

/// APSS (Guennebaud and Gross 2007): the signed distance from the evaluation
/// point to the algebraic sphere fitted to the neighbours' positions and
/// normals; exact on samples of a sphere, stable in the plane limit. False
/// when the neighbours do not determine a sphere (fewer than two distinct).
bool apss(const Neighbour* nb, std::size_t n, double s, double& distance);

}  // namespace mlsurf::internal
