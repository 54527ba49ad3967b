// apps/cmd_simulate.cpp: orbmaint simulate, one LEO maintenance trajectory.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "config.hpp"
#include "leo/cvode_sliding.hpp"
#include "report.hpp"

namespace orbmaint::cli {

namespace {

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The mission fields (propellant limit, horizons, settled band), only for the runs that asked for
// them: a run without those options prints exactly what it always printed.
void add_mission_json(json& out, const leo::Result& r, const io::RunSpec& spec) {
  const leo::Options& o = spec.options;
  const bool dry = spec.problem.dry_mass > 0.0;
  if (dry || r.status == leo::Status::propellant_exhausted) out["exhausted_orbit"] = number_or_null(r.exhausted_orbit);
  if (!o.horizons.empty()) {
    json hs = json::array();
    for (const leo::HorizonResult& h : r.horizons)
      hs.push_back({{"orbits", h.orbits}, {"actband", h.actband}, {"r_min", h.r_min}, {"r_max", h.r_max},
                    {"fuel", h.fuel}, {"burns", h.burns}, {"slides", h.slides}, {"status", leo::to_string(h.status)}});
    out["horizons"] = hs;
  }
  if (o.settle_window > 0.0 || o.until_settled) {
    out["settled"] = r.settled;
    out["settle_orbit"] = number_or_null(r.settle_orbit);
    out["settled_actband"] = number_or_null(r.settled_actband);
    out["fuel_per_orbit"] = number_or_null(r.fuel_per_orbit);
  }
  if (dry) out["lifetime_orbits"] = number_or_null(r.lifetime_orbits);
}

std::string mission_text(const leo::Result& r, const io::RunSpec& spec) {
  const leo::Options& o = spec.options;
  std::string s;
  char buf[512];
  if (spec.problem.dry_mass > 0.0 || r.status == leo::Status::propellant_exhausted) {
    if (std::isfinite(r.exhausted_orbit)) std::snprintf(buf, sizeof buf, "  propellant   exhausted at orbit %.6f\n", r.exhausted_orbit);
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
      std::snprintf(buf, sizeof buf, "  settled      since orbit %.4f: ACTBAND %.10f, fuel per orbit %.6e\n", r.settle_orbit,
                    r.settled_actband, r.fuel_per_orbit);
    else
      std::snprintf(buf, sizeof buf, "  not settled  (the band last grew at orbit %.4f)\n", r.settle_orbit);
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
  json merged = json::object();
  if (!legacy.empty()) merged = io::merge_layers(merged, io::normalise_layer(io::read_legacy_input(legacy), "legacy-input"));
  if (!config.empty()) merged = io::merge_layers(merged, io::normalise_layer(io::read_json_file(config), "config"));
  merged = io::merge_layers(merged, io::normalise_layer(flags, "flag"));
  if (!series.empty() && !merged.contains("print_interval")) merged["print_interval"] = 0.1;
  io::RunSpec spec = io::resolve(merged);
  if (!series.empty()) {
    if (spec.options.print_interval <= 0.0) throw leo::InvalidInput("print-interval", "must be > 0 orbits with --series");
    if (::access(directory_of(series).c_str(), W_OK) != 0)
      throw leo::InvalidInput("series", "directory of '" + series + "' does not exist or is not writable");
  } else {
    spec.options.print_interval = 0.0;  // nothing asked for: do not collect a series
    spec.resolved.erase("print_interval");
    spec.inputs.erase("print_interval");
  }
  if (!arcs.empty() && ::access(directory_of(arcs).c_str(), W_OK) != 0)
    throw leo::InvalidInput("arcs", "directory of '" + arcs + "' does not exist or is not writable");
  const leo::Result r = leo::run_trajectory(spec.problem, spec.options);
  if (!series.empty()) io::write_series_csv(series, r);
  if (!arcs.empty()) io::write_arcs_csv(arcs, r);
  if (as_json) {
    json out = io::result_to_json(r, spec.inputs, spec.resolved);
    add_mission_json(out, r, spec);
    if (!series.empty()) out["series"] = series;
    if (!arcs.empty()) out["arcs"] = arcs;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << io::result_to_text(r, spec.resolved) << mission_text(r, spec);
  }
  return 0;
}

}  // namespace orbmaint::cli
