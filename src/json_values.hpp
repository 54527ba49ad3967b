// src/json_values.hpp: numbers and grids from run files, with errors naming the key.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace orbmaint::io {

// A finite number; otherwise InvalidInput(where, ...).
double json_number(const nlohmann::json& v, const std::string& where);

// A grid: a number, a list of numbers, or {"start", "stop", "step"} (inclusive, step > 0 dividing
// stop - start, either direction; the values are start + (stop - start) k/(n-1), exact at both ends).
std::vector<double> json_values(const nlohmann::json& v, const std::string& where);

}  // namespace orbmaint::io
