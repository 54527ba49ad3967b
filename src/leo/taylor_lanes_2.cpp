// src/leo/taylor_lanes_2.cpp: the side-by-side jet in 2 lanes, compiled for SSE2 (the x86-64 baseline) (CMakeLists.txt).
#define ORBMAINT_LANES 2
#include "taylor_lanes_kernel.hpp"

void orbmaint::leo::jet_lanes_2(LaneJet* const* lanes, int n) { jet_lanes(lanes, n); }
