// orbmaint/io/report.hpp: what a LEO run prints and writes (JSON summary, series CSV, text summary).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "orbmaint/leo/result.hpp"

namespace orbmaint::io {

// The `simulate --json` object: the result fields, "inputs" (a run file that reproduces the run)
// and "resolved" (every nondimensional number the run used).
nlohmann::json result_to_json(const leo::Result& r, const nlohmann::json& inputs, const nlohmann::json& resolved);

// Human-readable summary for the terminal.
std::string result_to_text(const leo::Result& r, const nlohmann::json& inputs);

// The series as CSV: header row, full double precision (written by output_file.hpp's writer).
std::string series_csv(const leo::Result& r);

// The thrusting arcs (sliding law) as CSV: orbit_begin, orbit_end, mode (burn or slide).
std::string arcs_csv(const leo::Result& r);

}  // namespace orbmaint::io
