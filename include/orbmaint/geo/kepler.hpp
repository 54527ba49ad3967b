// orbmaint/geo/kepler.hpp: exact two-body propagation with Lagrange f and g coefficients.
//
// Kepler's equation in the eccentric-anomaly difference dE, written from the state itself so it
// has no singularity at e = 0 (the near-circular GEO case):
//   n dt = dE + (sigma0/sqrt(a)) (1 - cos dE) - (1 - r0/a) sin dE,   sigma0 = r0.v0/sqrt(mu)
//   r  = a + (r0 - a) cos dE + sigma0 sqrt(a) sin dE
//   f  = 1 - (a/r0)(1 - cos dE),          g  = a sigma0/sqrt(mu) (1 - cos dE) + r0 sqrt(a/mu) sin dE
//   fd = -sqrt(mu a)/(r r0) sin dE,       gd = 1 - (a/r)(1 - cos dE)
// solved by Newton's method to round-off. Elliptic orbits only.
#pragma once

#include <cmath>
#include <stdexcept>

#include "orbmaint/geo/elements.hpp"

namespace orbmaint::geo {

inline StateRV kepler_propagate(const StateRV& s0, double dt, double mu = kMuEarth) {
  if (dt == 0.0) return s0;
  const double r0 = s0.r.norm();
  const double a = semi_major_axis(s0, mu);
  if (!(a > 0.0)) throw std::invalid_argument("kepler_propagate: orbit is not elliptic");
  const double sqrt_a = std::sqrt(a), sqrt_mu = std::sqrt(mu);
  const double sigma0 = s0.r.dot(s0.v) / sqrt_mu;
  const double n = sqrt_mu / (a * sqrt_a);
  const double c1 = sigma0 / sqrt_a, c2 = 1.0 - r0 / a;
  const double M = n * dt;
  double dE = M;  // e ~ 0: the mean-anomaly difference is an excellent start
  for (int it = 0; it < 50; ++it) {
    const double s = std::sin(dE), c = std::cos(dE);
    const double F = dE + c1 * (1.0 - c) - c2 * s - M;
    const double dF = 1.0 + c1 * s - c2 * c;
    const double step = F / dF;
    dE -= step;
    if (std::fabs(step) <= 1e-15 * std::fmax(1.0, std::fabs(dE))) break;
  }
  const double s = std::sin(dE), c = std::cos(dE);
  const double r = a + (r0 - a) * c + sigma0 * sqrt_a * s;
  const double f = 1.0 - (a / r0) * (1.0 - c);
  const double g = a * sigma0 / sqrt_mu * (1.0 - c) + r0 * std::sqrt(a / mu) * s;
  const double fd = -std::sqrt(mu * a) / (r * r0) * s;
  const double gd = 1.0 - (a / r) * (1.0 - c);
  return {f * s0.r + g * s0.v, fd * s0.r + gd * s0.v};
}

}  // namespace orbmaint::geo
