// apps/cmd_simulate.cpp: orbmaint simulate, one LEO maintenance trajectory.

#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config.hpp"
#include "leo/cvode_sliding.hpp"
#include "output_file.hpp"
#include "report.hpp"

namespace orbmaint::cli {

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
  std::size_t k = 0;
  if (!series.empty()) outputs.write(k++, io::series_csv(r));
  if (!arcs.empty()) outputs.write(k++, io::arcs_csv(r));
  if (k) outputs.commit();
  if (as_json) {
    json out = io::result_to_json(r, spec.inputs, spec.resolved);
    if (!series.empty()) out["series"] = series;
    if (!arcs.empty()) out["arcs"] = arcs;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << io::result_to_text(r, spec.resolved);
  }
  return 0;
}

}  // namespace orbmaint::cli
