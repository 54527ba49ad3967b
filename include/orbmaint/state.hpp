// orbmaint/state.hpp: the LEO propagation state and its index names.
//
// 5 states (r, rdot, theta, thetadot, m), nondimensional in the units of Gardner (1994)
// Appendix B: length r_b, mass m_b, time t_b = sqrt(r_b^3/mu), so a circular orbit at r = 1
// has thetadot = 1 and lasts 2*pi.
#pragma once

#include <array>
#include <cstddef>

namespace orbmaint {

inline constexpr std::size_t kStateSize = 5;
using State = std::array<double, kStateSize>;

// Index names for State, in the order of the 1994 program's XBAR array.
enum StateIndex : std::size_t { kR = 0, kRdot = 1, kTheta = 2, kThetadot = 3, kMass = 4 };

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

}  // namespace orbmaint
