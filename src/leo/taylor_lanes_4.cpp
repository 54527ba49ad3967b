// src/leo/taylor_lanes_4.cpp: the side-by-side jet in 4 lanes, compiled for AVX2 (CMakeLists.txt).
#define ORBMAINT_LANES 4
#include "taylor_lanes_kernel.hpp"

void orbmaint::leo::jet_lanes_4(LaneJet* const* lanes, int n) { jet_lanes(lanes, n); }
