// Runs the Appendix D sample for one orbit through the installed header-only core alone.
#include <cstdio>

#include "orbmaint/orbmaint.hpp"

int main() {
  orbmaint::leo::Problem problem;  // the defaults are the thesis's Appendix D sample
  problem.orbits = 1.0;
  const orbmaint::leo::Result r = orbmaint::leo::simulate(problem, orbmaint::leo::Options{});
  std::printf("%.9f\n", r.r_max);
  return r.status == orbmaint::leo::Status::ok ? 0 : 1;
}
