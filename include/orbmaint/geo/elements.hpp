// orbmaint/geo/elements.hpp: classical orbital elements <-> ECI state, two-body (Vallado COE2RV/RV2COE).
//
//   p = a(1 - e^2), r = p/(1 + e cos nu), u = omega + nu
//   r_eci = r [cos O cos u - sin O sin u cos i, sin O cos u + cos O sin u cos i, sin u sin i]
//   v_eci = sqrt(mu/p) [-cos O (sin u + e sin w) - sin O cos i (cos u + e cos w),
//                       -sin O (sin u + e sin w) + cos O cos i (cos u + e cos w),
//                        sin i (cos u + e cos w)]
// Angles in radians, lengths in km, mu in km^3/s^2. Vectors are Eigen's (km, km/s, in the inertial
// frame the elements are given in).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace orbmaint::geo {

inline constexpr double kMuEarth = 398600.4418;         // km^3/s^2
inline constexpr double kOmegaEarth = 7.2921158553e-5;  // rad/s, sidereal rotation rate
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

// Position and velocity.
struct StateRV {
  Eigen::Vector3d r, v;
};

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
  return {Eigen::Vector3d(r * (cO * cu - sO * su * ci), r * (sO * cu + cO * su * ci), r * su * si),
          Eigen::Vector3d(-c4 * (cO * c6 + sO * ci * c5), -c4 * (sO * c6 - cO * ci * c5), c4 * c5 * si)};
}

// Eccentricity vector e = ((v^2 - mu/r) r - (r.v) v)/mu.
inline Eigen::Vector3d eccentricity_vector(const StateRV& s, double mu = kMuEarth) {
  const double r = s.r.norm();
  return (1.0 / mu) * ((s.v.dot(s.v) - mu / r) * s.r - s.r.dot(s.v) * s.v);
}

// Semi-major axis from the vis-viva energy.
inline double semi_major_axis(const StateRV& s, double mu = kMuEarth) {
  return 1.0 / (2.0 / s.r.norm() - s.v.dot(s.v) / mu);
}

inline double specific_energy(const StateRV& s, double mu = kMuEarth) { return 0.5 * s.v.dot(s.v) - mu / s.r.norm(); }

// Back to elements (for round trips); raan, argp, nu in [0, 2 pi).
inline Elements state_to_elements(const StateRV& s, double mu = kMuEarth) {
  const Eigen::Vector3d h = s.r.cross(s.v);
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ().cross(h);  // towards the ascending node
  const Eigen::Vector3d ev = eccentricity_vector(s, mu);
  Elements el{};
  el.a = semi_major_axis(s, mu);
  el.e = ev.norm();
  el.i = std::acos(h.z() / h.norm());
  auto angle = [](double c, double sgn) {
    const double a = std::acos(std::fmax(-1.0, std::fmin(1.0, c)));
    return sgn < 0.0 ? 2.0 * kPi - a : a;
  };
  el.raan = angle(n.x() / n.norm(), n.y());
  el.argp = angle(n.dot(ev) / (n.norm() * el.e), ev.z());
  el.nu = angle(ev.dot(s.r) / (el.e * s.r.norm()), s.r.dot(s.v));
  return el;
}

}  // namespace orbmaint::geo
