// src/config.cpp: configuration layers (see config.hpp).
#include "config.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace orbmaint::io {

using leo::InvalidInput;

namespace {

const std::set<std::string> kNumberKeys = {
    "td",   "bbar", "pbar",   "beta_bar", "alpha_deg", "r0",  "m0",  "dr",        "eth",        "band_km",
    "rb_km", "orbits", "tol", "steps_per_orbit", "print_interval", "decay_floor",
    "dry_mass", "settle_window"};
const std::set<std::string> kIntegerKeys = {"max_steps", "max_events"};
const std::set<std::string> kStringKeys = {"law", "integrator", "name", "description"};
const std::set<std::string> kSpacecraftKeys = {"mass_kg",      "area_m2",     "cd",          "thrust_n",
                                               "thrust_to_drag", "isp_s",     "rb_km",       "altitude_km",
                                               "rho_b_kg_m3",  "scale_height_km", "mu_km3_s2", "g0_m_s2",
                                               "dry_mass_kg", "propellant_kg"};
const std::set<std::string> kShapeKeys = {"td", "bbar", "pbar", "beta_bar"};

std::string join_keys(const std::set<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

double number_at(const json& obj, const std::string& key, const std::string& where) {
  const json& v = obj.at(key);
  if (!v.is_number()) throw InvalidInput(where + "." + key, "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InvalidInput(where + "." + key, "must be finite");
  return d;
}

double positive_at(const json& obj, const std::string& key, const std::string& where) {
  if (!obj.contains(key)) throw InvalidInput(where + "." + key, "is required");
  const double d = number_at(obj, key, where);
  if (!(d > 0.0)) throw InvalidInput(where + "." + key, "must be > 0");
  return d;
}

}  // namespace

json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput("config", "cannot open '" + path + "'");
  json j;
  try {
    in >> j;
  } catch (const json::parse_error& e) {
    throw InvalidInput("config", "'" + path + "' is not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
  if (!j.is_object()) throw InvalidInput("config", "'" + path + "' must hold a JSON object");
  return j;
}

json read_legacy_input(const std::string& path) {
  // The nine values of Appendix D, in order, with the names the printed file uses (O or 0 alike).
  struct Field {
    const char* names[2];
    const char* key;
  };
  static const Field fields[9] = {{{"R0BAR", "ROBAR"}, "r0"},        {{"M0BAR", "MOBAR"}, "m0"},
                                  {{"FORBIT", "FORBIT"}, "orbits"},  {{"STEP", "STEP"}, "step"},
                                  {{"PRNT", "PRNT"}, "print_interval"}, {{"BETABAR", "BETABAR"}, "beta_bar"},
                                  {{"TDBAR", "TDBAR"}, "td"},        {{"BBAR", "BBAR"}, "bbar"},
                                  {{"PBAR", "PBAR"}, "pbar"}};
  std::ifstream in(path);
  if (!in) throw InvalidInput("legacy-input", "cannot open '" + path + "'");
  json layer = json::object();
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string value, name;
    if (!(ls >> value)) continue;  // blank line
    if (n >= 9) throw InvalidInput("legacy-input", "'" + path + "' has more than nine value lines");
    ls >> name;
    const Field& f = fields[n];
    if (name != f.names[0] && name != f.names[1])
      throw InvalidInput("legacy-input", "line " + std::to_string(n + 1) + " of '" + path + "' must be the value of " +
                                             f.names[0] + ", found '" + name + "'");
    for (char& c : value)
      if (c == 'D' || c == 'd') c = 'E';
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(v))
      throw InvalidInput("legacy-input", std::string(f.names[0]) + " in '" + path + "' is not a number: '" + value + "'");
    if (std::string(f.key) == "step") {
      if (!(v > 0.0)) throw InvalidInput("legacy-input", "STEP in '" + path + "' must be > 0");
      layer["steps_per_orbit"] = 1.0 / v;
    } else {
      layer[f.key] = v;
    }
    ++n;
  }
  if (n != 9) throw InvalidInput("legacy-input", "'" + path + "' has " + std::to_string(n) + " value lines, expected 9");
  return layer;
}

json spacecraft_to_nondimensional(const json& sc, const std::string& where) {
  if (!sc.is_object()) throw InvalidInput(where, "must be an object");
  for (const auto& [k, v] : sc.items())
    if (!kSpacecraftKeys.count(k)) throw InvalidInput(where + "." + k, "unknown key (allowed: " + join_keys(kSpacecraftKeys) + ")");
  const double mass = positive_at(sc, "mass_kg", where);
  const double area = positive_at(sc, "area_m2", where);
  const double cd = positive_at(sc, "cd", where);
  const double isp = positive_at(sc, "isp_s", where);
  const double rho_b = positive_at(sc, "rho_b_kg_m3", where);
  const double scale_height = positive_at(sc, "scale_height_km", where);
  const double mu = sc.contains("mu_km3_s2") ? positive_at(sc, "mu_km3_s2", where) : 398600.4418;
  const double g0 = sc.contains("g0_m_s2") ? positive_at(sc, "g0_m_s2", where) : 9.80665;
  if (sc.contains("rb_km") == sc.contains("altitude_km"))
    throw InvalidInput(where + ".rb_km", "give exactly one of rb_km and altitude_km");
  const double rb_km = sc.contains("rb_km") ? positive_at(sc, "rb_km", where)
                                            : 6378.137 + positive_at(sc, "altitude_km", where);
  if (sc.contains("thrust_n") == sc.contains("thrust_to_drag"))
    throw InvalidInput(where + ".thrust_n", "give exactly one of thrust_n and thrust_to_drag");

  // Appendix B: B = m/(Cd A), B_bar = B/(rho_b r_b), beta_bar = r_b/H, p_bar = V_b/(g0 Isp),
  // D0 = rho_b V_b^2 Cd A / 2 (the drag on the circle at r_b), TD = T/D0.
  const double rb_m = rb_km * 1e3;
  const double vb_m_s = std::sqrt(mu / rb_km) * 1e3;
  const double ballistic = mass / (cd * area);
  const double d0_n = 0.5 * rho_b * vb_m_s * vb_m_s * cd * area;
  const double td = sc.contains("thrust_n") ? positive_at(sc, "thrust_n", where) / d0_n
                                            : positive_at(sc, "thrust_to_drag", where);
  json nd = {{"td", td},
             {"bbar", ballistic / (rho_b * rb_m)},
             {"pbar", vb_m_s / (g0 * isp)},
             {"beta_bar", rb_km / scale_height},
             {"rb_km", rb_km}};
  // The propellant limit in m_b (the spacecraft's mass at the start is the unit of mass).
  if (sc.contains("dry_mass_kg") && sc.contains("propellant_kg"))
    throw InvalidInput(where + ".dry_mass_kg", "give at most one of dry_mass_kg and propellant_kg");
  if (sc.contains("dry_mass_kg")) {
    const double dry = number_at(sc, "dry_mass_kg", where);
    if (!(dry >= 0.0 && dry < mass)) throw InvalidInput(where + ".dry_mass_kg", "must be in [0, mass_kg)");
    nd["dry_mass"] = dry / mass;
  } else if (sc.contains("propellant_kg")) {
    const double prop = number_at(sc, "propellant_kg", where);
    if (!(prop > 0.0 && prop <= mass)) throw InvalidInput(where + ".propellant_kg", "must be in (0, mass_kg]");
    nd["dry_mass"] = (mass - prop) / mass;
  }
  return nd;
}

json normalise_layer(const json& layer, const std::string& where) {
  if (!layer.is_object()) throw InvalidInput(where, "must be a JSON object");
  json out = json::object();
  for (const auto& [k, v] : layer.items()) {
    const std::string name = where + "." + k;
    if (kNumberKeys.count(k)) {
      (void)number_at(layer, k, where);
    } else if (kIntegerKeys.count(k)) {
      if (!v.is_number_integer()) throw InvalidInput(name, "must be an integer");
    } else if (kStringKeys.count(k)) {
      if (!v.is_string()) throw InvalidInput(name, "must be a string");
    } else if (k == "until_settled") {
      if (!v.is_boolean()) throw InvalidInput(name, "must be true or false");
    } else if (k == "horizons") {
      if (!v.is_array() || v.empty()) throw InvalidInput(name, "must be a non-empty list of numbers of orbits");
      for (const json& h : v)
        if (!h.is_number() || !std::isfinite(h.get<double>())) throw InvalidInput(name, "must be a list of finite numbers");
    } else if (k != "spacecraft") {
      throw InvalidInput(name, "unknown key (allowed: " +
                                   join_keys([] {
                                     std::set<std::string> all = kNumberKeys;
                                     all.insert(kIntegerKeys.begin(), kIntegerKeys.end());
                                     all.insert(kStringKeys.begin(), kStringKeys.end());
                                     all.insert({"spacecraft", "horizons", "until_settled"});
                                     return all;
                                   }()) +
                                   ")");
    }
    out[k] = v;
  }
  if (out.contains("band_km") && (out.contains("dr") || out.contains("eth")))
    throw InvalidInput(where + ".band_km", "conflicts with dr/eth: give the band or the control parameters");
  if (out.contains("spacecraft")) {
    for (const auto& k : kShapeKeys)
      if (out.contains(k)) throw InvalidInput(where + "." + k, "conflicts with spacecraft: give one or the other");
    if (out.contains("rb_km")) throw InvalidInput(where + ".rb_km", "conflicts with spacecraft: give it there");
    (void)spacecraft_to_nondimensional(out["spacecraft"], where + ".spacecraft");  // checked now, converted at resolve
  }
  return out;
}

json merge_layers(json base, const json& top) {
  const bool top_control = top.contains("dr") || top.contains("eth");
  if (top_control && base.contains("band_km")) {
    // Turn the lower band into dr/eth first, so a flag giving only one of them keeps the other.
    const double rb = base.value("rb_km", kDefaultRbKm);
    const leo::BandControl c = leo::control_for_band_km(base["band_km"].get<double>(), rb);
    base.erase("band_km");
    base["dr"] = c.dr;
    base["eth"] = c.eth;
  }
  if (top.contains("band_km")) {
    base.erase("dr");
    base.erase("eth");
  }
  bool top_shape = false;
  for (const auto& k : kShapeKeys) top_shape = top_shape || top.contains(k);
  if (top_shape && base.contains("spacecraft")) {
    // Same for a lower spacecraft overridden in part: keep the rest of its nondimensional values.
    const json nd = spacecraft_to_nondimensional(base["spacecraft"], "spacecraft");
    base.erase("spacecraft");
    for (const auto& [k, v] : nd.items()) base[k] = v;
  }
  if (top.contains("spacecraft"))
    for (const auto& k : kShapeKeys) base.erase(k);
  if (top.contains("spacecraft")) base.erase("rb_km");
  for (const auto& [k, v] : top.items()) base[k] = v;
  return base;
}

RunSpec resolve(const json& merged_in) {
  RunSpec spec;
  leo::Problem& p = spec.problem;
  leo::Options& o = spec.options;
  json merged = merged_in;
  json shape = merged;  // where td, bbar, pbar, beta_bar and rb_km come from
  if (merged.contains("spacecraft")) {
    const json nd = spacecraft_to_nondimensional(merged.at("spacecraft"), "spacecraft");
    for (const auto& [k, v] : nd.items()) shape[k] = v;
  }
  auto num = [](const json& from, const char* k, double& dst) {
    if (from.contains(k)) dst = from.at(k).get<double>();
  };
  num(shape, "td", p.sc.td);
  num(shape, "bbar", p.sc.bbar);
  num(shape, "pbar", p.sc.pbar);
  num(shape, "beta_bar", p.sc.beta_bar);
  num(merged, "alpha_deg", p.sc.alpha_deg);
  num(merged, "r0", p.r0);
  num(merged, "m0", p.m0);
  num(merged, "orbits", p.orbits);
  num(merged, "tol", o.tol);
  num(merged, "steps_per_orbit", o.steps_per_orbit);
  num(merged, "print_interval", o.print_interval);
  num(merged, "decay_floor", o.decay_floor);
  num(shape, "dry_mass", p.dry_mass);   // from the spacecraft block ...
  num(merged, "dry_mass", p.dry_mass);  // ... unless given directly
  num(merged, "settle_window", o.settle_window);
  if (merged.contains("horizons")) o.horizons = merged.at("horizons").get<std::vector<double>>();
  if (merged.contains("until_settled")) o.until_settled = merged.at("until_settled").get<bool>();
  if (merged.contains("max_steps")) o.max_steps = merged.at("max_steps").get<long>();
  if (merged.contains("max_events")) o.max_events = merged.at("max_events").get<long>();
  const double rb_km = shape.value("rb_km", kDefaultRbKm);
  if (merged.contains("band_km")) {
    const leo::BandControl c = leo::control_for_band_km(merged.at("band_km").get<double>(), rb_km);
    p.dr = c.dr;
    p.eth = c.eth;
  } else {
    num(merged, "dr", p.dr);
    num(merged, "eth", p.eth);
  }
  if (merged.contains("law")) {
    const std::string law = merged.at("law").get<std::string>();
    if (law == "sliding") o.law = leo::Law::sliding;
    else if (law == "legacy") o.law = leo::Law::legacy;
    else throw InvalidInput("law", "must be sliding or legacy, not '" + law + "'");
  }
  if (merged.contains("integrator")) {
    const std::string in = merged.at("integrator").get<std::string>();
    if (!leo::parse_integrator(in, o.integrator))
      throw InvalidInput("integrator", "must be dopri5, rk4, taylor, cvode or cvode-bdf, not '" + in + "'");
  }
  leo::validate(p, o);

  // Every number the run used, nondimensional.
  const bool fixed_step = o.law == leo::Law::legacy || !leo::uses_tolerance(o.integrator);
  json& r = spec.resolved;
  r = {{"td", p.sc.td},     {"bbar", p.sc.bbar},   {"pbar", p.sc.pbar}, {"beta_bar", p.sc.beta_bar},
       {"alpha_deg", p.sc.alpha_deg}, {"r0", p.r0}, {"m0", p.m0},      {"dr", p.dr},
       {"eth", p.eth},      {"r_th", p.r0 - p.dr}, {"orbits", p.orbits}, {"law", leo::to_string(o.law)},
       {"print_interval", o.print_interval}, {"max_steps", o.max_steps}, {"max_events", o.max_events}};
  if (fixed_step) r["steps_per_orbit"] = o.steps_per_orbit;
  if (o.law == leo::Law::sliding) {
    r["integrator"] = leo::to_string(o.integrator);
    if (!fixed_step) r["tol"] = o.tol;
    r["decay_floor"] = o.decay_floor;
    if (p.dry_mass > 0.0) r["dry_mass"] = p.dry_mass;
    if (!o.horizons.empty()) r["horizons"] = o.horizons;
    if (o.settle_window > 0.0) r["settle_window"] = o.settle_window;
    if (o.until_settled) r["until_settled"] = true;
  }
  if (merged.contains("band_km") || merged.contains("spacecraft")) r["rb_km"] = rb_km;

  // The inputs as given plus the defaults that applied: a valid run file that reproduces the run.
  json& in = spec.inputs;
  in = merged;
  for (const char* k : {"alpha_deg", "r0", "m0", "orbits", "law", "print_interval", "max_steps", "max_events"})
    in[k] = r[k];
  if (!merged.contains("spacecraft"))
    for (const char* k : {"td", "bbar", "pbar", "beta_bar"}) in[k] = r[k];
  if (!merged.contains("band_km"))
    for (const char* k : {"dr", "eth"}) in[k] = r[k];
  for (const char* k : {"steps_per_orbit", "integrator", "tol", "decay_floor"})
    if (r.contains(k)) in[k] = r[k];
  return spec;
}

}  // namespace orbmaint::io
