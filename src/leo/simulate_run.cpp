// src/leo/simulate_run.cpp: the layers of a simulate run resolved and run (see simulate_run.hpp).

#include "orbmaint/io/leo/simulate_run.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "orbmaint/io/leo/cvode_sliding.hpp"
#include "orbmaint/io/output_file.hpp"
#include "orbmaint/io/report.hpp"
#include "json_values.hpp"

namespace orbmaint::leo {

namespace {

// A fault found once the layers are merged names a bare key ("dr"): name it as the layer that gave
// it (the topmost holding it: "--dr", "config.dr"), or as the band that set it ("--band-km: dr:
// ..."). A key no layer gave (a default, such as the decay floor) keeps its bare name.
InvalidInput named_by_layer(const InvalidInput& e, const std::vector<std::pair<nlohmann::json, std::string>>& layers) {
  const std::string& key = e.param();
  const std::string rest = std::string(e.what()).substr(key.size() + 2);
  for (auto layer = layers.rbegin(); layer != layers.rend(); ++layer) {
    const auto& [values, where] = *layer;
    if (values.contains(key)) return InvalidInput(io::key_path(where, key), rest);
    if ((key == "dr" || key == "eth") && values.contains("band_km"))
      return InvalidInput(io::key_path(where, "band_km"), e.what());
  }
  return e;
}

}  // namespace

SimulateRun simulate_spec(const SimulateRequest& q) {
  using nlohmann::json;
  SimulateRun run;
  json merged = json::object();
  std::vector<std::pair<json, std::string>> layers;  // lowest first
  if (!q.legacy.empty()) layers.emplace_back(io::normalise_layer(io::read_legacy_input(q.legacy), "legacy-input"), "legacy-input");
  if (!q.config.empty()) layers.emplace_back(io::normalise_layer(io::read_json_file(q.config), "config"), "config");
  layers.emplace_back(io::normalise_layer(q.settings, q.settings_where), q.settings_where);
  try {
    for (const auto& [values, where] : layers) merged = io::merge_layers(merged, values);
    if (q.series && !merged.contains("print_interval")) merged["print_interval"] = 0.1;
    run.spec = io::resolve(merged);
  } catch (const InvalidInput& e) {
    throw named_by_layer(e, layers);
  }
  if (q.series) {
    if (run.spec.options.print_interval <= 0.0)
      throw InvalidInput(q.print_interval_param, "must be > 0 orbits with " + q.series_option);
  } else {
    run.spec.options.print_interval = 0.0;  // nothing asked for: do not collect a series
    run.spec.resolved.erase("print_interval");
    run.spec.inputs.erase("print_interval");
  }
  run.merged = std::move(merged);
  return run;
}

namespace {

// A spacecraft given dimensionally also gets its results in km, kg and days: m_b is its mass,
// r_b its base radius, t_b = sqrt(r_b^3/mu).
nlohmann::json physical_units(const SimulateRun& run) {
  if (!run.merged.contains("spacecraft")) return nlohmann::json::object();
  const nlohmann::json& sc = run.merged["spacecraft"];
  const Result& r = run.result;
  const double rb = run.spec.resolved["rb_km"].get<double>(), mass = sc["mass_kg"].get<double>();
  const double tb_s = io::time_unit_s(sc, rb);
  return {{"actband_km", r.actband * rb},
          {"r_min_km", r.r_min * rb},
          {"r_max_km", r.r_max * rb},
          {"fuel_kg", r.fuel * mass},
          {"fkt_fuel_kg", r.fkt_fuel * mass},
          {"thrust_time_days", r.thrust_time * tb_s / 86400.0},
          {"thrust_time_orbits", r.thrust_time / (2.0 * std::numbers::pi)}};
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The mission fields (propellant limit, horizons, settled band), only for the runs that asked for
// them: a run without those options prints exactly what it always printed.
void add_mission_json(nlohmann::json& out, const Result& r, const io::RunSpec& spec) {
  const Options& o = spec.options;
  const bool dry = spec.problem.dry_mass > 0.0;
  if (dry || r.status == Status::propellant_exhausted) out["exhausted_orbit"] = number_or_null(r.exhausted_orbit);
  if (!o.horizons.empty()) {
    nlohmann::json hs = nlohmann::json::array();
    for (const HorizonResult& h : r.horizons)
      hs.push_back({{"orbits", h.orbits},
                    {"actband", h.actband},
                    {"r_min", h.r_min},
                    {"r_max", h.r_max},
                    {"fuel", h.fuel},
                    {"burns", h.burns},
                    {"slides", h.slides},
                    {"status", to_string(h.status)}});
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

}  // namespace

SimulateRun run_simulation(const SimulateRequest& q) {
  SimulateRun run = simulate_spec(q);
  // Both outputs are checked before the run and appear together. An existing CSV is replaced
  // (a series is cheap to recompute, unlike a catalogue).
  std::vector<io::OutputPath> wanted;
  if (!q.series_csv.empty()) wanted.push_back({"series", q.series_csv});
  if (!q.arcs_csv.empty()) wanted.push_back({"arcs", q.arcs_csv});
  // No file, no lock and no signal handler (a Python caller keeps its own).
  std::optional<io::OutputFiles> outputs;
  if (!wanted.empty()) outputs.emplace(wanted, std::vector<std::string>{q.config, q.legacy});
  Options options = run.spec.options;
  options.stop_requested = q.stop_requested;
  options.stop_context = q.stop_context;
  run.result = run_trajectory(run.spec.problem, options);
  run.physical = physical_units(run);
  std::size_t n_out = 0;
  if (!q.series_csv.empty()) outputs->write(n_out++, io::series_csv(run.result));
  if (!q.arcs_csv.empty()) outputs->write(n_out++, io::arcs_csv(run.result));
  if (outputs) outputs->commit();
  return run;
}

nlohmann::json simulate_json(const SimulateRun& run) {
  nlohmann::json out = io::result_to_json(run.result, run.spec.inputs, run.spec.resolved);
  for (const auto& [k, v] : run.physical.items()) out[k] = v;
  add_mission_json(out, run.result, run.spec);
  return out;
}

}  // namespace orbmaint::leo
