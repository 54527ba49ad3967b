// orbmaint/orbmaint.hpp: umbrella header of the header-only propagator core.
#pragma once

#include "orbmaint/dopri5.hpp"
#include "orbmaint/leo/hybrid.hpp"
#include "orbmaint/leo/legacy.hpp"
#include "orbmaint/leo/model.hpp"
#include "orbmaint/leo/problem.hpp"
#include "orbmaint/leo/result.hpp"
#include "orbmaint/leo/simulate.hpp"
#include "orbmaint/leo/sliding.hpp"
#include "orbmaint/leo/taylor.hpp"
#include "orbmaint/rk4.hpp"
#include "orbmaint/root.hpp"
#include "orbmaint/state.hpp"
