// orbmaint/geo/elements.hpp: classical orbital elements <-> ECI state, two-body (Vallado COE2RV/RV2COE).
//
//   p = a(1 - e^2), r = p/(1 + e cos nu), u = omega + nu
//   r_eci = r [cos O cos u - sin O sin u cos i, sin O cos u + cos O sin u cos i, sin u sin i]
//   v_eci = sqrt(mu/p) [-cos O (sin u + e sin w) - sin O cos i (cos u + e cos w),
//                       -sin O (sin u + e sin w) + cos O cos i (cos u + e cos w),
//                        sin i (cos u + e cos w)]
// Angles in radians, lengths in km, mu in km^3/s^2.
#pragma once

#include <cmath>

#include "orbmaint/geo/vec3.hpp"

namespace orbmaint::geo {

inline constexpr double kMuEarth = 398600.4418;        // km^3/s^2
inline constexpr double kOmegaEarth = 7.2921158553e-5;  // rad/s, sidereal rotation rate
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

struct Elements {
  double a, e, i, raan, argp, nu;  // km, -, rad, rad, rad, rad
};

inline StateRV elements_to_state(const Elements& el, double mu = kMuEarth) {
  const double p = el.a * (1.0 - el.e * el.e);
  const double r = p / (1.0 + el.e * std::cos(el.nu));
  const double u = el.argp + el.nu;
  const double cO = std::cos(el.raan), sO = std::sin(el.raan), ci = std::cos(el.i), si = std::sin(el.i);
  const double cu = std::cos(u), su = std::sin(u);
  const double c4 = std::sqrt(mu / p);
  const double c5 = el.e * std::cos(el.argp) + cu;  // cos u + e cos w
  const double c6 = el.e * std::sin(el.argp) + su;  // sin u + e sin w
  return {{r * (cO * cu - sO * su * ci), r * (sO * cu + cO * su * ci), r * su * si},
          {-c4 * (cO * c6 + sO * ci * c5), -c4 * (sO * c6 - cO * ci * c5), c4 * c5 * si}};
}

// Eccentricity vector e = ((v^2 - mu/r) r - (r.v) v)/mu.
inline Vec3 eccentricity_vector(const StateRV& s, double mu = kMuEarth) {
  const double r = norm(s.r);
  return (1.0 / mu) * ((dot(s.v, s.v) - mu / r) * s.r - dot(s.r, s.v) * s.v);
}

// Semi-major axis from the vis-viva energy.
inline double semi_major_axis(const StateRV& s, double mu = kMuEarth) {
  return 1.0 / (2.0 / norm(s.r) - dot(s.v, s.v) / mu);
}

inline double specific_energy(const StateRV& s, double mu = kMuEarth) {
  return 0.5 * dot(s.v, s.v) - mu / norm(s.r);
}

// Back to elements (for round trips); raan, argp, nu in [0, 2 pi).
inline Elements state_to_elements(const StateRV& s, double mu = kMuEarth) {
  const Vec3 h = cross(s.r, s.v);
  const Vec3 n = {-h[1], h[0], 0.0};
  const Vec3 ev = eccentricity_vector(s, mu);
  Elements el{};
  el.a = semi_major_axis(s, mu);
  el.e = norm(ev);
  el.i = std::acos(h[2] / norm(h));
  auto angle = [](double c, double sgn) {
    const double a = std::acos(std::fmax(-1.0, std::fmin(1.0, c)));
    return sgn < 0.0 ? 2.0 * kPi - a : a;
  };
  el.raan = angle(n[0] / norm(n), n[1]);
  el.argp = angle(dot(n, ev) / (norm(n) * el.e), ev[2]);
  el.nu = angle(dot(ev, s.r) / (el.e * norm(s.r)), dot(s.r, s.v));
  return el;
}

}  // namespace orbmaint::geo
