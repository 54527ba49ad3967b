// orbmaint/leo/run.hpp: one run of the hybrid law, whatever integrates it.
//
// HybridRun holds everything about a run that does not depend on the integrator: the model, the
// current mode and its log, the Result being filled in, the extrema of r, the print schedule of
// the series and what a located crossing does to the run. The Runge-Kutta/Taylor loop
// (sliding.hpp) and the CVODE loop (src/leo/cvode_sliding.cpp) only find the times; both hand
// them to the same HybridRun, so the two cannot drift apart.
#pragma once

#include <algorithm>
#include <utility>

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
    for (int sw = 0; sw < kSwCount; ++sw) {
      if (!blocks(sw)) continue;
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
      : p_((validate(p, o), p)), o_(o), sys_(p, o), log_(res_), t_final_(kTwoPi * p.orbits),
        print_dt_(kTwoPi * o.print_interval), x0_(initial_state(p)) {
    res_.r_min = res_.r_max = x0_[kR];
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

  // Budgets. The step budget is the integrator's; the event budget is the run's.
  bool events_exhausted() const { return res_.events >= o_.max_events; }
  void out_of_budget() { res_.status = Status::budget_exhausted; }
  void count_event() { ++res_.events; }

  // A located extremum of r (or any state the run passes through on record: switches, the end).
  void note_extremum(double r) {
    res_.r_min = std::min(res_.r_min, r);
    res_.r_max = std::max(res_.r_max, r);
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
  Transition judge(int sw, const Values& g) const { return on_crossing(mode(), sw, g); }
  bool apply(Transition tr, double t) {
    if (tr == Transition::decayed) {
      res_.status = Status::decayed;
      return true;
    }
    if (tr != Transition::ignore) log_.change(target_mode(tr), t);
    return false;
  }

  // How long the coming arc of the current mode should last, for an integrator that can use it: as
  // long as the last arc of the same kind, with a margin (they change slowly from orbit to orbit).
  double expected_arc_length() const {
    if (mode() == Mode::coast) return 0.0;
    for (auto a = res_.arcs.rbegin(); a != res_.arcs.rend(); ++a)
      if (a->slide == (mode() == Mode::slide)) return 1.5 * (a->t_end - a->t_begin);
    return 0.0;
  }

  // The end at t_end with state x: the band (x counts as a point of the trajectory), the fuel, the
  // work counts; the Result is handed over.
  Result finish(const State& x, double t_end, long steps, long rhs_evals) {
    note_extremum(x[kR]);
    finish_run(res_, log_, p_, sys_, x, t_end, steps, rhs_evals);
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
};

}  // namespace orbmaint::leo::detail
