// orbmaint/io/leo/lanes_setting.hpp: the ORBMAINT_LANES environment variable, checked.
//
// It narrows the SIMD lane width of the side-by-side Taylor jets (docs/speed.md); the engine reads
// it once, on first use. A command checks it before any work, so a value that is not a width is an
// error of the input, not silently the CPU's widest.
#pragma once

namespace orbmaint::leo {

// Throws InvalidInput("ORBMAINT_LANES", ...) unless the variable is unset, empty, or 1, 2, 4 or 8.
void check_lanes_setting();

}  // namespace orbmaint::leo
