// orbmaint/leo/sliding.hpp: the continuous-time single-burn law as a hybrid system with located switches.
//
// Modes (NOTES.md section 3), with r_th = r0 - dr and T_cap = TD * D0:
//   COAST  T = 0.      -> BURN  when r falls to r_th with E < E_th
//                      -> SLIDE when E falls to E_th with r <= r_th
//   BURN   T = T_cap.  -> COAST when E rises to E_th with r > r_th, else -> SLIDE
//   SLIDE  T = T_eq,   the thrust that holds E = E_th: T_eq = D*v / (rdot*sin(alpha) + r*thetadot*cos(alpha))
//                      -> COAST when r rises strictly above r_th
//                      -> BURN  when T_eq would exceed T_cap (the arc cannot be held)
// This is the step -> 0 limit of the 1994 rule ("on while r <= r_th and E <= E_th, off at E >= E_th"),
// which chatters in discrete time. Extrema of r are located as roots of rdot, so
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

#include "orbmaint/leo/model.hpp"
#include "orbmaint/leo/problem.hpp"
#include "orbmaint/leo/result.hpp"
#include "orbmaint/root.hpp"

namespace orbmaint::leo {

enum class Mode { coast, burn, slide };

inline const char* to_string(Mode m) {
  return m == Mode::coast ? "coast" : (m == Mode::burn ? "burn" : "slide");
}

namespace detail {

// Switch functions, all evaluated on one state.
enum Switch : int { kSwRadius, kSwEnergy, kSwRdot, kSwSaturation, kSwFloor, kSwCount };
using Values = std::array<double, kSwCount>;

// Which side of zero counts as "after the switch", including or excluding zero.
enum class Crossing { none, down_incl, down_strict, up_incl, up_strict };

inline bool is_post(Crossing c, double g) {
  switch (c) {
    case Crossing::down_incl: return g <= 0.0;
    case Crossing::down_strict: return g < 0.0;
    case Crossing::up_incl: return g >= 0.0;
    case Crossing::up_strict: return g > 0.0;
    default: return false;
  }
}

// The switch functions a mode watches and in which direction (rdot is handled on its own).
inline Crossing watched(Mode m, int sw) {
  if (sw == kSwFloor) return Crossing::down_strict;
  switch (m) {
    case Mode::coast:
      return (sw == kSwRadius || sw == kSwEnergy) ? Crossing::down_incl : Crossing::none;
    case Mode::burn:
      return sw == kSwEnergy ? Crossing::up_incl : Crossing::none;
    case Mode::slide:
      return sw == kSwRadius ? Crossing::up_strict : (sw == kSwSaturation ? Crossing::down_strict : Crossing::none);
  }
  return Crossing::none;
}

class HybridLeo {
 public:
  HybridLeo(const Problem& p, const Options& o)
      : p_(p), o_(o), axis_(p.sc.alpha_deg), r_th_(p.r0 - p.dr) {
    d0_ = drag_at(p.sc, leo::initial_state(p)).drag;
    t_cap_ = p.sc.td * d0_;
  }

  double thrust(Mode m, const State& x, const DragPoint& dp) const {
    if (m == Mode::coast) return 0.0;
    if (m == Mode::burn) return t_cap_;
    return std::min(holding_thrust(axis_, x, dp), t_cap_);
  }

  State rhs(Mode m, const State& x) const {
    const DragPoint dp = drag_at(p_.sc, x);
    return derivatives(p_.sc, axis_, x, dp, thrust(m, x, dp));
  }

  // All switch values. The saturation margin T_cap*along - D*v is the only one that needs the
  // density (an exp); with_saturation = false leaves it 0 for modes that do not watch it.
  Values switches(const State& x, bool with_saturation = true) const {
    const double v = std::sqrt(x[kRdot] * x[kRdot] + (x[kR] * x[kThetadot]) * (x[kR] * x[kThetadot]));
    double margin = 0.0;
    if (with_saturation) {
      const DragPoint dp = drag_at(p_.sc, x);
      const double along = x[kRdot] * axis_.sin_alpha + x[kR] * x[kThetadot] * axis_.cos_alpha;
      margin = t_cap_ * along - dp.drag * dp.v;
    }
    return {x[kR] - r_th_, specific_energy(v, x[kR]) - p_.eth, x[kRdot], margin, x[kR] - o_.decay_floor};
  }

  bool holdable(const State& x) const { return switches(x)[kSwSaturation] >= 0.0; }

  double r_th() const { return r_th_; }
  double d0() const { return d0_; }
  double thrust_cap() const { return t_cap_; }
  const Problem& problem() const { return p_; }
  const Options& options() const { return o_; }

 private:
  Problem p_;
  Options o_;
  ThrustAxis axis_;
  double r_th_, d0_ = 0.0, t_cap_ = 0.0;
};

}  // namespace detail

template <class Integrator>
Result propagate_sliding(const Problem& p, const Options& o, Integrator& integ, int samples_per_step) {
  using namespace detail;
  validate(p, o);
  const HybridLeo sys(p, o);
  const double t_final = kTwoPi * p.orbits;
  const double pbar_d0 = p.sc.pbar * sys.d0();

  Result res;
  Mode mode = Mode::coast;
  auto f = [&](const State& x) { return sys.rhs(mode, x); };

  State x = initial_state(p);
  res.r_min = res.r_max = x[kR];
  double mode_start = 0.0;
  // Switches that may not fire until seen back on their pre side: the one that fired last, and E
  // on entering COAST (E has just been held at or cut off at E_th and only falls from there, so its
  // round-off sign must not count as "E falls to E_th").
  unsigned disarmed = 0;
  auto disarm = [&](int sw) { disarmed |= 1u << sw; };
  auto is_disarmed = [&](int sw) { return (disarmed >> sw) & 1u; };

  // Mode entry used by every switch: counts burns and slides, keeps thrusting and sliding time.
  auto change_mode = [&](Mode next, double t) {
    if (mode != Mode::coast) {
      res.thrust_time += t - mode_start;
      res.arcs.push_back({mode_start, t, mode == Mode::slide});
    }
    if (mode == Mode::slide) res.slide_time += t - mode_start;
    if (next == Mode::burn && mode == Mode::coast) ++res.burns;
    if (next == Mode::slide) ++res.slides;
    mode = next;
    mode_start = t;
  };
  // Thrust comes on (the 1994 on-condition holds): full thrust below E_th, else hold E_th if possible.
  auto thrust_on = [&](const State& xs, double t) {
    const Values g = sys.switches(xs);
    change_mode(g[kSwEnergy] < 0.0 || !(g[kSwSaturation] >= 0.0) ? Mode::burn : Mode::slide, t);
  };

  {  // Initial mode by the same rule: only dr = 0 starts on the threshold.
    const Values g = sys.switches(x);
    if (g[kSwRadius] <= 0.0 && g[kSwEnergy] <= 0.0) thrust_on(x, 0.0);
  }

  // Series output at fixed times k * print_interval orbits, on the accurate state.
  const double print_dt = kTwoPi * o.print_interval;
  long next_print = 1;
  auto emit_until = [&](double t_upto) {
    if (print_dt <= 0.0) return;
    for (double tk = next_print * print_dt; tk <= t_upto && tk <= t_final * (1 + 1e-15); tk = ++next_print * print_dt) {
      const State xs = (tk <= integ.t0()) ? integ.dense(tk) : integ.advance_to(f, tk);
      const DragPoint dp = drag_at(p.sc, xs);
      const double e = specific_energy(dp.v, xs[kR]);
      const double gamma = flight_path_angle(xs);
      const Elements el = orbital_elements(e, xs[kR], dp.v, gamma);
      res.series.push_back({next_print * o.print_interval, xs[kR], dp.v, p.m0 - xs[kMass], e, el.sma, el.ecc, el.apogee, el.perigee,
                            el.period, dp.drag, gamma * 180.0 / kPi, sys.thrust(mode, xs, dp), pbar_d0 * tk});
    }
  };
  // Switch values for scanning in the current mode (the saturation margin only where watched).
  auto sample = [&](const State& xs) { return sys.switches(xs, mode == Mode::slide); };
  auto note_extremum = [&](double r) {
    res.r_min = std::min(res.r_min, r);
    res.r_max = std::max(res.r_max, r);
  };

  integ.start(f, 0.0, x);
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
        if (sw == kSwFloor) {
          res.status = Status::decayed;
          stop = true;
        } else if (mode == Mode::coast && sw == kSwRadius) {
          if (!(gc[kSwEnergy] <= 0.0)) continue;  // above E_th: the on-condition fails, keep coasting
          thrust_on(xc, tc);
        } else if (mode == Mode::coast && sw == kSwEnergy) {
          if (!(gc[kSwRadius] <= 0.0)) continue;  // above r_th: nothing to do yet
          change_mode(gc[kSwSaturation] >= 0.0 ? Mode::slide : Mode::burn, tc);
        } else if (mode == Mode::burn && sw == kSwEnergy) {
          if (gc[kSwRadius] > 0.0) {
            change_mode(Mode::coast, tc);
          } else if (gc[kSwSaturation] >= 0.0) {
            change_mode(Mode::slide, tc);
          } else {
            continue;  // E reached E_th but cannot be held there: thrust stays on
          }
        } else if (mode == Mode::slide && sw == kSwRadius) {
          change_mode(Mode::coast, tc);
        } else if (mode == Mode::slide && sw == kSwSaturation) {
          change_mode(Mode::burn, tc);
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
        const Bracket br = locate_root(g, [c](double v) { return is_post(c, v); }, ta, ra, tb, rb);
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
      integ.start(f, t_sw, x_sw);
      g_start_valid = false;
    } else {
      emit_until(t1);
      g_start = ga;  // the values at t1: the last piece ended there
      g_start_valid = true;
    }
  }
  if (!stop) res.t_end = integ.t1();
  if (!stop) x = integ.x1();
  note_extremum(x[kR]);
  change_mode(Mode::coast, res.t_end);  // closes the running mode's time and arc
  res.actband = res.r_max - res.r_min;
  res.fuel = p.m0 - x[kMass];
  res.fkt_fuel = pbar_d0 * res.t_end;
  res.steps = integ.steps();
  res.rhs_evals = integ.rhs_evals();
  res.final_state = x;
  return res;
}

}  // namespace orbmaint::leo
