// orbmaint/leo/stepper.hpp: the protocol between the hybrid propagator and an integrator.
//
// The propagator (sliding.hpp) owns the loop, the events and the limits; a stepper only takes one
// accepted step at a time and answers questions about it. Rk4 (rk4.hpp), Dopri5 (dopri5.hpp) and
// TaylorLeo (taylor.hpp) model it. F is the right-hand side, an autonomous f(x) -> dx/dt that the
// propagator passes by reference on every call (it follows the current mode).
#pragma once

#include <array>
#include <concepts>

#include "orbmaint/leo/hybrid.hpp"
#include "orbmaint/state.hpp"

namespace orbmaint::leo {

template <class S, class F>
concept Stepper = requires(S s, const S cs, F& f, double t, const State& x) {
  s.start(f, t, x);  // begin at (t, x): a zero-length step [t, t]
  s.step(f, t);      // one accepted step from t1() onwards, ending at or before the given limit
  { cs.t0() } -> std::convertible_to<double>;  // the last step is [t0, t1]
  { cs.t1() } -> std::convertible_to<double>;
  { cs.x1() } -> std::convertible_to<const State&>;      // the state at t1, to full accuracy
  { s.dense(t) } -> std::convertible_to<State>;          // the step's dense output at t in [t0, t1]
  { s.advance_to(f, t) } -> std::convertible_to<State>;  // the state at t in [t0, t1] to full accuracy
  { cs.steps() } -> std::convertible_to<long>;           // work counts for the result
  { cs.rhs_evals() } -> std::convertible_to<long>;
};

// A stepper whose dense output can be evaluated for some components C alone (the others are not
// to be read), with the same bits as dense(t)[i] for i in C, at one time or at several together;
// the propagator falls back on dense(t), time by time, for any other.
template <class S>
concept ComponentDenseStepper = requires(const S cs, double t, const std::array<double, 3>& ts) {
  { cs.template dense_components<detail::kAllComponents>(t) } -> std::convertible_to<State>;
  { cs.template dense_components<detail::kAllComponents>(ts) } -> std::convertible_to<std::array<State, 3>>;
};

// A stepper that evaluates the model itself (the Taylor jet) rather than through F: before each
// start() it is bound to the model, told the mode, and given the length the propagator expects the
// next arc to last (0: no expectation), which it may use to pick a cheaper first step.
template <class S>
concept ModelAwareStepper = requires(S s, const detail::HybridLeo& sys, Mode m, double h) {
  s.bind(sys);
  s.set_mode(m);
  s.set_step_hint(h);
};

}  // namespace orbmaint::leo
