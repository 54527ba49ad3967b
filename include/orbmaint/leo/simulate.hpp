// orbmaint/leo/simulate.hpp: one entry point for a LEO run, dispatching on law and integrator.
//
// The seam for further integrators (CVODE lives in src/, because SUNDIALS must not reach users
// of this header-only core): any Stepper (stepper.hpp) can be handed to propagate_sliding directly.
#pragma once

#include <stdexcept>
#include <string>

#include "orbmaint/dopri5.hpp"
#include "orbmaint/leo/legacy.hpp"
#include "orbmaint/leo/sliding.hpp"
#include "orbmaint/leo/taylor.hpp"
#include "orbmaint/rk4.hpp"

namespace orbmaint::leo {

// Switch functions are sampled this many times per adaptive step (RK4 steps are short: once).
inline constexpr int kDopri5SamplesPerStep = 4;
inline constexpr int kTaylorSamplesPerStep = 4;
inline constexpr double kTaylorMaxStep = kTwoPi / 4.0;  // with 4 samples: one every 1/16 orbit

inline Result simulate(const Problem& p, const Options& o) {
  validate(p, o);
  if (o.law == Law::legacy) return propagate_legacy(p, o);
  if (o.integrator == IntegratorKind::rk4) {
    Rk4 integ(kTwoPi / o.steps_per_orbit);
    return propagate_sliding(p, o, integ, 1);
  }
  if (o.integrator == IntegratorKind::taylor) {
    TaylorLeo integ(o.tol, kTaylorMaxStep);
    return propagate_sliding(p, o, integ, kTaylorSamplesPerStep);
  }
  if (o.integrator != IntegratorKind::dopri5)
    throw std::invalid_argument("simulate: integrator " + std::string(to_string(o.integrator)) +
                                " needs the compiled library (orbmaint::leo::run_trajectory)");
  Dopri5 integ(o.tol);
  return propagate_sliding(p, o, integ, kDopri5SamplesPerStep);
}

}  // namespace orbmaint::leo
