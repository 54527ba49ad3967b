// apps/cmd_simulate.cpp: orbmaint simulate, one LEO maintenance trajectory.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config.hpp"
#include "leo/cvode_sliding.hpp"
#include "output_file.hpp"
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
  } else {
    spec.options.print_interval = 0.0;  // nothing asked for: do not collect a series
    spec.resolved.erase("print_interval");
    spec.inputs.erase("print_interval");
  }
  // Both outputs are checked before the run and appear together. An existing CSV is replaced
  // (a series is cheap to recompute, unlike a catalogue).
  std::vector<io::OutputPath> wanted;
  if (!series.empty()) wanted.push_back({"series", series});
  if (!arcs.empty()) wanted.push_back({"arcs", arcs});
  io::OutputFiles outputs(wanted, {config, legacy});
  const leo::Result r = leo::run_trajectory(spec.problem, spec.options);
  std::size_t n_out = 0;
  if (!series.empty()) outputs.write(n_out++, io::series_csv(r));
  if (!arcs.empty()) outputs.write(n_out++, io::arcs_csv(r));
  if (n_out) outputs.commit();
  // A spacecraft given dimensionally also gets its results in km, kg and days: m_b is its mass,
  // r_b its base radius, t_b = sqrt(r_b^3/mu).
  json physical = json::object();
  if (merged.contains("spacecraft")) {
    const json& sc = merged["spacecraft"];
    const double rb = spec.resolved["rb_km"].get<double>(), mass = sc["mass_kg"].get<double>();
    const double tb_s = std::sqrt(rb * rb * rb / sc.value("mu_km3_s2", 398600.4418));
    physical = {{"actband_km", r.actband * rb},         {"r_min_km", r.r_min * rb},
                {"r_max_km", r.r_max * rb},             {"fuel_kg", r.fuel * mass},
                {"fkt_fuel_kg", r.fkt_fuel * mass},     {"thrust_time_days", r.thrust_time * tb_s / 86400.0},
                {"thrust_time_orbits", r.thrust_time / (2.0 * std::numbers::pi)}};
  }
  if (as_json) {
    json out = io::result_to_json(r, spec.inputs, spec.resolved);
    for (const auto& [k, v] : physical.items()) out[k] = v;
    add_mission_json(out, r, spec);
    if (!series.empty()) out["series"] = series;
    if (!arcs.empty()) out["arcs"] = arcs;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << io::result_to_text(r, spec.resolved) << mission_text(r, spec);
    if (!physical.empty())
      std::printf("  in physical units: band %.4f km (radius %.4f ... %.4f km), fuel %.3f kg (FKT %.3f kg), thrust "
                  "%.4f days (%.4f orbits)\n",
                  physical["actband_km"].get<double>(), physical["r_min_km"].get<double>(),
                  physical["r_max_km"].get<double>(), physical["fuel_kg"].get<double>(),
                  physical["fkt_fuel_kg"].get<double>(), physical["thrust_time_days"].get<double>(),
                  physical["thrust_time_orbits"].get<double>());
  }
  return 0;
}

}  // namespace orbmaint::cli
