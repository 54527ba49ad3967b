// orbmaint/io/config.hpp: run configuration from JSON files, the 1994 input file and command-line flags.
//
// Every source is turned into a flat JSON "layer" of settings; layers are merged in order
// (legacy file < JSON config < flags) and the merged layer is resolved once into a Problem and
// Options. Every output echoes both the inputs (a valid run file that reproduces the run) and the
// resolved nondimensional numbers. A dimensional "spacecraft" block (kg, m^2, N, s, km, kg/m^3)
// is converted with Appendix B of Gardner (1994) at resolve time.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "orbmaint/leo/problem.hpp"

namespace orbmaint::io {

using nlohmann::json;

// Default base radius: 6378.137 km + 260 km, the thesis's mapping altitude (docs/model.md section 1).
inline constexpr double kDefaultRbKm = 6638.137;
// Default gravitational parameter of a dimensional spacecraft block, km^3/s^2.
inline constexpr double kDefaultMuKm3S2 = 398600.4418;

// The time unit t_b = sqrt(r_b^3/mu), in seconds, of a (checked) dimensional spacecraft block with
// base radius rb_km: what converts nondimensional times of its results to seconds.
double time_unit_s(const json& spacecraft, double rb_km);

// The largest input file read (a run file, the 1994 input file).
inline constexpr std::size_t kMaxInputBytes = 64u << 20;

// The text of a regular file of at most kMaxInputBytes; otherwise InvalidInput(param, ...).
std::string read_text_file(const std::string& path, const std::string& param);

// Reads a run file: one JSON object, strictly (see io::parse_json_object); malformed or missing
// files throw InvalidInput(param, ...) naming the file.
json read_json_file(const std::string& path, const std::string& param = "config");

// Reads the Appendix D input file (nine lines, value then name) into a layer.
json read_legacy_input(const std::string& path);

// Checks a layer's keys and types, converts its "spacecraft" block and its band_km; throws
// InvalidInput("<where>.<key>", ...) on anything unknown, mistyped or conflicting.
json normalise_layer(const json& layer, const std::string& where);

// Applies a higher-priority layer on top of a lower one (a band_km overrides dr/eth and back).
json merge_layers(json base, const json& top);

struct RunSpec {
  leo::Problem problem;
  leo::Options options;
  json resolved;  // every number the run used, nondimensional (td ... eth, r_th, integrator settings)
  json inputs;    // the settings as given plus the defaults that applied: a run file that reproduces it
};

// Fills defaults, validates and returns the run.
RunSpec resolve(const json& merged);

// Appendix B conversion of a dimensional spacecraft (see normalise_layer for the keys).
json spacecraft_to_nondimensional(const json& spacecraft, const std::string& where);

}  // namespace orbmaint::io
