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
// twice (PreSideGuard in run.hpp). A root search evaluates only the state components its function
// reads (kSwitchReads; TaylorLeo::dense_components, with the bits of the whole dense output, or
// any other stepper's dense(t)). Any Stepper (stepper.hpp: rk4.hpp, dopri5.hpp, taylor.hpp) plugs
// in; the mode, the result, the extrema, the series and the transitions are the HybridRun's.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "orbmaint/leo/hybrid.hpp"
#include "orbmaint/leo/run.hpp"
#include "orbmaint/leo/stepper.hpp"
#include "orbmaint/root.hpp"

namespace orbmaint::leo {

// An extremum of r is located to this width in time (orbit radians): r is stationary there, so the
// error in r is about |r''| * 1e-18, far below the integration error, and the locator saves the
// last half of its iterations. Switch crossings, where the state's derivative jumps, are located
// to a few ulps.
inline constexpr double kExtremumTimeTol = 1e-9;

namespace detail {

// The switches each mode watches (watch_list), in switch order: the scan below tries them in this
// order, and candidates at the same time keep it (the sort is stable), so the order is part of
// the result.
inline constexpr auto kWatchedInOrder = [] {
  std::array<WatchList, kModeCount> t{};
  for (int m = 0; m < kModeCount; ++m)
    for (int sw = 0; sw < kSwCount; ++sw)
      if (const Crossing c = kWatchTable[m][sw]; c != Crossing::none) t[m].items[t[m].n++] = {sw, c};
  return t;
}();

// The right-hand side handed to the stepper: the model in the run's current mode.
struct ModeRhs {
  const HybridRun* run;
  State operator()(const State& x) const { return run->rhs(x); }
};

// The loop of one run on a Runge-Kutta or Taylor stepper: step, scan the step for switches and
// extrema, land on the earliest switch and restart there.
template <class Integrator>
requires Stepper<Integrator, ModeRhs>
class SlidingLoop {
 public:
  SlidingLoop(const Problem& p, const Options& o, Integrator& integ, int samples_per_step)
      : run_(p, o), integ_(integ), samples_(samples_per_step), f_{&run_}, x_(run_.initial()) {
    run_.track_margin();
  }

  Result run() {
    begin();
    while (wants_step()) {
      integ_.step(f_, run_.t_final());
      after_step();
    }
    return finish();
  }

  // The loop of run() in parts, for a caller that takes the steps of several runs side by side
  // (src/leo/taylor_lanes.cpp): begin(); while (wants_step()) { a step of the integrator up to
  // t_final(); after_step(); } finish().
  void begin() {
    if constexpr (ModelAwareStepper<Integrator>) integ_.bind(run_.system());
    restart(0.0, x_);
  }
  bool wants_step() {
    if (over_) return false;
    poll_stop(run_.options(), integ_.steps());
    if (!stop_ && integ_.t1() < run_.t_final()) {
      if (integ_.steps() < run_.options().max_steps && !run_.events_exhausted()) return true;
      run_.out_of_budget();
    }
    over_ = true;
    return false;
  }
  void after_step() {
    scan_step();
    if (switched_) take_switch();
    else end_step();
    if (run_.done_settling(integ_.t1())) over_ = true;
  }
  Result finish() {
    if (!stop_) x_ = integ_.x1();
    return run_.finish(x_, stop_ ? t_sw_ : integ_.t1(), integ_.steps(), integ_.rhs_evals());
  }
  // Sample every step in full, quiet coasts included (for the test that the shortcut changes nothing).
  void scan_every_step() { skip_quiet_ = false; }
  double t_final() const { return run_.t_final(); }

 private:
  // Start integrating at (t, x) in the current mode.
  void restart(double t, const State& x) {
    if constexpr (ModelAwareStepper<Integrator>) integ_.set_mode(run_.mode());
    integ_.start(f_, t, x);
    if constexpr (ModelAwareStepper<Integrator>) integ_.set_step_hint(run_.expected_arc_length());
  }

  // The accurate state at t inside the last step (the dense output at its start).
  State state_at(double t) { return t <= integ_.t0() ? integ_.dense(t) : integ_.advance_to(f_, t); }

  // The components C of the dense output at t (the others are not to be read): a stepper that can
  // evaluate them alone does, any other evaluates the whole state.
  template <Components C>
  State dense_part(double t) {
    if constexpr (ComponentDenseStepper<Integrator>) return integ_.template dense_components<C>(t);
    else return integ_.dense(t);
  }

  // run_.sample(integ_.dense(t))[Sw], from the components that switch reads.
  template <int Sw>
  double switch_at(double t) {
    return run_.sample(Sw, dense_part<kSwitchReads[Sw]>(t));
  }
  // The same for a switch known at run time.
  double switch_at(int sw, double t) {
    switch (sw) {
      case kSwRadius: return switch_at<kSwRadius>(t);
      case kSwEnergy: return switch_at<kSwEnergy>(t);
      case kSwRdot: return switch_at<kSwRdot>(t);
      case kSwSaturation: return switch_at<kSwSaturation>(t);
      case kSwFloor: return switch_at<kSwFloor>(t);
      default: return switch_at<kSwPropellant>(t);
    }
  }

  // Scan the step piece by piece, from the switch values at its start (kept from the previous
  // step's end unless the step restarted after a switch), splitting at extrema of r.
  void scan_step() {
    const double t0 = integ_.t0(), t1 = integ_.t1();
    if (!g_start_valid_) g_start_ = run_.sample(dense_part<kAnySwitchReads>(t0));
    double ta = t0;
    Values ga = g_start_;
    switched_ = false;
    t_sw_ = t1;
    const Values g1 = run_.sample(integ_.x1());
    if (skip_quiet_ && quiet_coast(t0, t1, g1)) {
      // What the samples below would have done in a step without events: nothing but this.
      run_.sampled(g1);
      guard_.seen(run_.mode(), g1);
      g_end_ = g1;
      return;
    }
    for (int j = 1; j <= samples_; ++j) {
      const double tb = sample_time(j, t0, t1);
      const Values gb = j == samples_ ? g1 : run_.sample(inner_sample(j, t0, t1));
      if (scan_sample(ta, ga, tb, gb)) return;
      run_.sampled(gb);
      ta = tb;
      ga = gb;
    }
    g_end_ = ga;  // the values at t1: the last piece ended there
  }

  // Whether the step [t0, t1] of a coast holds no event, so that the samples inside it would find
  // nothing and change nothing: rdot keeps its sign at every sample (so r is taken as monotone on
  // the step, the scan's standing assumption between samples: no extremum, and r - r_th and
  // r - floor stay on one side), and every switch the mode watches (r_th, the floor, E_th: E only
  // falls in a coast) is on the same side at both ends by a margin far above the dense output's
  // error (1000 tol, at least 1e-9), so it is on that side throughout. Then no crossing is located
  // and a disarmed switch is re-armed, or not, as at the end. (The samples feed the decision margin
  // only while thrusting.) Only rdot is evaluated inside, with the arithmetic of the full samples:
  // the same signs, so the result is bit for bit that of the full scan, at a fraction of its cost.
  bool quiet_coast(double t0, double t1, const Values& g1) {
    if constexpr (!ComponentDenseStepper<Integrator>) {
      return false;
    } else {
      const Mode mode = run_.mode();
      if (mode != Mode::coast && mode != Mode::spent) return false;
      const Values& g0 = g_start_;
      const double margin = std::fmax(1e-9, 1e3 * run_.options().tol);
      for (const Watch& w : watch_list(mode))
        if (is_post(w.c, g0[w.sw]) != is_post(w.c, g1[w.sw]) || !(std::fabs(g0[w.sw]) > margin) ||
            !(std::fabs(g1[w.sw]) > margin))
          return false;
      double ra = g0[kSwRdot];
      for (int j = 1; j < samples_; j += kBatch) {
        const std::array<State, kBatch> x = integ_.template dense_components<component(kRdot)>(batch_times(j, t0, t1));
        for (int q = 0; q < kBatch && j + q < samples_; ++q) {
          if (turns(ra, x[q][kRdot])) return false;
          ra = x[q][kRdot];
        }
      }
      return !turns(ra, g1[kSwRdot]);
    }
  }

  // Inner samples are evaluated kBatch at a time where the stepper can (one pass over the coefficients).
  static constexpr int kBatch = 3;
  // Sample j of samples_ in the step [t0, t1].
  double sample_time(int j, double t0, double t1) const { return j == samples_ ? t1 : t0 + (t1 - t0) * j / samples_; }
  // The times of inner samples j .. j + kBatch - 1 (t0 in the places past the last inner sample).
  std::array<double, kBatch> batch_times(int j, double t0, double t1) const {
    std::array<double, kBatch> t;
    for (int q = 0; q < kBatch; ++q) t[q] = j + q < samples_ ? sample_time(j + q, t0, t1) : t0;
    return t;
  }
  // Whether rdot changes sign from ra to rb: an extremum of r lies between.
  static bool turns(double ra, double rb) { return (ra < 0.0 && rb >= 0.0) || (ra > 0.0 && rb <= 0.0); }

  // The switches' components of the dense output at sample j < samples_ of the step [t0, t1], asked
  // for in order j = 1, 2, ... A stepper that evaluates several times in one pass gets them kBatch
  // at a time (a batch may hold samples the scan does not reach: it stops at a switch).
  State inner_sample(int j, double t0, double t1) {
    if constexpr (ComponentDenseStepper<Integrator>) {
      const int k = (j - 1) % kBatch;
      if (k == 0) batch_ = integ_.template dense_components<kAnySwitchReads>(batch_times(j, t0, t1));
      return batch_[k];
    } else {
      return integ_.dense(sample_time(j, t0, t1));
    }
  }

  // One sample interval [ta, tb]: split at an extremum of r inside it, if any. True if a switch fired.
  bool scan_sample(double ta, const Values& ga, double tb, const Values& gb) {
    const double ra = ga[kSwRdot], rb = gb[kSwRdot];
    if (!turns(ra, rb)) return scan_piece(ta, ga, tb, gb);
    const Crossing c = ra < 0.0 ? Crossing::up_incl : Crossing::down_incl;
    auto g = [&](double t) { return dense_part<component(kRdot)>(t)[kRdot]; };
    const Bracket br = locate_root(
        g, [c](double v) { return is_post(c, v); }, ta, ra, tb, rb, kExtremumTimeTol);
    const double tm = br.post;
    const State xm = integ_.advance_to(f_, tm);
    const Values gm = run_.sample(xm);
    if (scan_piece(ta, ga, tm, gm)) return true;
    run_.count_event();
    run_.pass(tm, [this](double t) { return state_at(t); });
    run_.note_extremum(xm, tm);
    run_.turn(xm);
    return scan_piece(tm, gm, tb, gb);
  }

  // One piece [ts, te] on which r is monotone: the earliest switch whose crossing changes the run
  // wins. True if one did. The scan is compiled for each mode, so that the switches it watches and
  // their sides are constants; most pieces have no crossing and cost only those sign tests.
  bool scan_piece(double ts, const Values& gs, double te, const Values& ge) {
    switch (run_.mode()) {
      case Mode::coast: return scan_piece<Mode::coast>(ts, gs, te, ge);
      case Mode::burn: return scan_piece<Mode::burn>(ts, gs, te, ge);
      case Mode::slide: return scan_piece<Mode::slide>(ts, gs, te, ge);
      default: return scan_piece<Mode::spent>(ts, gs, te, ge);
    }
  }

  struct Candidate {
    int sw;
    double t;
  };
  using Candidates = std::array<Candidate, kSwCount>;

  template <Mode M>
  bool scan_piece(double ts, const Values& gs, double te, const Values& ge) {
    constexpr int m = static_cast<int>(M);
    Candidates cand;  // [0, n) are set
    int n = 0;
    [&]<int... K>(std::integer_sequence<int, K...>) {
      (find_crossing<kWatchedInOrder[m].items[K].sw, kWatchedInOrder[m].items[K].c>(ts, gs, te, ge, cand, n), ...);
    }
    (std::make_integer_sequence<int, kWatchedInOrder[m].n>{});
    if (n > 0 && take_earliest(M, cand, n, ts, te)) return true;
    guard_.seen(M, ge);
    return false;
  }

  // A crossing of switch Sw (watched on side C) inside the piece, located and added to cand.
  template <int Sw, Crossing C>
  void find_crossing(double ts, const Values& gs, double te, const Values& ge, Candidates& cand, int& n) {
    if (guard_.blocks(Sw)) return;
    if (is_post(C, gs[Sw]) || !is_post(C, ge[Sw])) return;
    const Bracket br = locate_root([this](double t) { return switch_at<Sw>(t); },
                                   [](double v) { return is_post(C, v); }, ts, gs[Sw], te, ge[Sw]);
    cand[n++] = {Sw, br.post};
  }

  // The candidates cand[0, n) of a piece [ts, te] in `mode`, earliest first: land on each until one
  // changes the run. True if one did. (Out of line: most pieces have none, and their scan stays small.)
  [[gnu::noinline]] bool take_earliest(Mode mode, Candidates& cand, int n, double ts, double te) {
    for (int i = 1; i < n; ++i)  // at most kSwCount entries: insertion sort by time
      for (int k = i; k > 0 && cand[k].t < cand[k - 1].t; --k) std::swap(cand[k], cand[k - 1]);
    for (int i = 0; i < n; ++i) {
      const int sw = cand[i].sw;
      double tc = cand[i].t;
      Values gc;
      const State xc = land(sw, watched(mode, sw), tc, ts, te, gc);
      if (sw != kSwPropellant && gc[kSwPropellant] <= 0.0 && later_candidate(cand.data() + i + 1, cand.data() + n))
        continue;  // landing moved past the mass limit: the propellant runs out first, land there instead
      run_.count_event();
      const Transition tr = run_.judge(sw, gc);
      if (tr == Transition::ignore) continue;  // e.g. r at r_th with E above E_th: keep coasting
      run_.pass(tc, [this](double t) { return state_at(t); });
      stop_ = run_.apply(tr, tc);
      switched_ = true;
      t_sw_ = tc;
      x_sw_ = xc;
      guard_.fired(sw, run_.mode());
      return true;
    }
    return false;
  }

  // Whether the propellant switch is among the candidates [first, last).
  static bool later_candidate(const Candidate* first, const Candidate* last) {
    for (; first != last; ++first)
      if (first->sw == kSwPropellant) return true;
    return false;
  }

  // The state at the crossing of `sw` located at tc in [ts, te], and its switch values gc. The root was found on the dense
  // output; the state comes from a partial step. Where the two differ (by about the local error),
  // move tc forward until the accurate state is on the post side too: Newton steps with the dense
  // output's slope, then doubling nudges as a fallback.
  State land(int sw, Crossing c, double& tc, double ts, double te, Values& gc) {
    State xc = integ_.advance_to(f_, tc);
    gc = run_.system().switches(xc);
    if (is_post(c, gc[sw])) return xc;
    const double d = 1e-3 * (te - ts);
    const double slope = (switch_at(sw, std::fmin(tc + d, te)) - switch_at(sw, std::fmax(tc - d, ts))) /
                         (std::fmin(tc + d, te) - std::fmax(tc - d, ts));
    const double tiny = 4.0 * std::numeric_limits<double>::epsilon() * std::fmax(1.0, tc);
    for (int k = 0; k < 3 && !is_post(c, gc[sw]) && slope != 0.0; ++k) {
      const double dt = std::fmax(std::fabs(gc[sw] / slope) * 1.01, tiny);
      if (tc + dt > te) break;
      tc += dt;
      xc = integ_.advance_to(f_, tc);
      gc = run_.system().switches(xc);
    }
    for (double nudge = tiny; !is_post(c, gc[sw]) && nudge < 1e-6 && tc + nudge <= te; nudge *= 2.0) {
      tc += nudge;
      xc = integ_.advance_to(f_, tc);
      gc = run_.system().switches(xc);
    }
    return xc;
  }

  // A switch fired at t_sw_: print up to it, record its state, and restart there (unless the run
  // is over).
  void take_switch() {
    run_.print_through(t_sw_, [this](double t) { return state_at(t); });
    run_.note_extremum(x_sw_, t_sw_);
    x_ = x_sw_;
    if (stop_) return;
    restart(t_sw_, x_sw_);
    g_start_valid_ = false;
  }

  // A step without a switch: print up to its end; its end values start the next scan.
  void end_step() {
    run_.print_through(integ_.t1(), [this](double t) { return state_at(t); });
    run_.pass(integ_.t1(), [this](double t) { return state_at(t); });
    g_start_ = g_end_;
    g_start_valid_ = true;
  }

  HybridRun run_;
  Integrator& integ_;
  int samples_;
  ModeRhs f_;
  State x_;
  PreSideGuard guard_;
  bool stop_ = false, switched_ = false, g_start_valid_ = false, over_ = false, skip_quiet_ = true;
  double t_sw_ = 0.0;
  State x_sw_{};
  Values g_start_{}, g_end_{};
  std::array<State, kBatch> batch_{};
};

}  // namespace detail

// The sliding law on `integ`, with the switch functions sampled samples_per_step times per step.
template <class Integrator>
requires Stepper<Integrator, detail::ModeRhs> Result propagate_sliding(const Problem& p, const Options& o,
                                                                       Integrator& integ, int samples_per_step) {
  detail::SlidingLoop<Integrator> loop(p, o, integ, samples_per_step);
  return loop.run();
}

}  // namespace orbmaint::leo
