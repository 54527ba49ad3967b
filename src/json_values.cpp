// src/json_values.cpp: see json_values.hpp.
#include "json_values.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

namespace orbmaint::io {

using leo::InvalidInput;
using nlohmann::json;

namespace {

// Where the parser is, as a key path ("grid.td[2]"), kept from the parser's events so that a
// duplicate key or an out-of-range number can be named.
struct ParsePosition {
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index = 0;
  };
  std::vector<Frame> frames;
  bool top_closed = false;  // the top-level value is complete: what follows is trailing text

  std::string path(const std::string& param) const {
    std::string s = param;
    for (const Frame& f : frames) {
      if (f.object && !f.key.empty()) s += "." + f.key;
      if (!f.object) s += "[" + std::to_string(f.index) + "]";
    }
    return s;
  }
  void value_done() {
    if (frames.empty()) top_closed = true;
    else if (!frames.back().object) ++frames.back().index;
  }
};

// The digits after the decimal point of x's shortest round-trip decimal (2.5e-02 -> 3), or -1
// when x is not finite or needs more than 15 of them.
int decimal_places(double x) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific);
  if (ec != std::errc{} || !std::isfinite(x)) return -1;
  const std::string text(buf, end);                     // d.ddde[+-]XX
  const std::size_t e = text.find('e');
  const std::size_t dot = text.find('.');
  const int mantissa_decimals = dot == std::string::npos ? 0 : static_cast<int>(e - dot - 1);
  const int places = std::max(0, mantissa_decimals - std::stoi(text.substr(e + 1)));
  return places <= 15 ? places : -1;
}

// A range whose start, stop and step are short decimals (50, 0, 0.025) as the decimal values a
// person means: each start + k step is counted in whole units of the finest decimal place, then
// divided once, so it is the double nearest that decimal (17.95, not the 17.950000000000003 that
// interpolation gives). False, and nothing added, when the decimals are longer than 15 places, the
// units exceed 2^53 or the step does not divide the span in whole units; the caller interpolates.
bool decimal_range(double a, double b, double s, std::vector<double>& out) {
  const int pa = decimal_places(a), pb = decimal_places(b), ps = decimal_places(s);
  if (pa < 0 || pb < 0 || ps < 0) return false;
  const int places = std::max({pa, pb, ps});
  const double unit = std::pow(10.0, places);  // exact: 10^places < 2^53 for places <= 15
  const double ua = std::round(a * unit), ub = std::round(b * unit), us = std::round(s * unit);
  constexpr double kExact = 9007199254740992.0;  // 2^53: whole numbers below it are exact doubles
  if (!(std::fabs(ua) < kExact && std::fabs(ub) < kExact && us > 0.0 && us < kExact)) return false;
  // The rounded units must give back the given numbers, and the step must divide the span.
  if (ua / unit != a || ub / unit != b || us / unit != s) return false;
  const auto ia = static_cast<long long>(ua), ib = static_cast<long long>(ub), is = static_cast<long long>(us);
  if ((ib > ia ? ib - ia : ia - ib) % is != 0) return false;
  const long long dir = ib >= ia ? 1 : -1;
  for (long long u = ia;; u += dir * is) {
    out.push_back(static_cast<double>(u) / unit);
    if (u == ib) break;
  }
  return true;
}

// A bound as people write it: 1e12 rather than 1000000000000.
std::string bound_text(long v) {
  long p = 1;
  int e = 0;
  while (p < v && p <= 1'000'000'000'000'000L) {
    p *= 10;
    ++e;
  }
  return (p == v && e >= 4) ? "1e" + std::to_string(e) : std::to_string(v);
}

std::string join_choices(std::initializer_list<const char*> choices) {
  std::string s;
  std::size_t i = 0;
  for (const char* c : choices) {
    s += (i == 0 ? "" : (i + 1 == choices.size() ? " or " : ", "));
    s += c;
    ++i;
  }
  return s;
}

}  // namespace

json parse_json_object(const std::string& text, const std::string& param, const std::string& source) {
  ParsePosition pos;
  const json::parser_callback_t track = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        pos.frames.push_back({event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        ParsePosition::Frame& f = pos.frames.back();
        f.key = key;
        if (!f.keys.insert(key).second)
          throw InvalidInput(pos.path(param),
                             "appears twice in one object of " + source + " (each key may be given once)");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        pos.frames.pop_back();
        pos.value_done();
        break;
      case json::parse_event_t::value: pos.value_done(); break;
    }
    return true;
  };
  // The parser would take a NUL byte for the end of the text and ignore whatever follows it.
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw InvalidInput(param,
                       source + " holds a NUL byte (byte " + std::to_string(nul + 1) + "): a run file is JSON text");
  json j;
  try {
    j = json::parse(text, track);
  } catch (const json::out_of_range&) {
    throw InvalidInput(pos.path(param),
                       "a number in " + source + " is out of range (numbers must be finite doubles, |x| < 1.8e308)");
  } catch (const json::parse_error& e) {
    if (pos.top_closed)
      throw InvalidInput(param, source + " has text after its JSON object (byte " + std::to_string(e.byte) +
                                    "): it must hold one object only");
    throw InvalidInput(param, source + " is not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
  if (!j.is_object()) {
    const std::string type = j.type_name();
    throw InvalidInput(param,
                       source + " must hold a JSON object {...}, not " + (type == "array" ? "an " : "a ") + type);
  }
  return j;
}

std::string key_path(const std::string& where, const std::string& key) {
  if (where == kCommandLine) {
    std::string flag = "--" + key;
    for (char& c : flag)
      if (c == '_') c = '-';
    return flag;
  }
  return where.empty() ? key : where + "." + key;
}

void require_distinct(const std::vector<double>& x, const std::string& where) {
  // Sorted by value, then position (lists may hold a million values): a repeat is an equal
  // neighbour; the one named is the earliest repeat in the list, with its first occurrence.
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
  std::size_t repeat = x.size(), first = 0;
  for (std::size_t j = 1, run_start = 0; j < order.size(); ++j) {
    if (!(x[order[j]] == x[order[j - 1]])) {
      run_start = j;
      continue;
    }
    if (order[j] < repeat) {
      repeat = order[j];
      first = order[run_start];
    }
  }
  if (repeat == x.size()) return;
  const std::string key = where.substr(where.rfind('.') + 1);
  throw InvalidInput(where + "[" + std::to_string(repeat) + "]", "repeats " + key + "[" + std::to_string(first) + "] (" +
                                                                   leo::number_text(x[repeat]) + "): give each value once");
}

void check_keys(const json& v, const std::string& where, const std::set<std::string>& allowed) {
  if (!v.is_object()) throw InvalidInput(where, "must be a JSON object {...}");
  for (const auto& [k, x] : v.items())
    if (!allowed.count(k)) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InvalidInput(key_path(where, k), "unknown key (allowed: " + list + ")");
    }
}

double json_number(const json& v, const std::string& where) {
  if (!v.is_number()) throw InvalidInput(where, "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InvalidInput(where, "must be finite");
  return d;
}

double json_positive(const json& v, const std::string& where) {
  const double d = json_number(v, where);
  if (!(d > 0.0)) throw InvalidInput(where, "must be > 0");
  return d;
}

long json_integer(const json& v, const std::string& where, long lo, long hi) {
  const std::string range = "must be a whole number in [" + bound_text(lo) + ", " + bound_text(hi) + "]";
  if (!v.is_number()) throw InvalidInput(where, range);
  // Integers beyond a long and numbers like 1e8 alike: compared as doubles (exact up to 2^53, and
  // every bound here is far below that).
  const double d = v.get<double>();
  if (!std::isfinite(d) || d != std::floor(d) || d < static_cast<double>(lo) || d > static_cast<double>(hi))
    throw InvalidInput(where, range);
  return static_cast<long>(d);
}

std::string json_string(const json& v, const std::string& where) {
  if (!v.is_string()) throw InvalidInput(where, "must be a string");
  return v.get<std::string>();
}

bool json_boolean(const json& v, const std::string& where) {
  if (!v.is_boolean()) throw InvalidInput(where, "must be true or false");
  return v.get<bool>();
}

std::string json_choice(const json& v, const std::string& where, std::initializer_list<const char*> choices) {
  if (!v.is_string()) throw InvalidInput(where, "must be a string: " + join_choices(choices));
  const std::string s = v.get<std::string>();
  for (const char* c : choices)
    if (s == c) return s;
  throw InvalidInput(where, "must be " + join_choices(choices) + ", not '" + s + "'");
}

std::vector<double> json_values(const json& v, const std::string& where) {
  std::vector<double> out;
  if (v.is_number()) {
    out.push_back(json_number(v, where));
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(json_number(v[i], where + "[" + std::to_string(i) + "]"));
  } else if (v.is_object()) {
    for (const auto& [k, x] : v.items())
      if (k != "start" && k != "stop" && k != "step")
        throw InvalidInput(key_path(where, k), "unknown key (allowed: start, stop, step)");
    for (const char* k : {"start", "stop", "step"})
      if (!v.contains(k)) throw InvalidInput(key_path(where, k), "is required in a range");
    const double a = json_number(v["start"], key_path(where, "start")), b = json_number(v["stop"], key_path(where, "stop"));
    const double s = json_number(v["step"], key_path(where, "step"));
    if (!(s > 0.0)) throw InvalidInput(key_path(where, "step"), "must be > 0");
    const double count = std::round(std::fabs(b - a) / s);
    if (!std::isfinite(count) || std::fabs(count * s - std::fabs(b - a)) > 1e-9 * std::fmax(1.0, std::fabs(b - a)))
      throw InvalidInput(key_path(where, "step"), "must divide stop - start into whole steps");
    if (count + 1 > kMaxGridValues)
      throw InvalidInput(key_path(where, "step"), "gives more than a million values (at most 1e6)");
    const long n = static_cast<long>(count) + 1;
    if (!decimal_range(a, b, s, out))
      for (long k = 0; k < n; ++k) out.push_back(n == 1 ? a : a + (b - a) * static_cast<double>(k) / (n - 1));
  } else {
    throw InvalidInput(where, "must be a number, a list of numbers or {start, stop, step}");
  }
  if (out.empty()) throw InvalidInput(where, "must not be empty");
  return out;
}

void read_run_settings(const json& obj, const std::string& where, leo::Problem& p, leo::Options& o) {
  auto num = [&](const char* k, double& dst) {
    if (obj.contains(k)) dst = json_number(obj.at(k), key_path(where, k));
  };
  num("alpha_deg", p.sc.alpha_deg);
  num("beta_bar", p.sc.beta_bar);
  num("r0", p.r0);
  num("m0", p.m0);
  num("orbits", p.orbits);
  num("tol", o.tol);
  num("steps_per_orbit", o.steps_per_orbit);
  num("decay_floor", o.decay_floor);
  if (obj.contains("max_steps"))
    o.max_steps = json_integer(obj.at("max_steps"), key_path(where, "max_steps"), 1, leo::kMaxBudget);
  if (obj.contains("max_events"))
    o.max_events = json_integer(obj.at("max_events"), key_path(where, "max_events"), 1, leo::kMaxBudget);
  if (obj.contains("law"))
    o.law = json_choice(obj.at("law"), key_path(where, "law"), {"sliding", "legacy"}) == "sliding" ? leo::Law::sliding
                                                                                                   : leo::Law::legacy;
  if (obj.contains("integrator")) {
    const std::string name = json_choice(obj.at("integrator"), key_path(where, "integrator"),
                                         {"dopri5", "rk4", "taylor", "cvode", "cvode-bdf"});
    leo::parse_integrator(name, o.integrator);
  }
}

void refuse_unused_by_legacy_law(const json& obj, const std::string& where, const leo::Options& o) {
  if (o.law != leo::Law::legacy) return;
  for (const char* k : {"integrator", "tol", "decay_floor"})
    if (obj.contains(k))
      throw InvalidInput(key_path(where, k), "applies to the sliding law only (the legacy law takes the 1994 program's "
                                             "fixed RK4 steps, steps_per_orbit)");
}

}  // namespace orbmaint::io
