// orbmaint/leo/run.hpp: one run of the hybrid law, whatever integrates it.
//
// HybridRun holds everything about a run that does not depend on the integrator: the model, the
// current mode and its log, the Result being filled in, the extrema of r, the print schedule of
// the series, the horizons, the settle detection and what a located crossing does to the run. The Runge-Kutta/Taylor loop
// (sliding.hpp) and the CVODE loop (src/leo/cvode_sliding.cpp) only find the times; both hand
// them to the same HybridRun, so the two cannot drift apart.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

#include "orbmaint/leo/decision_margin.hpp"
#include "orbmaint/leo/hybrid.hpp"

namespace orbmaint::leo::detail {

// Guarding a switch from firing twice. A switch lands on the post side of its root, where the
// function that fired (and, on entering COAST, E, which has just been held at or cut off at E_th
// and only falls from there) sits within round-off of zero: its sign there must not count as a new
// crossing. The two loops need different guards because they see the functions differently.
//
// The Runge-Kutta/Taylor loop samples the functions itself, so it can keep a switch disarmed until
// it has seen the function back on its pre side (a fired switch cannot cross again before that).
class PreSideGuard {
 public:
  bool blocks(int sw) const { return (disarmed_ >> sw) & 1u; }
  // `sw` fired and the run is now in mode `now`.
  void fired(int sw, Mode now) {
    disarmed_ = 1u << sw;
    if (now == Mode::coast) disarmed_ |= 1u << kSwEnergy;
  }
  // The values g at the end of a scanned piece in mode m: a disarmed switch seen on its pre side
  // (or no longer watched) is armed again.
  void seen(Mode m, const Values& g) {
    for (unsigned d = disarmed_; d != 0; d &= d - 1) {  // the disarmed switches only, in order
      const int sw = std::countr_zero(d);
      const Crossing c = watched(m, sw);
      if (c == Crossing::none || !is_post(c, g[sw])) disarmed_ &= ~(1u << sw);
    }
  }

 private:
  unsigned disarmed_ = 0;
};

// CVODE finds the roots itself and stops with "root found at and very near t" when a root function
// is exactly zero where it restarts, so "armed but ignored while on the post side" cannot be told to
// it: the switch that has just fired (`resting`) is left out of the root functions until the
// trajectory has moved on (kCvodeSettleTime, far shorter than the half orbit before it can cross
// again), and COAST watches "E falls to E_th" only before the first thrust arc and only if E started
// above E_th (after BURN or SLIDE the energy leaves E_th downward and cannot come back to it in
// COAST). Whether CVODE watches listed switch `sw` of mode m now:
inline constexpr double kCvodeSettleTime = 1e-6 * kTwoPi;
inline bool cvode_watches(Mode m, int sw, int resting, bool energy_above_at_start, bool any_arc) {
  if (sw == resting) return false;
  if (m == Mode::coast && sw == kSwEnergy) return energy_above_at_start && !any_arc;
  return true;
}

class HybridRun {
 public:
  HybridRun(const Problem& p, const Options& o)
      : p_((validate(p, o), p)),
        o_(o),
        sys_(p, o),
        log_(res_),
        t_final_(kTwoPi * p.orbits),
        print_dt_(kTwoPi * o.print_interval),
        x0_(initial_state(p)),
        settle_window_(o.until_settled && o.settle_window == 0.0 ? kDefaultSettleWindow : o.settle_window) {
    res_.r_min = res_.r_max = x0_[kR];
    grown_at(x0_, 0.0);
    margin_.start(sys_.switches(x0_));
    if (const Mode m0 = initial_mode(sys_.switches(x0_)); m0 != Mode::coast) log_.change(m0, 0.0);
  }
  HybridRun(const HybridRun&) = delete;
  HybridRun& operator=(const HybridRun&) = delete;

  const HybridLeo& system() const { return sys_; }
  const Options& options() const { return o_; }
  const Result& result() const { return res_; }
  Mode mode() const { return log_.mode(); }
  double t_final() const { return t_final_; }
  const State& initial() const { return x0_; }

  // The right-hand side and the switch values for scanning, in the current mode (the saturation
  // margin, the one value that costs an exp, only where it is watched).
  State rhs(const State& x) const { return sys_.rhs(mode(), x); }
  Values sample(const State& x) const { return sys_.switches(x, mode() == Mode::slide); }
  // Entry `sw` of sample(x) alone, reading only the components kSwitchReads[sw] of x.
  double sample(int sw, const State& x) const {
    return sw == kSwSaturation && mode() != Mode::slide ? 0.0 : sys_.switch_value(sw, x);
  }

  // Budgets. The step budget is the integrator's; the event budget is the run's.
  bool events_exhausted() const { return res_.events >= o_.max_events; }
  void out_of_budget() { res_.status = Status::budget_exhausted; }
  void count_event() { ++res_.events; }

  // A located extremum of r at time t (or any state the run passes through on record: switches, the
  // end). It may grow the band envelope by more than kSettleTolerance (see settled()).
  void note_extremum(const State& x, double t) {
    const double r = x[kR];
    res_.r_min = std::min(res_.r_min, r);
    res_.r_max = std::max(res_.r_max, r);
    if (res_.r_max > grow_r_max_ * (1.0 + kSettleTolerance) || res_.r_min < grow_r_min_ * (1.0 - kSettleTolerance))
      grown_at(x, t);
  }

  // Settled at t: the envelope has not grown for the settle window (never, without one).
  bool settled(double t) const { return settle_window_ > 0.0 && t - t_grown_ >= kTwoPi * settle_window_; }
  // The run may stop at t: until_settled asked for, settled, and every horizon answered.
  bool done_settling(double t) const { return o_.until_settled && settled(t) && next_horizon_ == o_.horizons.size(); }

  // Horizons: the run over [0, h] for each h of Options::horizons. pass(t, state_at) is called before
  // anything at time t goes on record (an extremum, a switch, the end of a step), so a horizon's
  // values hold only what happened up to it; state_at(h) gives the state at h.
  double next_horizon_time() const {
    return next_horizon_ < o_.horizons.size() ? kTwoPi * o_.horizons[next_horizon_] : HUGE_VAL;
  }
  template <class StateAt>
  void pass(double t, StateAt&& state_at) {
    for (double th = next_horizon_time(); th <= t; th = next_horizon_time()) {
      const State x = state_at(th);
      HorizonResult h;
      h.orbits = o_.horizons[next_horizon_++];
      h.r_min = std::min(res_.r_min, x[kR]);
      h.r_max = std::max(res_.r_max, x[kR]);
      h.actband = h.r_max - h.r_min;
      h.fuel = p_.m0 - x[kMass];
      h.burns = res_.burns;
      h.slides = res_.slides;
      h.status = res_.status;
      h.decision_margin = margin_tracked_ ? margin_.value() : std::nan("");
      res_.horizons.push_back(h);
    }
  }

  // The series is printed at k * print_interval orbits, k = 1, 2, ..., on the accurate state.
  bool printing() const { return print_dt_ > 0.0; }
  double next_print_time() const { return next_print_ * print_dt_; }
  void print(const State& x, double t) {
    res_.series.push_back(sys_.record(mode(), x, next_print_ * o_.print_interval, t));
    ++next_print_;
  }
  // Every record due up to t_upto (and not past the end), with state_at(t) the state at t.
  template <class StateAt>
  void print_through(double t_upto, StateAt&& state_at) {
    if (!printing()) return;
    for (double tk = next_print_time(); tk <= t_upto && tk <= t_final_ * (1 + 1e-15); tk = next_print_time())
      print(state_at(tk), tk);
  }

  // What a crossing of `sw` in the current mode does, judged on the switch values g there (the
  // rules of hybrid.hpp), and the run taking that transition at time t. Returns true when the run
  // is over (decayed).
  Transition judge(int sw, const Values& g) {
    margin_.judged(mode(), sw, g);
    return on_crossing(mode(), sw, g);
  }

  // The decision margin (decision_margin.hpp), for a loop that reports every located extremum of r
  // (turn) and the switch values it samples, in order (sampled); others leave it NaN.
  void track_margin() { margin_tracked_ = true; }
  void turn(const State& x) { margin_.turn(mode(), sys_.switches(x, false)); }
  void sampled(const Values& g) { margin_.sampled(mode(), g); }
  bool apply(Transition tr, double t) {
    if (tr == Transition::decayed) {
      // Decay after the propellant ran out is the end of that story, not a new one.
      if (res_.status != Status::propellant_exhausted) res_.status = Status::decayed;
      return true;
    }
    if (tr == Transition::exhausted) {
      res_.status = Status::propellant_exhausted;
      res_.exhausted_orbit = t / kTwoPi;
    }
    if (tr != Transition::ignore) {
      log_.change(target_mode(tr), t);
      margin_.mode_changed();
    }
    return false;
  }

  // How long the coming arc of the current mode should last, for an integrator that can use it: as
  // long as the last arc of the same kind, with a margin (they change slowly from orbit to orbit).
  double expected_arc_length() const {
    if (mode() == Mode::coast || mode() == Mode::spent) return 0.0;
    for (auto a = res_.arcs.rbegin(); a != res_.arcs.rend(); ++a)
      if (a->slide == (mode() == Mode::slide)) return 1.5 * (a->t_end - a->t_begin);
    return 0.0;
  }

  // The end at t_end with state x: the band (x counts as a point of the trajectory), the fuel, the
  // work counts; the Result is handed over.
  Result finish(const State& x, double t_end, long steps, long rhs_evals) {
    pass(t_end, [&](double) { return x; });
    note_extremum(x, t_end);
    finish_run(res_, log_, p_, sys_, x, t_end, steps, rhs_evals);
    // Horizons the run did not reach (it decayed or ran out of budget first) carry its end.
    while (next_horizon_ < o_.horizons.size())
      res_.horizons.push_back({o_.horizons[next_horizon_++], res_.actband, res_.r_min, res_.r_max, res_.fuel,
                               res_.burns, res_.slides, res_.status, std::nan("")});
    // A horizon reached with the run still ok, shortly before it decayed or ran out of propellant,
    // changes its status if the end moves to before it: the orbits in between are a margin too.
    const double end_orbit = res_.status == Status::propellant_exhausted ? res_.exhausted_orbit
                             : res_.status == Status::decayed            ? t_end / kTwoPi
                                                                         : HUGE_VAL;
    for (HorizonResult& h : res_.horizons)
      if (margin_tracked_ && h.status == Status::ok)
        h.decision_margin = std::fmin(h.decision_margin, end_orbit - h.orbits);
    // A run that ends ok could have run out of propellant or decayed just after its end.
    if (res_.status == Status::ok) {
      const Values g = sys_.switches(x, false);
      margin_.note(g[kSwPropellant]);
      margin_.note(g[kSwFloor]);
    }
    if (margin_tracked_) res_.decision_margin = margin_.value();
    if (settle_window_ > 0.0) {
      res_.settle_orbit = t_grown_ / kTwoPi;
      res_.settled = settled(t_end);
      if (res_.settled) {
        res_.settled_actband = res_.actband;
        res_.fuel_per_orbit = (m_grown_ - x[kMass]) / ((t_end - t_grown_) / kTwoPi);
      }
    }
    if (p_.dry_mass > 0.0) {
      if (res_.status == Status::propellant_exhausted) res_.lifetime_orbits = res_.exhausted_orbit;
      else if (res_.settled && res_.fuel_per_orbit > 0.0)
        res_.lifetime_orbits = res_.settle_orbit + (m_grown_ - p_.dry_mass) / res_.fuel_per_orbit;
    }
    return std::move(res_);
  }

 private:
  Problem p_;
  Options o_;
  HybridLeo sys_;
  Result res_;
  ModeLog log_;
  double t_final_, print_dt_;
  long next_print_ = 1;
  State x0_;
  std::size_t next_horizon_ = 0;
  // Settle detection: the window (orbits; 0 = none) and the envelope, time and mass at its last growth.
  double settle_window_;
  double grow_r_min_ = 0.0, grow_r_max_ = 0.0, t_grown_ = 0.0, m_grown_ = 0.0;
  DecisionMargin margin_;
  bool margin_tracked_ = false;

  void grown_at(const State& x, double t) {
    grow_r_min_ = res_.r_min;
    grow_r_max_ = res_.r_max;
    t_grown_ = t;
    m_grown_ = x[kMass];
  }
};

}  // namespace orbmaint::leo::detail
