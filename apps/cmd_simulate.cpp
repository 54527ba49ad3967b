// apps/cmd_simulate.cpp: orbmaint simulate, one LEO maintenance trajectory.

#include <unistd.h>

#include <iostream>
#include <string>

#include "commands.hpp"
#include "config.hpp"
#include "leo/cvode_sliding.hpp"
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
    if (!series.empty()) out["series"] = series;
    if (!arcs.empty()) out["arcs"] = arcs;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << io::result_to_text(r, spec.resolved);
  }
  return 0;
}

}  // namespace orbmaint::cli
