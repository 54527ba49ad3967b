// src/leo/lane_jet.hpp: the interface of the side-by-side Taylor jet kernel (taylor_lanes.hpp).
// It includes nothing: the kernel's translation units are compiled for wider instruction sets and
// must not instantiate any inline function that code for a narrower one could end up calling.
#pragma once

namespace orbmaint::leo {

// One lane's jet: the inputs of TaylorLeo::JetTask, and where the state's coefficients go.
struct LaneJet {
  double x0[5];
  double abs_tol, hint;
  int order;
  int mode;  // kLaneCoast (coast or spent), kLaneBurn or kLaneSlide
  double sin_alpha, cos_alpha, c_drag, beta, pbar, thrust_cap;
  double* out[5];  // component i's coefficients of orders 0..used
  int used;        // set by the kernel: the order the scalar jet would have stopped at
};
inline constexpr int kLaneCoast = 0, kLaneBurn = 1, kLaneSlide = 2;

// The kernel for 2, 4 and 8 lanes (one translation unit each, compiled for SSE2, AVX2 and
// AVX-512F); lanes[0..n) with 1 <= n <= W.
void jet_lanes_2(LaneJet* const* lanes, int n);
void jet_lanes_4(LaneJet* const* lanes, int n);
void jet_lanes_8(LaneJet* const* lanes, int n);

}  // namespace orbmaint::leo
