// apps/cmd_catalogue.cpp: orbmaint catalogue (the band maps); lookup is in apps/cmd_lookup.cpp.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "config.hpp"
#include "leo/lookup.hpp"
#include "sweep.hpp"

namespace orbmaint::cli {

int run_catalogue(const std::string& config, const orbmaint::leo::BuildOptions& opt, bool as_json) {
  using namespace orbmaint;
  const leo::CatalogueSpec spec = leo::read_catalogue_spec(io::read_json_file(config), "config");
  leo::BuildOptions build = opt;
  build.inputs.push_back(config);
  const double t0 = sweep::wall_seconds();
  const std::vector<leo::PointRecord> points = leo::build_catalogue(spec, build);
  const double dt = sweep::wall_seconds() - t0;
  long counts[4] = {0, 0, 0, 0};
  double worst_err = 0.0;
  for (const leo::PointRecord& q : points) {
    const int status = leo::status_of(q);
    if (status < 0 || status > 3) throw std::logic_error("catalogue point with an impossible status");
    ++counts[status];
    if (leo::status_of(q) == leo::kOk && q[leo::kErrEst] > worst_err) worst_err = q[leo::kErrEst];
  }
  const std::size_t n = points.size();
  if (as_json) {
    json out = {{"out", opt.out}, {"configs", spec.n_config()}, {"bands", spec.n_band()}, {"points", n},
                {"seconds", dt}, {"max_err_est_ok", spec.error_estimate ? json(worst_err) : json(nullptr)},
                {"status", {{"ok", counts[0]}, {"ill_conditioned", counts[1]}, {"budget_exhausted", counts[2]},
                            {"decayed", counts[3]}}}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("orbmaint catalogue: %zu configurations x %zu bands = %zu points in %.2f s -> %s\n", spec.n_config(),
                spec.n_band(), n, dt, opt.out.c_str());
    std::printf("  status: %ld ok, %ld ill_conditioned, %ld budget_exhausted, %ld decayed\n", counts[0], counts[1],
                counts[2], counts[3]);
    if (spec.error_estimate) std::printf("  largest err_est among ok points: %.2e (relative ACTBAND)\n", worst_err);
  }
  return 0;
}

}  // namespace orbmaint::cli
