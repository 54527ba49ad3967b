// src/leo/taylor_lanes.hpp: Taylor jets of several runs side by side, in the lanes of SIMD registers.
//
// A catalogue point needs one to three trajectories, and a block holds up to 1024 points with the
// same spacecraft: plenty of independent runs. run_side_by_side() keeps up to 2W of them in flight,
// each with its own TaylorLeo and SlidingLoop (its own steps, modes, events and budget), and
// computes their jets (the costliest part of a step) in passes of W-wide vector operations: lane l
// holds run l's coefficients. The lanes execute exactly the scalar jet's operations in the scalar jet's
// order (taylor.hpp: the same two partial sums per product, the same end terms, no fused
// multiply-add), so every result is bit for bit what the run gives alone, on any instruction set
// and for any W. W is chosen at run time from the CPU: 8 with AVX-512, 4 with AVX2, 2 with SSE2
// (ORBMAINT_LANES=1, 2, 4 or 8 overrides it; 1 runs one trajectory after another).
#pragma once

#include <vector>

#include "lane_jet.hpp"
#include "orbmaint/leo/problem.hpp"
#include "orbmaint/leo/result.hpp"
#include "orbmaint/leo/taylor.hpp"

namespace orbmaint::leo {

// The kernel of a width (2, 4 or 8).
using JetKernel = void (*)(LaneJet* const*, int);
JetKernel jet_kernel(int width);

// The jet request of integ's current step (after begin_step()), its coefficients to go back into integ.
void to_lane(TaylorLeo& integ, LaneJet& jet);

// The lane count this process uses (see the banner), and the widest this CPU can run.
int lane_width();
int widest_lanes();

// A run to make: the problem and its options.
struct RunJob {
  Problem problem;
  Options options;
};

// The results of the jobs, in order, each identical to run_trajectory(job). Sliding-law runs on
// the Taylor integrator go through the lanes; any other run is made alone.
// width: 1 (one run after another), 2, 4 or 8, at most widest_lanes().
std::vector<Result> run_side_by_side(const std::vector<RunJob>& jobs, int width = lane_width());

}  // namespace orbmaint::leo
