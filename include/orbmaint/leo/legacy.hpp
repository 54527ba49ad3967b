// orbmaint/leo/legacy.hpp: the 1994 program ORBMAINT (Gardner, Appendix C), bit for bit.
//
// What makes it the 1994 algorithm rather than a clean integration (docs/legacy-1994.md section 3):
// - DRAG, the energy, CONTROL and EQN run at every one of the four RK4 stages, so the thruster
//   can switch between stages of one step;
// - CONTROL: thrust that is on stays on until E >= E_th; thrust that is off turns on when
//   r <= r_th and E <= E_th;
// - min/max radius is sampled once per full step, with no interpolation;
// - time accumulates in floating point (h/2 twice per step) and the loop runs while t < t_final,
//   so a 20-orbit run takes 100001 steps;
// - the values recorded after a step mix two states: r, m and gamma are the updated state, while
//   v, E, drag and thrust (and the elements ORBELMTS derives from E and v) are those of the last
//   stage, x0 + h*k3.
// A record is written when the step counter reaches round(PRNT/STEP), then every as many steps.
#pragma once

#include <cmath>

#include "orbmaint/leo/model.hpp"
#include "orbmaint/leo/problem.hpp"
#include "orbmaint/leo/result.hpp"

namespace orbmaint::leo {

inline Result propagate_legacy(const Problem& p, const Options& o) {
  validate(p, o);
  const Spacecraft& sc = p.sc;
  const ThrustAxis axis(sc.alpha_deg);
  const double pi = std::atan(1.0) * 4.0;
  const double t_final = 2.0 * pi * p.orbits;
  const double step = 2.0 * pi * (1.0 / o.steps_per_orbit);
  const double prnt = 2.0 * pi * o.print_interval;
  const long print_every = o.print_interval > 0.0 ? std::lround(prnt / step) : 0;

  State x = initial_state(p);
  double r_min = x[kR], r_max = x[kR];
  const double r_th = p.r0 - p.dr;
  const double d0 = drag_at(sc, x).drag;
  const double thrust_cap = sc.td * d0;

  Result res;
  double t = 0.0, thrust = 0.0, total_fkt = 0.0;
  long kount = 1, thrusting_stages = 0;
  DragPoint dp{};
  double energy = 0.0;
  State saved_x{}, saved_d{};
  do {
    poll_stop(o, res.steps);
    if (res.steps >= o.max_steps) {
      res.status = Status::budget_exhausted;
      break;
    }
    for (int stage = 1; stage <= 4; ++stage) {
      dp = drag_at(sc, x);
      energy = specific_energy(dp.v, x[kR]);
      // CONTROL
      const bool was_on = thrust == thrust_cap;
      if (!was_on) thrust = (x[kR] <= r_th && energy <= p.eth) ? thrust_cap : 0.0;
      if (energy >= p.eth) thrust = 0.0;
      if (!was_on && thrust == thrust_cap && thrust_cap > 0.0) ++res.burns;
      if (thrust > 0.0) ++thrusting_stages;
      const State xd = derivatives(sc, axis, x, dp, thrust);
      ++res.rhs_evals;
      // RK4, one stage per call as in the printed subroutine
      switch (stage) {
        case 1:
          saved_x = x;
          saved_d = xd;
          for (std::size_t i = 0; i < kStateSize; ++i) x[i] = saved_x[i] + 0.5 * step * xd[i];
          t = t + 0.5 * step;
          break;
        case 2:
          for (std::size_t i = 0; i < kStateSize; ++i) {
            saved_d[i] = saved_d[i] + 2.0 * xd[i];
            x[i] = saved_x[i] + 0.5 * step * xd[i];
          }
          break;
        case 3:
          for (std::size_t i = 0; i < kStateSize; ++i) {
            saved_d[i] = saved_d[i] + 2.0 * xd[i];
            x[i] = saved_x[i] + step * xd[i];
          }
          t = t + 0.5 * step;
          break;
        default:
          for (std::size_t i = 0; i < kStateSize; ++i) x[i] = saved_x[i] + step / 6.0 * (saved_d[i] + xd[i]);
          break;
      }
    }
    ++res.steps;
    const double gamma = std::atan(x[kRdot] / (x[kR] * x[kThetadot]));
    const double r = x[kR];
    total_fkt = total_fkt + d0 * sc.pbar * step;
    if (r <= r_min) r_min = r;
    if (r >= r_max) r_max = r;
    if (print_every > 0 && kount >= print_every) {
      const Elements el = orbital_elements(energy, r, dp.v, gamma);
      res.series.push_back({t / (2.0 * pi), r, dp.v, p.m0 - x[kMass], energy, el.sma, el.ecc, el.apogee, el.perigee,
                            el.period, dp.drag, gamma * 180.0 / pi, thrust, total_fkt});
      kount = 0;
    }
    ++kount;
  } while (t < t_final);

  res.r_min = r_min;
  res.r_max = r_max;
  res.actband = r_max - r_min;
  res.fuel = p.m0 - x[kMass];
  res.fkt_fuel = total_fkt;
  res.thrust_time = static_cast<double>(thrusting_stages) / 4.0 * step;
  res.t_end = t;
  res.final_state = x;
  return res;
}

}  // namespace orbmaint::leo
