// apps/cmd_simulate.cpp: orbmaint simulate, one LEO maintenance trajectory.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/simulate_run.hpp"
#include "orbmaint/io/report.hpp"

namespace orbmaint::cli {

namespace {

std::string mission_text(const leo::Result& r, const io::RunSpec& spec) {
  const leo::Options& o = spec.options;
  std::string s;
  char buf[512];
  if (spec.problem.dry_mass > 0.0 || r.status == leo::Status::propellant_exhausted) {
    if (std::isfinite(r.exhausted_orbit))
      std::snprintf(buf, sizeof buf, "  propellant   exhausted at orbit %.6f\n", r.exhausted_orbit);
    else std::snprintf(buf, sizeof buf, "  propellant   not exhausted\n");
    s += buf;
  }
  for (const leo::HorizonResult& h : r.horizons) {
    std::snprintf(buf, sizeof buf,
                  "  horizon %-8g ACTBAND %.10f (r_min %.10f, r_max %.10f)  fuel %.10f  %ld burns, %ld slides  %s\n",
                  h.orbits, h.actband, h.r_min, h.r_max, h.fuel, h.burns, h.slides, leo::to_string(h.status));
    s += buf;
  }
  if (o.settle_window > 0.0 || o.until_settled) {
    if (r.settled)
      std::snprintf(buf, sizeof buf, "  settled      since orbit %.4f: ACTBAND %.10f, fuel per orbit %.6e\n",
                    r.settle_orbit, r.settled_actband, r.fuel_per_orbit);
    else std::snprintf(buf, sizeof buf, "  not settled  (the band last grew at orbit %.4f)\n", r.settle_orbit);
    s += buf;
  }
  if (spec.problem.dry_mass > 0.0 && std::isfinite(r.lifetime_orbits)) {
    std::snprintf(buf, sizeof buf, "  lifetime     %.4f orbits of propellant\n", r.lifetime_orbits);
    s += buf;
  }
  return s;
}

}  // namespace

int run_simulate(const std::string& config, const std::string& legacy, const json& flags, const std::string& series,
                 const std::string& arcs, bool as_json) {
  using namespace orbmaint;
  leo::SimulateRequest request;
  request.legacy = legacy;
  request.config = config;
  request.settings = flags;
  request.series = !series.empty();
  request.series_csv = series;
  request.arcs_csv = arcs;
  const leo::SimulateRun run = leo::run_simulation(request);
  const io::RunSpec& spec = run.spec;
  const leo::Result& r = run.result;
  const json& physical = run.physical;
  if (as_json) {
    json out = leo::simulate_json(run);
    if (!series.empty()) out["series"] = series;
    if (!arcs.empty()) out["arcs"] = arcs;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << io::result_to_text(r, spec.resolved) << mission_text(r, spec);
    if (!physical.empty())
      std::printf(
          "  in physical units: band %.4f km (radius %.4f ... %.4f km), fuel %.3f kg (FKT %.3f kg), thrust "
          "%.4f days (%.4f orbits)\n",
          physical["actband_km"].get<double>(), physical["r_min_km"].get<double>(), physical["r_max_km"].get<double>(),
          physical["fuel_kg"].get<double>(), physical["fkt_fuel_kg"].get<double>(),
          physical["thrust_time_days"].get<double>(), physical["thrust_time_orbits"].get<double>());
  }
  return 0;
}

}  // namespace orbmaint::cli
