// orbmaint/io/leo/cvode_sliding.hpp: the sliding law integrated by SUNDIALS CVODE, and the dispatcher
// that reaches every integrator (the header-only core cannot see SUNDIALS).
#pragma once

#include "orbmaint/leo/problem.hpp"
#include "orbmaint/leo/result.hpp"

namespace orbmaint::leo {

// CVODE (Adams with fixed-point iteration, or BDF with a dense Newton solver) with its own
// rootfinding: root functions masked per mode and given directions, CVodeReInit at each switch.
Result propagate_sliding_cvode(const Problem& p, const Options& o);

// Any law and integrator: the core's simulate() or CVODE.
Result run_trajectory(const Problem& p, const Options& o);

}  // namespace orbmaint::leo
