// orbmaint/io/leo/simulate_run.hpp: one `orbmaint simulate` run, from its layers to its result.
//
// The layers (legacy file < run file < the call's settings), the series' print interval, the CSV
// outputs and the JSON object of the result are handled here for the command line and the Python
// module alike (apps/cmd_simulate.cpp also prints the result as text).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "orbmaint/io/config.hpp"
#include "orbmaint/leo/result.hpp"

namespace orbmaint::leo {

struct SimulateRequest {
  std::string legacy, config;  // the 1994 nine-line input and a run file, lowest layers first (empty: none)
  nlohmann::json settings = nlohmann::json::object();  // the top layer
  std::string settings_where = "--";                   // its name in messages: "--" names keys as flags, "config" as a run file's
  bool series = false;               // collect the series every print_interval orbits (0.1 unless set)
  std::string series_csv, arcs_csv;  // files to write the series and the arcs to (empty: none)
  // The names of print_interval and of the series switch in messages, as the front end spells them.
  std::string print_interval_param = "print-interval", series_option = "--series";
  // Options::stop_requested and stop_context for the run (none: it runs to its end).
  bool (*stop_requested)(void* context) = nullptr;
  void* stop_context = nullptr;
};

struct SimulateRun {
  nlohmann::json merged;  // the layers merged, before resolution
  io::RunSpec spec;
  Result result;
  // For a spacecraft given dimensionally, its results in km, kg and days (actband_km, r_min_km,
  // r_max_km, fuel_kg, fkt_fuel_kg, thrust_time_days, thrust_time_orbits); else empty.
  nlohmann::json physical = nlohmann::json::object();
};

// The layers merged and resolved; without `series` no series is collected and print_interval is
// left out of the reported settings. leo::InvalidInput for bad input.
SimulateRun simulate_spec(const SimulateRequest& q);

// simulate_spec, then the outputs checked (output_file.hpp), the trajectory, its physical units
// and the CSV files written together.
SimulateRun run_simulation(const SimulateRequest& q);

// The object `orbmaint simulate --json` prints, without the names of the CSV files: the result
// (io::result_to_json), its physical units, and the mission fields (propellant, horizons, settled
// band) of a run that asked for them.
nlohmann::json simulate_json(const SimulateRun& run);

}  // namespace orbmaint::leo
