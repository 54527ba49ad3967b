// orbmaint/leo/sliding.hpp: the continuous-time single-burn law on a Runge-Kutta stepper, with
// every switch located on the dense output.
//
// The modes and switch rules are in hybrid.hpp. Extrema of r are located as roots of rdot, so
// ACTBAND = max r - min r (over those, the start and the end) is exact to the integration accuracy.
//
// Event handling on each accepted step: the switch functions are sampled on the dense output;
// the step is first split at a root of rdot (r is monotone on each piece, so a dip below r_th
// inside one step cannot hide two crossings); a crossing is located with locate_root, which lands
// on the post-switch side; the state there comes from a partial step (full method accuracy); the
// function that caused a switch is disarmed until it is seen back on its pre side, so no root fires
// twice. Any integrator with start/step/dense/advance_to/t0/t1/x1 (rk4.hpp, dopri5.hpp) plugs in.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "orbmaint/leo/hybrid.hpp"
#include "orbmaint/root.hpp"

namespace orbmaint::leo {

// An extremum of r is located to this width in time (orbit radians): r is stationary there, so the
// error in r is about |r''| * 1e-18, far below the integration error, and the locator saves the
// last half of its iterations. Switch crossings, where the state's derivative jumps, are located
// to a few ulps.
inline constexpr double kExtremumTimeTol = 1e-9;

template <class Integrator>
Result propagate_sliding(const Problem& p, const Options& o, Integrator& integ, int samples_per_step) {
  using namespace detail;
  validate(p, o);
  const HybridLeo sys(p, o);
  const double t_final = kTwoPi * p.orbits;

  Result res;
  ModeLog log(res);
  Mode mode = Mode::coast;
  auto f = [&](const State& x) { return sys.rhs(mode, x); };
  auto change_mode = [&](Mode next, double t) {
    log.change(next, t);
    mode = next;
  };
  // Integrators that evaluate the model themselves (the Taylor jet) are told the model and the mode.
  if constexpr (requires { integ.bind(sys); }) integ.bind(sys);
  auto restart = [&](double t, const State& xs) {
    if constexpr (requires { integ.set_mode(mode); }) integ.set_mode(mode);
    integ.start(f, t, xs);
    // A thrust arc usually lasts about as long as the one before it of the same kind (they change
    // slowly from orbit to orbit): an integrator that can use it is told, with a margin.
    if constexpr (requires { integ.set_step_hint(0.0); }) {
      double expected = 0.0;
      if (mode != Mode::coast)
        for (auto a = res.arcs.rbegin(); a != res.arcs.rend(); ++a)
          if (a->slide == (mode == Mode::slide)) {
            expected = 1.5 * (a->t_end - a->t_begin);
            break;
          }
      integ.set_step_hint(expected);
    }
  };

  State x = initial_state(p);
  res.r_min = res.r_max = x[kR];
  // Switches that may not fire until seen back on their pre side: the one that fired last, and E
  // on entering COAST (E has just been held at or cut off at E_th and only falls from there, so its
  // round-off sign must not count as "E falls to E_th").
  unsigned disarmed = 0;
  auto disarm = [&](int sw) { disarmed |= 1u << sw; };
  auto is_disarmed = [&](int sw) { return (disarmed >> sw) & 1u; };
  if (const Mode m0 = initial_mode(sys.switches(x)); m0 != Mode::coast) change_mode(m0, 0.0);

  // Series output at fixed times k * print_interval orbits, on the accurate state.
  const double print_dt = kTwoPi * o.print_interval;
  long next_print = 1;
  auto emit_until = [&](double t_upto) {
    if (print_dt <= 0.0) return;
    for (double tk = next_print * print_dt; tk <= t_upto && tk <= t_final * (1 + 1e-15); tk = ++next_print * print_dt) {
      const State xs = (tk <= integ.t0()) ? integ.dense(tk) : integ.advance_to(f, tk);
      res.series.push_back(sys.record(mode, xs, next_print * o.print_interval, tk));
    }
  };
  // Switch values for scanning in the current mode (the saturation margin only where watched).
  auto sample = [&](const State& xs) { return sys.switches(xs, mode == Mode::slide); };
  auto note_extremum = [&](double r) {
    res.r_min = std::min(res.r_min, r);
    res.r_max = std::max(res.r_max, r);
  };

  restart(0.0, x);
  bool stop = false;
  Values g_start{};
  bool g_start_valid = false;
  while (!stop && integ.t1() < t_final) {
    if (integ.steps() >= o.max_steps || res.events >= o.max_events) {
      res.status = Status::budget_exhausted;
      break;
    }
    integ.step(f, t_final);
    const double t0 = integ.t0(), t1 = integ.t1();

    // Scan the step piece by piece, from the switch values at its start (kept from the previous
    // step's end unless the step restarted after a switch).
    double ta = t0;
    if (!g_start_valid) g_start = sample(integ.dense(t0));
    Values ga = g_start;
    bool switched = false;
    double t_sw = t1;
    State x_sw{};

    // Handle one piece [ts, te] on which r is monotone: the earliest accepted switch wins.
    auto scan_piece = [&](double ts, const Values& gs, double te, const Values& ge) {
      struct Candidate {
        int sw;
        double t;
      };
      std::array<Candidate, kSwCount> cand{};
      int n = 0;
      for (int sw = 0; sw < kSwCount; ++sw) {
        const Crossing c = watched(mode, sw);
        if (c == Crossing::none || is_disarmed(sw)) continue;
        if (is_post(c, gs[sw]) || !is_post(c, ge[sw])) continue;
        auto g = [&](double t) { return sample(integ.dense(t))[sw]; };
        const Bracket br = locate_root(g, [c](double v) { return is_post(c, v); }, ts, gs[sw], te, ge[sw]);
        cand[n++] = {sw, br.post};
      }
      for (int i = 1; i < n; ++i)  // at most kSwCount entries: insertion sort by time
        for (int k = i; k > 0 && cand[k].t < cand[k - 1].t; --k) std::swap(cand[k], cand[k - 1]);
      for (int i = 0; i < n; ++i) {
        const int sw = cand[i].sw;
        const Crossing c = watched(mode, sw);
        // The root was found on the dense output; the state comes from a partial step. Where the two
        // differ (by about the local error), move forward until the accurate state is on the post
        // side too: Newton steps with the dense output's slope, then doubling nudges as a fallback.
        double tc = cand[i].t;
        State xc = integ.advance_to(f, tc);
        Values gc = sys.switches(xc);
        if (!is_post(c, gc[sw])) {
          const double d = 1e-3 * (te - ts);
          const double slope = (sample(integ.dense(std::fmin(tc + d, te)))[sw] -
                                sample(integ.dense(std::fmax(tc - d, ts)))[sw]) /
                               (std::fmin(tc + d, te) - std::fmax(tc - d, ts));
          const double tiny = 4.0 * std::numeric_limits<double>::epsilon() * std::fmax(1.0, tc);
          for (int k = 0; k < 3 && !is_post(c, gc[sw]) && slope != 0.0; ++k) {
            const double dt = std::fmax(std::fabs(gc[sw] / slope) * 1.01, tiny);
            if (tc + dt > te) break;
            tc += dt;
            xc = integ.advance_to(f, tc);
            gc = sys.switches(xc);
          }
          for (double nudge = tiny; !is_post(c, gc[sw]) && nudge < 1e-6 && tc + nudge <= te; nudge *= 2.0) {
            tc += nudge;
            xc = integ.advance_to(f, tc);
            gc = sys.switches(xc);
          }
        }
        ++res.events;
        const Transition tr = on_crossing(mode, sw, gc);
        if (tr == Transition::ignore) continue;  // e.g. r at r_th with E above E_th: keep coasting
        if (tr == Transition::decayed) {
          res.status = Status::decayed;
          stop = true;
        } else {
          change_mode(target_mode(tr), tc);
        }
        switched = true;
        t_sw = tc;
        x_sw = xc;
        disarmed = 0;
        disarm(sw);
        if (mode == Mode::coast) disarm(kSwEnergy);
        return true;
      }
      for (int sw = 0; sw < kSwCount; ++sw) {
        if (!is_disarmed(sw)) continue;
        const Crossing c = watched(mode, sw);
        if (c == Crossing::none || !is_post(c, ge[sw])) disarmed &= ~(1u << sw);
      }
      return false;
    };

    for (int j = 1; j <= samples_per_step && !switched; ++j) {
      const double tb = (j == samples_per_step) ? t1 : t0 + (t1 - t0) * j / samples_per_step;
      const Values gb = sample(j == samples_per_step ? integ.x1() : integ.dense(tb));
      const double ra = ga[kSwRdot], rb = gb[kSwRdot];
      if ((ra < 0.0 && rb >= 0.0) || (ra > 0.0 && rb <= 0.0)) {
        // An extremum of r inside: split the piece there.
        const Crossing c = ra < 0.0 ? Crossing::up_incl : Crossing::down_incl;
        auto g = [&](double t) { return integ.dense(t)[kRdot]; };
        const Bracket br = locate_root(g, [c](double v) { return is_post(c, v); }, ta, ra, tb, rb, kExtremumTimeTol);
        const double tm = br.post;
        const State xm = integ.advance_to(f, tm);
        const Values gm = sample(xm);
        if (scan_piece(ta, ga, tm, gm)) break;
        ++res.events;
        note_extremum(xm[kR]);
        if (scan_piece(tm, gm, tb, gb)) break;
      } else if (scan_piece(ta, ga, tb, gb)) {
        break;
      }
      ta = tb;
      ga = gb;
    }

    if (switched) {
      emit_until(t_sw);
      note_extremum(x_sw[kR]);
      x = x_sw;
      if (stop) {
        res.t_end = t_sw;
        break;
      }
      restart(t_sw, x_sw);
      g_start_valid = false;
    } else {
      emit_until(t1);
      g_start = ga;  // the values at t1: the last piece ended there
      g_start_valid = true;
    }
  }
  if (!stop) x = integ.x1();
  note_extremum(x[kR]);
  finish_run(res, log, p, sys, x, stop ? res.t_end : integ.t1(), integ.steps(), integ.rhs_evals());
  return res;
}

}  // namespace orbmaint::leo
