// src/leo/taylor_lanes_8.cpp: the side-by-side jet in 8 lanes, compiled for AVX-512F (CMakeLists.txt).
#define ORBMAINT_LANES 8
#include "taylor_lanes_kernel.hpp"

void orbmaint::leo::jet_lanes_8(LaneJet* const* lanes, int n) { jet_lanes(lanes, n); }
