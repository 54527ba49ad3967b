// src/json_values.cpp: see json_values.hpp.
#include "json_values.hpp"

#include <cmath>

#include "orbmaint/leo/problem.hpp"

namespace orbmaint::io {

using leo::InvalidInput;
using nlohmann::json;

double json_number(const json& v, const std::string& where) {
  if (!v.is_number()) throw InvalidInput(where, "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InvalidInput(where, "must be finite");
  return d;
}

std::vector<double> json_values(const json& v, const std::string& where) {
  std::vector<double> out;
  if (v.is_number()) {
    out.push_back(json_number(v, where));
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(json_number(v[i], where + "[" + std::to_string(i) + "]"));
  } else if (v.is_object()) {
    for (const auto& [k, x] : v.items())
      if (k != "start" && k != "stop" && k != "step") throw InvalidInput(where + "." + k, "unknown key (allowed: start, stop, step)");
    for (const char* k : {"start", "stop", "step"})
      if (!v.contains(k)) throw InvalidInput(where + "." + k, "is required in a range");
    const double a = json_number(v["start"], where + ".start"), b = json_number(v["stop"], where + ".stop");
    const double s = json_number(v["step"], where + ".step");
    if (!(s > 0.0)) throw InvalidInput(where + ".step", "must be > 0");
    const double count = std::round(std::fabs(b - a) / s);
    if (std::fabs(count * s - std::fabs(b - a)) > 1e-9 * std::fmax(1.0, std::fabs(b - a)))
      throw InvalidInput(where + ".step", "must divide stop - start into whole steps");
    if (count > 1e6) throw InvalidInput(where + ".step", "gives more than a million values");
    const long n = static_cast<long>(count) + 1;
    for (long k = 0; k < n; ++k) out.push_back(n == 1 ? a : a + (b - a) * static_cast<double>(k) / (n - 1));
  } else {
    throw InvalidInput(where, "must be a number, a list of numbers or {start, stop, step}");
  }
  if (out.empty()) throw InvalidInput(where, "must not be empty");
  return out;
}

}  // namespace orbmaint::io
