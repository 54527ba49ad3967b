// orbmaint/leo/hybrid.hpp: the single-burn law as a hybrid system: modes, switch functions, rules.
//
// Modes (docs/control-law.md section 3), with r_th = r0 - dr and T_cap = TD * D0:
//   COAST  T = 0.      -> BURN  when r falls to r_th with E < E_th
//                      -> SLIDE when E falls to E_th with r <= r_th
//   BURN   T = T_cap.  -> COAST when E rises to E_th with r > r_th, else -> SLIDE
//   (BURN and SLIDE -> SPENT when m falls to the dry mass; SPENT: T = 0 for the rest of the run)
//   SLIDE  T = T_eq,   the thrust that holds E = E_th: T_eq = D*v / (rdot*sin(alpha) + r*thetadot*cos(alpha))
//                      -> COAST when r rises strictly above r_th
//                      -> BURN  when T_eq would exceed T_cap (the arc cannot be held)
// This is the step -> 0 limit of the 1994 rule ("on while r <= r_th and E <= E_th, off at E >= E_th").
// The propagators (sliding.hpp for the Runge-Kutta and Taylor steppers, src/leo/cvode_sliding.cpp
// for CVODE) locate the crossings and hand them to one HybridRun (run.hpp); which switches a mode
// watches (watch_list) and what a crossing does (on_crossing) are decided here, once.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "orbmaint/leo/model.hpp"
#include "orbmaint/leo/problem.hpp"
#include "orbmaint/leo/result.hpp"

namespace orbmaint::leo {

// spent: coasting with the propellant spent, for good (no switch but the decay floor).
enum class Mode { coast, burn, slide, spent };
inline constexpr int kModeCount = 4;

inline const char* to_string(Mode m) {
  return m == Mode::coast ? "coast" : (m == Mode::burn ? "burn" : (m == Mode::slide ? "slide" : "spent"));
}

namespace detail {

// Switch functions, all evaluated on one state.
enum Switch : int { kSwRadius, kSwEnergy, kSwRdot, kSwSaturation, kSwFloor, kSwPropellant, kSwCount };
using Values = std::array<double, kSwCount>;

// A set of state components (bit i: StateIndex i), for evaluating only part of a dense output.
using Components = unsigned;
inline constexpr Components component(StateIndex i) { return 1u << i; }
inline constexpr Components kAllComponents = (1u << kStateSize) - 1u;

// The components each switch function reads (HybridLeo::switch_value): a loop that needs one
// switch on a dense output evaluates only these. No switch reads theta.
inline constexpr std::array<Components, kSwCount> kSwitchReads{
    component(kR),                                               // radius
    component(kR) | component(kRdot) | component(kThetadot),     // energy (v)
    component(kRdot),                                            // rdot
    component(kR) | component(kRdot) | component(kThetadot),     // saturation (v, along, density)
    component(kR),                                               // floor
    component(kMass)};                                           // propellant
// The components any switch reads.
inline constexpr Components kAnySwitchReads = [] {
  Components c = 0;
  for (Components r : kSwitchReads) c |= r;
  return c;
}();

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

// A switch a mode watches: the switch function and the side of zero that counts as "after it".
struct Watch {
  int sw;
  Crossing c;
};

// The switches each mode watches, listed once: the Runge-Kutta scan (watched() below) and CVODE's
// root functions, directions and masks (src/leo/cvode_sliding.cpp) are both built from this list.
// The decay floor comes first because every mode watches it. rdot is not a switch: both loops
// watch it in every mode, in both directions, to locate the extrema of r.
struct WatchList {
  std::array<Watch, kSwCount> items{};
  int n = 0;
  constexpr const Watch* begin() const { return items.data(); }
  constexpr const Watch* end() const { return items.data() + n; }
};

constexpr WatchList watch_list(Mode m) {
  WatchList l;
  l.items[l.n++] = {kSwFloor, Crossing::down_strict};  // r falls below the floor: the run has decayed
  switch (m) {
    case Mode::coast:
      l.items[l.n++] = {kSwRadius, Crossing::down_incl};  // r falls to r_th
      l.items[l.n++] = {kSwEnergy, Crossing::down_incl};  // E falls to E_th
      break;
    case Mode::burn:
      l.items[l.n++] = {kSwEnergy, Crossing::up_incl};        // E rises to E_th
      l.items[l.n++] = {kSwPropellant, Crossing::down_incl};  // m falls to the dry mass
      break;
    case Mode::slide:
      l.items[l.n++] = {kSwRadius, Crossing::up_strict};        // r rises strictly above r_th
      l.items[l.n++] = {kSwSaturation, Crossing::down_strict};  // T_eq would exceed T_cap
      l.items[l.n++] = {kSwPropellant, Crossing::down_incl};    // m falls to the dry mass
      break;
    case Mode::spent: break;
  }
  return l;
}

// The same list as a table by mode and switch: how `sw` is watched in `m` (none: not at all).
inline constexpr auto kWatchTable = [] {
  std::array<std::array<Crossing, kSwCount>, kModeCount> t{};
  for (Mode m : {Mode::coast, Mode::burn, Mode::slide, Mode::spent})
    for (const Watch& w : watch_list(m)) t[static_cast<int>(m)][w.sw] = w.c;
  return t;
}();

inline Crossing watched(Mode m, int sw) { return kWatchTable[static_cast<int>(m)][sw]; }

class HybridLeo {
 public:
  HybridLeo(const Problem& p, const Options& o)
      : p_(p), o_(o), axis_(p.sc.alpha_deg), r_th_(p.r0 - p.dr), m_limit_(mass_limit(p)) {
    d0_ = drag_at(p.sc, leo::initial_state(p)).drag;
    t_cap_ = p.sc.td * d0_;
  }

  double thrust(Mode m, const State& x, const DragPoint& dp) const {
    if (m == Mode::coast || m == Mode::spent) return 0.0;
    if (m == Mode::burn) return t_cap_;
    return std::min(holding_thrust(axis_, x, dp), t_cap_);
  }

  State rhs(Mode m, const State& x) const {
    const DragPoint dp = drag_at(p_.sc, x);
    return derivatives(p_.sc, axis_, x, dp, thrust(m, x, dp));
  }

  // Switch function `sw` at x, reading only the components kSwitchReads[sw] of x. This is the one
  // expression of each switch: switches() is built from it, so a single value computed on a
  // partly evaluated state is bit for bit the entry switches() gives on the whole state.
  double switch_value(int sw, const State& x) const {
    switch (sw) {
      case kSwRadius: return x[kR] - r_th_;
      case kSwEnergy: {
        const double v = std::sqrt(x[kRdot] * x[kRdot] + (x[kR] * x[kThetadot]) * (x[kR] * x[kThetadot]));
        return specific_energy(v, x[kR]) - p_.eth;
      }
      case kSwRdot: return x[kRdot];
      case kSwSaturation: {  // T_cap*along - D*v, the only switch that needs the density (an exp)
        const DragPoint dp = drag_at(p_.sc, x);
        const double along = x[kRdot] * axis_.sin_alpha + x[kR] * x[kThetadot] * axis_.cos_alpha;
        return t_cap_ * along - dp.drag * dp.v;
      }
      case kSwFloor: return x[kR] - o_.decay_floor;
      default: return x[kMass] - m_limit_;  // kSwPropellant
    }
  }

  // All switch values; with_saturation = false leaves the saturation margin (an exp) 0 for modes
  // that do not watch it.
  Values switches(const State& x, bool with_saturation = true) const {
    return {switch_value(kSwRadius, x),
            switch_value(kSwEnergy, x),
            switch_value(kSwRdot, x),
            with_saturation ? switch_value(kSwSaturation, x) : 0.0,
            switch_value(kSwFloor, x),
            switch_value(kSwPropellant, x)};
  }

  // One series record of a consistent state (every column from x), at time t labelled `orbit`.
  SeriesRecord record(Mode m, const State& x, double orbit, double t) const {
    const DragPoint dp = drag_at(p_.sc, x);
    const double e = specific_energy(dp.v, x[kR]);
    const double gamma = flight_path_angle(x);
    const Elements el = orbital_elements(e, x[kR], dp.v, gamma);
    return {orbit,
            x[kR],
            dp.v,
            p_.m0 - x[kMass],
            e,
            el.sma,
            el.ecc,
            el.apogee,
            el.perigee,
            el.period,
            dp.drag,
            gamma * 180.0 / kPi,
            thrust(m, x, dp),
            p_.sc.pbar * d0_ * t};
  }

  double d0() const { return d0_; }
  double thrust_cap() const { return t_cap_; }
  const Problem& problem() const { return p_; }

 private:
  Problem p_;
  Options o_;
  ThrustAxis axis_;
  double r_th_, m_limit_, d0_ = 0.0, t_cap_ = 0.0;
};

// What a located crossing of switch `sw` does in `mode`, judged on the switch values `g` at the
// crossing (the rules of the banner, shared by every integrator).
enum class Transition { ignore, to_coast, to_burn, to_slide, exhausted, decayed };

inline Transition on_crossing(Mode mode, int sw, const Values& g) {
  if (sw == kSwFloor) return Transition::decayed;
  if (sw == kSwPropellant) return Transition::exhausted;  // watched only while thrusting
  // Whatever crossed, a thrusting mode found at or below its mass limit has run out (a fixed step can
  // carry the state past the mass root while it lands on another switch).
  if ((mode == Mode::burn || mode == Mode::slide) && g[kSwPropellant] <= 0.0) return Transition::exhausted;
  const bool holdable = g[kSwSaturation] >= 0.0;
  switch (mode) {
    case Mode::coast:
      if (sw == kSwRadius) {  // r fell to r_th: the on-condition needs E <= E_th too
        if (!(g[kSwEnergy] <= 0.0)) return Transition::ignore;
        return (g[kSwEnergy] < 0.0 || !holdable) ? Transition::to_burn : Transition::to_slide;
      }
      if (sw == kSwEnergy) {  // E fell to E_th: matters only at or below r_th
        if (!(g[kSwRadius] <= 0.0)) return Transition::ignore;
        return holdable ? Transition::to_slide : Transition::to_burn;
      }
      break;
    case Mode::burn:
      if (sw == kSwEnergy) {  // E reached E_th: off above r_th, else hold it if the thrust can
        if (g[kSwRadius] > 0.0) return Transition::to_coast;
        return holdable ? Transition::to_slide : Transition::ignore;
      }
      break;
    case Mode::slide:
      if (sw == kSwRadius) return Transition::to_coast;
      if (sw == kSwSaturation) return Transition::to_burn;
      break;
    case Mode::spent: break;
  }
  return Transition::ignore;
}

inline Mode target_mode(Transition t) {
  switch (t) {
    case Transition::to_coast: return Mode::coast;
    case Transition::to_burn: return Mode::burn;
    case Transition::exhausted: return Mode::spent;
    default: return Mode::slide;
  }
}

// The mode at the start, by the same on-condition (only dr = 0 starts on the threshold).
inline Mode initial_mode(const Values& g) {
  if (g[kSwRadius] <= 0.0 && g[kSwEnergy] <= 0.0)
    return (g[kSwEnergy] < 0.0 || !(g[kSwSaturation] >= 0.0)) ? Mode::burn : Mode::slide;
  return Mode::coast;
}

// Counts, times and arcs of the modes, written into a Result as the run goes.
class ModeLog {
 public:
  explicit ModeLog(Result& r) : r_(r) {}
  Mode mode() const { return mode_; }
  void change(Mode next, double t) {
    if (mode_ == Mode::burn || mode_ == Mode::slide) {
      r_.thrust_time += t - start_;
      r_.arcs.push_back({start_, t, mode_ == Mode::slide});
    }
    if (mode_ == Mode::slide) r_.slide_time += t - start_;
    if (next == Mode::burn && mode_ == Mode::coast) ++r_.burns;
    if (next == Mode::slide) ++r_.slides;
    mode_ = next;
    start_ = t;
  }
  void close(double t) { change(mode_ == Mode::spent ? Mode::spent : Mode::coast, t); }

 private:
  Result& r_;
  Mode mode_ = Mode::coast;
  double start_ = 0.0;
};

// The end of a run, shared by every propagator: closes the running mode's time and arc and fills
// in the band, the fuel against the FKT, the work counts and the final state (x at t_end).
inline void finish_run(Result& res, ModeLog& log, const Problem& p, const HybridLeo& sys, const State& x, double t_end,
                       long steps, long rhs_evals) {
  res.t_end = t_end;
  log.close(t_end);
  res.actband = res.r_max - res.r_min;
  res.fuel = p.m0 - x[kMass];
  res.fkt_fuel = p.sc.pbar * sys.d0() * t_end;
  res.steps = steps;
  res.rhs_evals = rhs_evals;
  res.final_state = x;
}

}  // namespace detail

}  // namespace orbmaint::leo
