// src/config.cpp: configuration layers (see config.hpp).
#include "orbmaint/io/config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "json_values.hpp"

namespace orbmaint::io {

using leo::InvalidInput;

namespace {

// Keys of the simulate run file beyond the shared run settings (json_values.hpp).
const std::set<std::string> kNumberKeys = {"td",      "bbar",  "pbar",           "dr",       "eth",
                                           "band_km", "rb_km", "print_interval", "dry_mass", "settle_window"};
// The mission keys: horizons (a list of orbits) and until_settled (true/false).
const std::set<std::string> kMissionKeys = {"horizons", "until_settled"};
const std::set<std::string> kStringKeys = {"name", "description"};
const std::set<std::string> kSpacecraftKeys = {"mass_kg",   "area_m2", "cd",          "thrust_n",     "thrust_to_drag",
                                               "isp_s",     "rb_km",   "altitude_km", "rho_b_kg_m3",  "scale_height_km",
                                               "mu_km3_s2", "g0_m_s2", "dry_mass_kg", "propellant_kg"};
const std::set<std::string> kShapeKeys = {"td", "bbar", "pbar", "beta_bar"};

std::string join_keys(const std::set<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

double positive_at(const json& obj, const std::string& key, const std::string& where) {
  if (!obj.contains(key)) throw InvalidInput(key_path(where, key), "is required");
  return io::json_positive(obj.at(key), key_path(where, key));
}

// Every key a simulate run file may hold.
std::set<std::string> all_keys() {
  std::set<std::string> all = kNumberKeys;
  for (const auto* group : {&kStringKeys, &kRunSettingNumbers, &kRunSettingIntegers, &kRunSettingChoices})
    all.insert(group->begin(), group->end());
  all.insert(kMissionKeys.begin(), kMissionKeys.end());
  all.insert("spacecraft");
  return all;
}

}  // namespace

std::string read_text_file(const std::string& path, const std::string& param) {
  // Only regular files: a device or a pipe could be read forever or block.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InvalidInput(param, "cannot open '" + path + "' (not a regular file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(param, "cannot open '" + path + "'");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxInputBytes) throw InvalidInput(param, "'" + path + "' is larger than 64 MiB");
  }
  if (in.bad()) throw InvalidInput(param, "cannot read '" + path + "'");
  return text;
}

json read_json_file(const std::string& path, const std::string& param) {
  return parse_json_object(read_text_file(path, param), param, "'" + path + "'");
}

json read_legacy_input(const std::string& path) {
  // The nine values of Appendix D, in order, with the names the printed file uses (O or 0 alike).
  struct Field {
    const char* names[2];
    const char* key;
  };
  static const Field fields[9] = {
      {{"R0BAR", "ROBAR"}, "r0"}, {{"M0BAR", "MOBAR"}, "m0"},           {{"FORBIT", "FORBIT"}, "orbits"},
      {{"STEP", "STEP"}, "step"}, {{"PRNT", "PRNT"}, "print_interval"}, {{"BETABAR", "BETABAR"}, "beta_bar"},
      {{"TDBAR", "TDBAR"}, "td"}, {{"BBAR", "BBAR"}, "bbar"},           {{"PBAR", "PBAR"}, "pbar"}};
  std::istringstream in(read_text_file(path, "legacy-input"));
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
      throw InvalidInput("legacy-input",
                         std::string(f.names[0]) + " in '" + path + "' is not a number: '" + value + "'");
    if (std::string(f.key) == "step") {
      if (!(v > 0.0)) throw InvalidInput("legacy-input", "STEP in '" + path + "' must be > 0");
      layer["steps_per_orbit"] = 1.0 / v;
    } else {
      layer[f.key] = v;
    }
    ++n;
  }
  if (n != 9)
    throw InvalidInput("legacy-input", "'" + path + "' has " + std::to_string(n) + " value lines, expected 9");
  return layer;
}

double time_unit_s(const json& spacecraft, double rb_km) {
  return std::sqrt(rb_km * rb_km * rb_km / spacecraft.value("mu_km3_s2", kDefaultMuKm3S2));
}

json spacecraft_to_nondimensional(const json& sc, const std::string& where) {
  if (!sc.is_object()) throw InvalidInput(where, "must be an object");
  for (const auto& [k, v] : sc.items())
    if (!kSpacecraftKeys.count(k))
      throw InvalidInput(key_path(where, k), "unknown key (allowed: " + join_keys(kSpacecraftKeys) + ")");
  const double mass = positive_at(sc, "mass_kg", where);
  const double area = positive_at(sc, "area_m2", where);
  const double cd = positive_at(sc, "cd", where);
  const double isp = positive_at(sc, "isp_s", where);
  const double rho_b = positive_at(sc, "rho_b_kg_m3", where);
  const double scale_height = positive_at(sc, "scale_height_km", where);
  const double mu = sc.contains("mu_km3_s2") ? positive_at(sc, "mu_km3_s2", where) : kDefaultMuKm3S2;
  const double g0 = sc.contains("g0_m_s2") ? positive_at(sc, "g0_m_s2", where) : 9.80665;
  if (sc.contains("rb_km") == sc.contains("altitude_km"))
    throw InvalidInput(key_path(where, "rb_km"), "give exactly one of rb_km and altitude_km");
  const double rb_km =
      sc.contains("rb_km") ? positive_at(sc, "rb_km", where) : 6378.137 + positive_at(sc, "altitude_km", where);
  if (sc.contains("thrust_n") == sc.contains("thrust_to_drag"))
    throw InvalidInput(key_path(where, "thrust_n"), "give exactly one of thrust_n and thrust_to_drag");

  // Appendix B: B = m/(Cd A), B_bar = B/(rho_b r_b), beta_bar = r_b/H, p_bar = V_b/(g0 Isp),
  // D0 = rho_b V_b^2 Cd A / 2 (the drag on the circle at r_b), TD = T/D0.
  const double rb_m = rb_km * 1e3;
  const double vb_m_s = std::sqrt(mu / rb_km) * 1e3;
  const double ballistic = mass / (cd * area);
  const double d0_n = 0.5 * rho_b * vb_m_s * vb_m_s * cd * area;
  const double td =
      sc.contains("thrust_n") ? positive_at(sc, "thrust_n", where) / d0_n : positive_at(sc, "thrust_to_drag", where);
  json nd = {{"td", td},
             {"bbar", ballistic / (rho_b * rb_m)},
             {"pbar", vb_m_s / (g0 * isp)},
             {"beta_bar", rb_km / scale_height},
             {"rb_km", rb_km}};
  // The propellant limit in m_b (the spacecraft's mass at the start is the unit of mass).
  if (sc.contains("dry_mass_kg") && sc.contains("propellant_kg"))
    throw InvalidInput(key_path(where, "dry_mass_kg"), "give at most one of dry_mass_kg and propellant_kg");
  if (sc.contains("dry_mass_kg")) {
    const double dry = json_number(sc.at("dry_mass_kg"), key_path(where, "dry_mass_kg"));
    if (!(dry >= 0.0 && dry < mass)) throw InvalidInput(key_path(where, "dry_mass_kg"), "must be in [0, mass_kg)");
    nd["dry_mass"] = dry / mass;
  } else if (sc.contains("propellant_kg")) {
    const double prop = json_number(sc.at("propellant_kg"), key_path(where, "propellant_kg"));
    if (!(prop > 0.0 && prop <= mass)) throw InvalidInput(key_path(where, "propellant_kg"), "must be in (0, mass_kg]");
    nd["dry_mass"] = (mass - prop) / mass;
  }
  return nd;
}

json normalise_layer(const json& layer, const std::string& where) {
  check_keys(layer, where, all_keys());
  for (const auto& [k, v] : layer.items()) {
    const std::string name = key_path(where, k);
    if (k == "rb_km") (void)json_positive(v, name);
    else if (kNumberKeys.count(k)) (void)json_number(v, name);
    else if (kStringKeys.count(k)) (void)json_string(v, name);
    else if (k == "until_settled") (void)json_boolean(v, name);
    else if (k == "horizons") {
      if (!v.is_array() || v.empty()) throw InvalidInput(name, "must be a non-empty list of numbers of orbits");
      for (std::size_t i = 0; i < v.size(); ++i) (void)json_number(v[i], name + "[" + std::to_string(i) + "]");
    }
  }
  leo::Problem scratch_problem;
  leo::Options scratch_options;
  read_run_settings(layer, where, scratch_problem, scratch_options);  // their types and choices
  json out = layer;
  if (out.contains("band_km") && (out.contains("dr") || out.contains("eth")))
    throw InvalidInput(key_path(where, "band_km"), "conflicts with dr/eth: give the band or the control parameters");
  if (out.contains("spacecraft")) {
    for (const auto& k : kShapeKeys)
      if (out.contains(k)) throw InvalidInput(key_path(where, k), "conflicts with spacecraft: give one or the other");
    if (out.contains("rb_km")) throw InvalidInput(key_path(where, "rb_km"), "conflicts with spacecraft: give it there");
    const json& sc = out["spacecraft"];
    if (out.contains("dry_mass") && sc.is_object() && (sc.contains("dry_mass_kg") || sc.contains("propellant_kg")))
      throw InvalidInput(key_path(where, "dry_mass"),
                         "conflicts with spacecraft." + std::string(sc.contains("dry_mass_kg") ? "dry_mass_kg" : "propellant_kg") +
                             ": give one or the other");
    (void)spacecraft_to_nondimensional(out["spacecraft"], key_path(where, "spacecraft"));  // checked now, converted at resolve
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
  // A dry mass in the upper spacecraft overrides a lower layer's nondimensional one.
  if (top.contains("spacecraft") && top["spacecraft"].is_object() &&
      (top["spacecraft"].contains("dry_mass_kg") || top["spacecraft"].contains("propellant_kg")))
    base.erase("dry_mass");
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
    // A spacecraft fixes r_b (its altitude) and the unit of mass (its mass_kg), whichever layers
    // gave what: an r_b beside it would be ignored, an m0 other than 1 would scale every kg wrongly
    // (1 is what every run's inputs hold).
    if (merged.contains("rb_km"))
      throw InvalidInput("rb_km", "conflicts with the spacecraft: give its altitude_km or rb_km there");
    if (merged.contains("m0") && json_number(merged.at("m0"), "m0") != 1.0)
      throw InvalidInput("m0", "conflicts with the spacecraft: its mass_kg is the unit of mass, m0 = 1");
    const json nd = spacecraft_to_nondimensional(merged.at("spacecraft"), "spacecraft");
    for (const auto& [k, v] : nd.items()) shape[k] = v;
  }
  auto num = [](const json& from, const char* k, double& dst) {
    if (from.contains(k)) dst = json_number(from.at(k), k);
  };
  num(shape, "td", p.sc.td);
  num(shape, "bbar", p.sc.bbar);
  num(shape, "pbar", p.sc.pbar);
  read_run_settings(shape, "", p, o);
  refuse_unused_by_legacy_law(merged, "", o);
  num(merged, "print_interval", o.print_interval);
  double rb_km = kDefaultRbKm;
  if (shape.contains("rb_km")) rb_km = json_positive(shape.at("rb_km"), "rb_km");
  num(shape, "dry_mass", p.dry_mass);   // from the spacecraft block ...
  num(merged, "dry_mass", p.dry_mass);  // ... unless given directly
  num(merged, "settle_window", o.settle_window);
  if (merged.contains("horizons")) o.horizons = merged.at("horizons").get<std::vector<double>>();
  if (merged.contains("until_settled")) o.until_settled = merged.at("until_settled").get<bool>();
  if (merged.contains("band_km")) {
    const leo::BandControl c = leo::control_for_band_km(json_number(merged.at("band_km"), "band_km"), rb_km);
    p.dr = c.dr;
    p.eth = c.eth;
  } else {
    num(merged, "dr", p.dr);
    num(merged, "eth", p.eth);
  }
  leo::validate(p, o);

  // Every number the run used, nondimensional.
  const bool fixed_step = o.law == leo::Law::legacy || !leo::uses_tolerance(o.integrator);
  json& r = spec.resolved;
  r = {{"td", p.sc.td},
       {"bbar", p.sc.bbar},
       {"pbar", p.sc.pbar},
       {"beta_bar", p.sc.beta_bar},
       {"alpha_deg", p.sc.alpha_deg},
       {"r0", p.r0},
       {"m0", p.m0},
       {"dr", p.dr},
       {"eth", p.eth},
       {"r_th", p.r0 - p.dr},
       {"orbits", p.orbits},
       {"law", leo::to_string(o.law)},
       {"print_interval", o.print_interval},
       {"max_steps", o.max_steps},
       {"max_events", o.max_events}};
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
