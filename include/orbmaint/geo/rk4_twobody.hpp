// orbmaint/geo/rk4_twobody.hpp: the document's fixed-step RK4 on r'' = -mu r/|r|^3.
//
// Steps of h seconds on the grid t0 + k h; a step that would pass `t_stop` is shortened to end
// there exactly, so an impulse is inserted at its true epoch and the grid resumes from it.
#pragma once

#include <cmath>

#include "orbmaint/geo/elements.hpp"

namespace orbmaint::geo {

inline StateRV twobody_rhs(const StateRV& s, double mu = kMuEarth) {
  const double r = s.r.norm();
  return {s.v, (-mu / (r * r * r)) * s.r};
}

inline StateRV rk4_step(const StateRV& s, double h, double mu = kMuEarth) {
  auto add = [](const StateRV& x, double c, const StateRV& k) { return StateRV{x.r + c * k.r, x.v + c * k.v}; };
  const StateRV k1 = twobody_rhs(s, mu);                    // k1 = f(x)
  const StateRV k2 = twobody_rhs(add(s, 0.5 * h, k1), mu);  // k2 = f(x + h/2 k1)
  const StateRV k3 = twobody_rhs(add(s, 0.5 * h, k2), mu);  // k3 = f(x + h/2 k2)
  const StateRV k4 = twobody_rhs(add(s, h, k3), mu);        // k4 = f(x + h k3)
  return {s.r + (h / 6.0) * (k1.r + 2.0 * k2.r + 2.0 * k3.r + k4.r),
          s.v + (h / 6.0) * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v)};
}

// Propagates from t0 to t1 (seconds) in steps of h, the last one shortened to land on t1.
template <class OnStep>
StateRV rk4_propagate(StateRV s, double t0, double t1, double h, OnStep&& on_step, double mu = kMuEarth) {
  double t = t0;
  while (t < t1) {
    const double step = std::fmin(h, t1 - t);
    s = rk4_step(s, step, mu);
    t = (step == h) ? t + h : t1;
    on_step(t, s);
  }
  return s;
}

inline StateRV rk4_propagate(const StateRV& s, double t0, double t1, double h, double mu = kMuEarth) {
  return rk4_propagate(
      s, t0, t1, h, [](double, const StateRV&) {}, mu);
}

}  // namespace orbmaint::geo
