// orbmaint/leo/model.hpp: the planar drag-and-thrust model of Gardner (1994), nondimensional.
//
//   v   = sqrt(rdot^2 + (r*thetadot)^2)          E = v^2/2 - 1/r
//   rho = exp(-beta_bar*(r - 1))                 D = rho*v^2/(2*B_bar)
//   drdot/dt     = r*thetadot^2 - 1/r^2 - D*rdot/(m*v)     + T*sin(alpha)/m        (eq. 50-51)
//   dthetadot/dt = -2*thetadot*rdot/r - D*thetadot/(m*v)   + T*cos(alpha)/(r*m)    (eq. 52-53)
//   dm/dt        = -p_bar*T                                                        (eq. 54)
//
// alpha is the thrust elevation above the local horizontal (transverse) axis. Every expression
// keeps the operation order of the subroutines DRAG and EQN printed in Appendix C, so that the
// legacy law, which shares these functions, reproduces the 1994 program bit for bit.
#pragma once

#include <cmath>

#include "orbmaint/state.hpp"

namespace orbmaint::leo {

// Spacecraft and atmosphere, nondimensional. Defaults are the Appendix D sample (configuration 234).
struct Spacecraft {
  double td = 75.0;              // thrust capability / initial drag D0 (T/D)
  double bbar = 2.403901513e4;   // ballistic coefficient m/(Cd*A) / (rho_b*r_b)
  double pbar = 0.7902309754;    // mass-flow parameter (r_b/t_b)/(g0*Isp)
  double beta_bar = 140.728674;  // r_b / atmospheric scale height
  double alpha_deg = 70.0;       // thrust elevation angle, degrees
};

// Velocity magnitude and drag force at one state (subroutine DRAG).
struct DragPoint {
  double v;
  double drag;
};

inline DragPoint drag_at(const Spacecraft& sc, const State& x) {
  const double v = std::sqrt((x[kRdot] * x[kRdot]) + (x[kR] * x[kThetadot]) * (x[kR] * x[kThetadot]));
  const double rho = std::exp(-sc.beta_bar * (x[kR] - 1.0));
  return {v, rho * v * v / (2.0 * sc.bbar)};
}

// Specific energy, as the main program of Appendix C computes it.
inline double specific_energy(double v, double r) { return (v * v) / 2.0 - (1.0 / r); }

inline double specific_energy(const State& x) {
  const double v = std::sqrt(x[kRdot] * x[kRdot] + (x[kR] * x[kThetadot]) * (x[kR] * x[kThetadot]));
  return specific_energy(v, x[kR]);
}

// Thrust direction, evaluated once per run instead of per call (the values are identical).
struct ThrustAxis {
  double sin_alpha;
  double cos_alpha;
  explicit ThrustAxis(double alpha_deg)
      : sin_alpha(std::sin(alpha_deg * kPi / 180.0)), cos_alpha(std::cos(alpha_deg * kPi / 180.0)) {}
};

// Equations of motion (subroutine EQN) for a given thrust.
inline State derivatives(const Spacecraft& sc, const ThrustAxis& axis, const State& x, const DragPoint& dp,
                         double thrust) {
  const double a = x[kR] * x[kThetadot] * x[kThetadot];
  const double b = 1.0 / (x[kR] * x[kR]);
  const double c = dp.drag * x[kRdot] / (x[kMass] * dp.v);
  const double e = thrust * axis.sin_alpha / x[kMass];
  const double f = 2.0 * x[kThetadot] * x[kRdot] / x[kR];
  const double g = dp.drag * x[kThetadot] / (x[kMass] * dp.v);
  const double h = thrust * axis.cos_alpha / (x[kMass] * x[kR]);
  return {x[kRdot], a - b - c + e, x[kThetadot], -f - g + h, -sc.pbar * thrust};
}

// Sliding-mode thrust: the T that makes dE/dt = 0, from dE/dt = (T*(rdot*sin + r*thetadot*cos) - D*v)/m.
// Returns +infinity when the thrust has no component along the velocity (E cannot be held).
inline double holding_thrust(const ThrustAxis& axis, const State& x, const DragPoint& dp) {
  const double along = x[kRdot] * axis.sin_alpha + x[kR] * x[kThetadot] * axis.cos_alpha;
  return along > 0.0 ? dp.drag * dp.v / along : HUGE_VAL;
}

// Osculating elements as subroutine ORBELMTS computes them, plus the flight-path angle.
struct Elements {
  double sma, ecc, apogee, perigee, period, gamma_rad;
};

// ORBELMTS takes E and v from one state and r and gamma from another in the legacy program;
// the arguments are kept separate so that mixture can be reproduced.
inline Elements orbital_elements(double energy, double r, double v, double gamma_rad) {
  Elements el{};
  el.gamma_rad = gamma_rad;
  const double h = r * v * std::cos(gamma_rad);
  const double prob = 1.0 + 2.0 * energy * h * h;
  el.ecc = std::fabs(prob) < 1.0e-12 ? 0.0 : std::sqrt(prob);
  el.sma = -1.0 / (2.0 * energy);
  el.apogee = el.sma * (1.0 + el.ecc);
  el.perigee = el.sma * (1.0 - el.ecc);
  el.period = 2.0 * kPi * std::pow(el.sma, 1.5);
  return el;
}

inline double flight_path_angle(const State& x) { return std::atan(x[kRdot] / (x[kR] * x[kThetadot])); }

}  // namespace orbmaint::leo
