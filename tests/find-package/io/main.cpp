// Runs the Appendix D sample for one orbit through the installed headers and library.
#include <cstdio>

#include "orbmaint/io/config.hpp"
#include "orbmaint/orbmaint.hpp"

int main() {
  const orbmaint::io::RunSpec spec = orbmaint::io::resolve({{"orbits", 1.0}});
  const orbmaint::leo::Result r = orbmaint::leo::simulate(spec.problem, spec.options);
  std::printf("%.9f\n", r.r_max);
  return r.status == orbmaint::leo::Status::ok ? 0 : 1;
}
