// src/leo/lookup_request.cpp: a lookup request answered as JSON (see lookup_request.hpp).

#include "orbmaint/io/leo/lookup_request.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/cvode_sliding.hpp"

namespace orbmaint::leo {

using nlohmann::json;

namespace {

// A result's physical units: km from the catalogue's r_b; kg and days only for a spacecraft
// given dimensionally (its mass is m_b, t_b = sqrt(r_b^3/mu)).
struct Units {
  double rb_km = 0;
  bool dimensional = false;
  double mass_kg = 0, tb_s = 0;
};

void add_units(json& js, const Units& u, double actband, double fuel, double fkt_fuel) {
  js["actband_km"] = actband * u.rb_km;
  if (!u.dimensional) return;
  js["fuel_kg"] = fuel * u.mass_kg;
  js["fkt_fuel_kg"] = fkt_fuel * u.mass_kg;
}

void add_setting(json& js, const SimulatedSetting& s, const Units& u, const std::string& prefix) {
  js[prefix + "fuel"] = s.fuel;
  js[prefix + "fkt_fuel"] = s.fkt_fuel;
  js[prefix + "r_min"] = s.r_min;
  js[prefix + "r_max"] = s.r_max;
  js[prefix + "r_min_km"] = s.r_min * u.rb_km;
  js[prefix + "r_max_km"] = s.r_max * u.rb_km;
  js[prefix + "thrust_time"] = s.thrust_time;
  js[prefix + "thrust_time_orbits"] = s.thrust_time / (2.0 * std::numbers::pi);
  js[prefix + "burns"] = s.burns;
  js[prefix + "slides"] = s.slides;
  if (u.dimensional) {
    js[prefix + "fuel_kg"] = s.fuel * u.mass_kg;
    js[prefix + "fkt_fuel_kg"] = s.fkt_fuel * u.mass_kg;
    js[prefix + "thrust_time_days"] = s.thrust_time * u.tb_s / 86400.0;
  }
}

// A spacecraft file describes a spacecraft that the catalogue answers for only where it shares the
// catalogue's fixed settings: its atmosphere (beta_bar), thrust angle, r_b, initial mass, law and
// span. Any it gives otherwise is refused (the answer would be for another spacecraft). Its
// propellant may differ: solutions that need more are marked (propellant_short).
void check_spacecraft_constants(const CatalogueSpec& spec, const json& sc, bool settled) {
  if (sc.is_null()) return;
  const auto refuse = [](const std::string& what, double got, double want) {
    throw InvalidInput("spacecraft", "its " + what + " " + number_text(got) + " is not the catalogue's " +
                                         number_text(want) +
                                         ": the catalogue answers for its own; build one with that value");
  };
  const Problem& b = spec.base;
  if (sc.contains("beta_bar") && std::fabs(sc["beta_bar"].get<double>() / b.sc.beta_bar - 1.0) > 1e-6)
    refuse("beta_bar (r_b / scale height)", sc["beta_bar"].get<double>(), b.sc.beta_bar);
  if (sc.contains("alpha_deg") && sc["alpha_deg"].get<double>() != b.sc.alpha_deg)
    refuse("alpha_deg", sc["alpha_deg"].get<double>(), b.sc.alpha_deg);
  if (sc.contains("rb_km") && std::fabs(sc["rb_km"].get<double>() / spec.rb_km - 1.0) > 1e-9)
    refuse("r_b (km)", sc["rb_km"].get<double>(), spec.rb_km);
  // The catalogue's runs stop thrusting at its dry mass: for a spacecraft that carries more, its
  // later horizons (and any exhaustion) would be another spacecraft's.
  if (b.dry_mass > 0.0 && sc["dry_mass"].get<double>() < b.dry_mass)
    throw InvalidInput("spacecraft", "carries more propellant (dry mass " + number_text(sc["dry_mass"].get<double>()) +
                                         " m_b) than the catalogue's runs (dry mass " + number_text(b.dry_mass) +
                                         "): build a catalogue with its dry mass");
  if (sc.contains("m0") && sc["m0"].get<double>() != b.m0) refuse("m0", sc["m0"].get<double>(), b.m0);
  if (sc.contains("r0") && sc["r0"].get<double>() != b.r0) refuse("r0", sc["r0"].get<double>(), b.r0);
  if (sc.contains("law") && sc["law"].get<std::string>() != to_string(spec.options.law))
    throw InvalidInput("spacecraft", "its law " + sc["law"].get<std::string>() + " is not the catalogue's " +
                                         to_string(spec.options.law));
  if (!settled && sc.contains("orbits") && sc["orbits"].get<double>() != b.orbits)
    throw InvalidInput("spacecraft", "its orbits " + number_text(sc["orbits"].get<double>()) +
                                         " are not the span answered, " + number_text(b.orbits) +
                                         " orbits: drop orbits from the file, or use --horizon with a catalogue "
                                         "that has that horizon");
}

// Relative slack of "within the request": a band more than this above it has grown past it.
constexpr double kBandSlack = 1e-3;

bool settle_detection(const Catalogue& cat) {
  return cat.mission_options.settle_window > 0.0 || cat.mission_options.until_settled;
}

// One grid solution re-simulated as the catalogue ran it (to its last horizon, with its settle
// detection), with `extra` orbits (> 0) added to the horizons: its band over [0, extra] too.
Result mission_run(const Catalogue& cat, double td, double bbar, double pbar, double dr, double extra) {
  Problem p = cat.spec.base;
  p.sc.td = td;
  p.sc.bbar = bbar;
  p.sc.pbar = pbar;
  p.dr = dr;
  p.eth = eth_for_dr(dr);
  p.orbits = cat.mission_run_orbits;
  Options o = cat.mission_options;
  if (extra > 0.0 && std::find(o.horizons.begin(), o.horizons.end(), extra) == o.horizons.end()) {
    o.horizons.push_back(extra);
    std::sort(o.horizons.begin(), o.horizons.end());
  }
  return run_trajectory(p, o);
}

// Nothing to report (NaN) is null, in the CLI's JSON and the Python module's dict alike.
json value_or_null(double x) { return std::isnan(x) ? json(nullptr) : json(x); }

const HorizonResult* horizon_at(const Result& r, double orbits) {
  for (const HorizonResult& h : r.horizons)
    if (h.orbits == orbits) return &h;
  return nullptr;
}

double band_at(const Result& r, double orbits) {
  const HorizonResult* h = horizon_at(r, orbits);
  return h ? h->actband : std::nan("");
}

double fuel_at(const Result& r, double orbits) {
  const HorizonResult* h = horizon_at(r, orbits);
  return h ? h->fuel : std::nan("");
}

// The configuration nearest to (td, bbar, pbar) by the largest relative difference of the three,
// as a hint: a spacecraft given in physical units rounds its way off its configuration.
std::string nearest_configuration(const CatalogueSpec& spec, double td, double bbar, double pbar) {
  std::size_t near = 0;
  double near_off = HUGE_VAL;
  for (std::size_t i = 0; i < spec.n_config(); ++i) {
    const double off = std::max({std::fabs(td / spec.td[i] - 1.0), std::fabs(bbar / spec.bbar[i] - 1.0),
                                 std::fabs(pbar / spec.pbar[i] - 1.0)});
    if (off < near_off) near = i, near_off = off;
  }
  char off_text[32];
  std::snprintf(off_text, sizeof off_text, "%.2g", near_off);
  return "the nearest, " + spec.label[near] + " (T/D " + number_text(spec.td[near]) + ", B_bar " +
         number_text(spec.bbar[near]) + ", p_bar " + number_text(spec.pbar[near]) + "), differs by up to " + off_text +
         " relative";
}

// A value read from a --spacecraft file is named by the file and its key there
// (`spacecraft: spacecraft.mass_kg: must be > 0`, `spacecraft: td: outside ...`), not as the flag
// of the same name that the user did not give.
template <class F>
auto naming_file_values(const LookupSpacecraft& sc, F&& f) {
  try {
    return f();
  } catch (const InvalidInput& e) {
    if (sc.file_constants.is_null()) throw;
    throw InvalidInput("spacecraft", e.what());
  }
}

}  // namespace

Catalogue load_lookup_catalogue(const std::string& path, double horizon_orbits, bool settled) {
  if (settled && horizon_orbits != 0.0)
    throw InvalidInput("settled", "answers from the settled band: give either --settled or --horizon");
  Catalogue cat = Catalogue::open(path, horizon_orbits);
  if (!settled) return cat;
  if (!settle_detection(cat) || !cat.mission_values)
    throw InvalidInput("settled",
                       "needs a catalogue with settle values (settle_window or until_settled in its run "
                       "file), '" +
                           path + "' has none");
  // The fuel and radii beside the settled band are the last horizon's.
  if (!cat.horizons.empty() && cat.horizon + 1 != cat.horizons.size()) cat = Catalogue::open(path, cat.horizons.back());
  cat.settled = true;
  return cat;
}

std::vector<std::size_t> lookup_configurations(const CatalogueSpec& spec, const LookupRequest& q, LookupSpacecraft sc) {
  check_spacecraft_constants(spec, sc.file_constants, q.settled);  // before any value of the grid
  const std::size_t config = grid_configuration(spec, q, sc);
  if (config < spec.n_config()) return {config};
  if (q.settled || q.mission_orbits != 0.0) return {};
  return naming_file_values(sc, [&] { return grid_cell(spec, sc.td, sc.bbar, sc.pbar).configs; });
}

LookupSpacecraft lookup_spacecraft(const LookupRequest& q) {
  if (!std::isfinite(q.band) || !(q.band > 0.0)) throw InvalidInput(q.band_param, "must be a finite actual band > 0");
  if (q.scan_points != 0 && (q.scan_points < 2 || q.scan_points > 1000000))
    throw InvalidInput("scan-points", "must be an integer in [2, 1000000]");
  if (q.scan_points != 0 && !q.label.empty())  // a label is a grid configuration: nothing is scanned
    throw InvalidInput("scan-points", "applies off the grid only: a label is answered from the catalogue");
  LookupSpacecraft sc{q.td, q.bbar, q.pbar, false, 0, 0, nullptr};
  json file = q.spacecraft;
  if (!q.spacecraft_file.empty()) {
    try {
      file = io::read_json_file(q.spacecraft_file, "spacecraft");
    } catch (const InvalidInput& e) {
      // A key of the file (`spacecraft.td` from the reader) is named as the file's other faults are.
      const std::string at = "spacecraft.";
      if (e.param().rfind(at, 0) != 0) throw;
      throw InvalidInput("spacecraft", std::string(e.what()).substr(at.size()));
    }
  }
  if (!file.is_null()) {
    sc.file_constants = json::object();  // from a file: its values are named as its (naming_file_values)
    const json layer = naming_file_values(sc, [&] { return io::normalise_layer(file, ""); });
    if (!layer.contains("spacecraft"))
      for (const char* k : {"td", "bbar", "pbar"})
        if (!layer.contains(k))
          throw InvalidInput("spacecraft", std::string(k) +
                                               ": is required (give td, bbar and pbar, or a dimensional "
                                               "\"spacecraft\" block)");
    const io::RunSpec run = naming_file_values(sc, [&] { return io::resolve(layer); });
    sc.td = run.problem.sc.td;
    sc.bbar = run.problem.sc.bbar;
    sc.pbar = run.problem.sc.pbar;
    // What the file gives itself, not by default, is checked against the catalogue's
    // (check_spacecraft_constants): a dimensional block always gives beta_bar (its scale height) and r_b.
    sc.file_constants = json::object();
    if (layer.contains("beta_bar") || layer.contains("spacecraft")) sc.file_constants["beta_bar"] = run.problem.sc.beta_bar;
    if (layer.contains("alpha_deg")) sc.file_constants["alpha_deg"] = run.problem.sc.alpha_deg;
    if (run.resolved.contains("rb_km")) sc.file_constants["rb_km"] = run.resolved["rb_km"].get<double>();
    sc.file_constants["dry_mass"] = run.problem.dry_mass;  // 0: none, the whole mass is propellant
    if (layer.contains("m0")) sc.file_constants["m0"] = run.problem.m0;
    if (layer.contains("r0")) sc.file_constants["r0"] = run.problem.r0;
    if (layer.contains("law")) sc.file_constants["law"] = to_string(run.options.law);
    if (layer.contains("orbits")) sc.file_constants["orbits"] = run.problem.orbits;
    if (layer.contains("spacecraft")) {
      const json& block = layer["spacecraft"];
      sc.dimensional = true;
      sc.mass_kg = block["mass_kg"].get<double>();
      sc.tb_s = io::time_unit_s(block, run.resolved["rb_km"].get<double>());
    }
  }
  if (q.label.empty())
    for (const auto& [v, name] : {std::pair{sc.td, "td"}, std::pair{sc.bbar, "bbar"}, std::pair{sc.pbar, "pbar"}})
      if (!std::isfinite(v) || !(v > 0.0))
        naming_file_values(sc, [&]() -> int { throw InvalidInput(name, "must be a finite number > 0"); });
  return sc;
}

std::size_t grid_configuration(const CatalogueSpec& spec, const LookupRequest& q, LookupSpacecraft& sc) {
  std::size_t config = spec.n_config();
  if (!q.label.empty()) {
    config = static_cast<std::size_t>(std::find(spec.label.begin(), spec.label.end(), q.label) - spec.label.begin());
    if (config == spec.n_config())
      throw InvalidInput("label", "'" + q.label + "' is not a configuration of this catalogue");
    sc.td = spec.td[config];
    sc.bbar = spec.bbar[config];
    sc.pbar = spec.pbar[config];
  } else {
    auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-12 * std::fabs(b); };
    for (std::size_t i = 0; i < spec.n_config() && config == spec.n_config(); ++i)
      if (same(sc.td, spec.td[i]) && same(sc.bbar, spec.bbar[i]) && same(sc.pbar, spec.pbar[i])) config = i;
  }
  return config;
}

json lookup(const Catalogue& cat, const LookupTable& table, const std::string& catalogue_path, const LookupRequest& q,
            LookupSpacecraft sc) {
  const CatalogueSpec& spec = cat.spec;
  const Units units{spec.rb_km, sc.dimensional, sc.mass_kg, sc.tb_s};
  // The spacecraft's own propellant, where it carries less than the catalogue's runs could burn
  // (infinite otherwise): a setting that burns more over the span answered would run out within it.
  const bool own_propellant =
      sc.file_constants.contains("dry_mass") && sc.file_constants["dry_mass"].get<double>() > spec.base.dry_mass;
  const double propellant = own_propellant ? spec.base.m0 - sc.file_constants["dry_mass"].get<double>() : HUGE_VAL;
  const double band = q.band_in_km ? q.band / spec.rb_km : q.band;
  if (!(band < 1.0))  // a band as wide as the orbit's radius: no orbit of this model has it
    throw InvalidInput(q.band_param, "must be below r_b (" + number_text(spec.rb_km) + " km), not " +
                                         number_text(q.band) + (q.band_in_km ? " km" : " r_b"));
  check_spacecraft_constants(spec, sc.file_constants, q.settled);
  const std::size_t config = grid_configuration(spec, q, sc);
  const double td = sc.td, bbar = sc.bbar, pbar = sc.pbar;
  const bool on_grid = config < spec.n_config();
  if (q.settled || q.mission_orbits != 0.0) {
    const std::string param = q.settled ? "settled" : "mission-orbits";
    if (!on_grid)
      throw InvalidInput(param, "answers grid configurations only (--label or a configuration's parameters); " +
                                    nearest_configuration(spec, td, bbar, pbar));
    if (q.settled && (q.verify || q.refine))
      throw InvalidInput("settled", "cannot be combined with --verify or --refine (they simulate a horizon)");
  }
  if (q.mission_orbits != 0.0) {
    const double last = cat.horizons.empty() ? 0.0 : cat.horizons.back();
    if (cat.horizons.empty())
      throw InvalidInput("mission-orbits", "needs a catalogue with horizons (a mission catalogue)");
    if (!std::isfinite(q.mission_orbits) || !(q.mission_orbits > 0.0) || q.mission_orbits > last)
      throw InvalidInput("mission-orbits",
                         "must be a number of orbits in (0, " + number_text(last) + "], the catalogue's last horizon");
  }
  // A mission catalogue: every grid solution is re-simulated once to see it at every horizon.
  const bool mission = on_grid && (!cat.horizons.empty() || settle_detection(cat));
  std::size_t dropped = 0;
  // Off the grid the interpolated answer is the scan's seed and is refused outside the grid.
  const LookupAnswer ans = on_grid ? table.by_config(config, band)
                                   : naming_file_values(sc, [&] { return table.by_parameters(td, bbar, pbar, band); });

  json sols = json::array(), jumps = json::array(), estimates = json::array();
  double reach_lo = 0, reach_hi = 0;
  bool no_ok_point = false;
  json scan_info;
  if (on_grid) {
    // The reachable range of this configuration: its catalogue values at the ok points.
    bool first = true;
    for (std::size_t b = 0; b < spec.n_band(); ++b) {
      const PointRecord& p = cat.at(config, b);
      if (status_of(p) != kOk) continue;
      reach_lo = first ? p[kActband] : std::min(reach_lo, p[kActband]);
      reach_hi = first ? p[kActband] : std::max(reach_hi, p[kActband]);
      first = false;
    }
    no_ok_point = first;
    for (const LookupSolution& s : ans.solutions) {
      json js = {{"dr", s.dr},
                 {"eth", s.eth},
                 {"band_km", s.band_km},
                 {"actband", s.actband},
                 {"fuel", s.fuel},
                 {"fkt_fuel", s.fkt_fuel},
                 {"grid_dr", {s.dr_lo, s.dr_hi}},
                 {"most_fuel_efficient", s.most_fuel_efficient}};
      add_units(js, units, s.actband, s.fuel, s.fkt_fuel);
      double known_fuel = s.fuel;  // the fuel of the setting, simulated where it was
      if (q.verify) {
        const SimulatedSetting got = simulate_setting(spec, td, bbar, pbar, s.dr);
        js["verified_actband"] = got.actband;
        js["verified_actband_km"] = got.actband * spec.rb_km;
        js["verified_rel_error"] = (got.actband - band) / band;
        js["verified_fuel"] = got.fuel;
        known_fuel = got.fuel;
      }
      double setting_dr = s.dr;  // the setting the mission values are for: the refined one once solved
      if (q.refine) {
        const Refinement rf = refine_by_simulation(spec, td, bbar, pbar, s, band);
        if (rf.converged) setting_dr = rf.dr, known_fuel = rf.at.fuel;
        js["refine_status"] = rf.status;
        js["refine_converged"] = rf.converged;
        js["refine_simulations"] = rf.simulations;
        if (rf.bracketed || rf.converged) {
          js["refined_dr"] = rf.dr;
          js["refined_eth"] = rf.eth;
          js["refined_band_km"] = rf.band_km;
          js["refined_actband"] = rf.actband;
          js["refined_actband_km"] = rf.actband * spec.rb_km;
          js["refined_rel_error"] = rf.rel_error;
          add_setting(js, rf.at, units, "refined_");
        }
      }
      if (mission) {
        const Result r = mission_run(cat, td, bbar, pbar, setting_dr, q.mission_orbits);
        json bands = json::array();
        double grown_orbits = 0, grown_band = 0;
        const double answered = q.settled ? r.settled_actband : band_at(r, spec.base.orbits);
        // Fuel beside a settled band is the last horizon's (load_lookup_catalogue).
        const double answered_fuel = fuel_at(r, q.settled ? cat.horizons.back() : spec.base.orbits);
        if (!q.verify && setting_dr == s.dr) {
          // The re-simulation verifies the interpolated setting: its band where the request was asked.
          js["verified_actband"] = value_or_null(answered);
          js["verified_actband_km"] = value_or_null(answered * spec.rb_km);
          js["verified_rel_error"] = value_or_null((answered - band) / band);
          js["verified_fuel"] = value_or_null(answered_fuel);
          known_fuel = answered_fuel;
        }
        for (double h : cat.horizons) {
          const double a = band_at(r, h);
          bands.push_back(
              {{"orbits", h}, {"actband", value_or_null(a)}, {"actband_km", value_or_null(a * spec.rb_km)}});
          if (!q.settled && grown_orbits == 0.0 && h > spec.base.orbits && a > band * (1.0 + kBandSlack) &&
              a > answered) {  // the first horizon past the request
            grown_orbits = h;
            grown_band = a;
          }
        }
        js["bands_by_horizon"] = bands;
        if (settle_detection(cat))
          js["settled"] = {{"orbit", value_or_null(r.settle_orbit)},
                           {"actband", value_or_null(r.settled_actband)},
                           {"actband_km", value_or_null(r.settled_actband * spec.rb_km)},
                           {"fuel_per_orbit", value_or_null(r.fuel_per_orbit)}};
        if (spec.base.dry_mass > 0.0) js["exhausted_orbit"] = value_or_null(r.exhausted_orbit);
        if (grown_orbits > 0.0)
          js["grows"] = {{"orbits", grown_orbits}, {"actband", grown_band}, {"actband_km", grown_band * spec.rb_km}};
        if (q.mission_orbits != 0.0) {
          const double through = band_at(r, q.mission_orbits);
          const bool lasts = (std::isnan(r.exhausted_orbit) || r.exhausted_orbit > q.mission_orbits) &&
                             !(fuel_at(r, q.mission_orbits) > propellant);
          if (!(through <= band * (1.0 + kBandSlack)) || !lasts) {
            ++dropped;
            continue;
          }
        }
      }
      if (own_propellant) js["propellant_short"] = known_fuel > propellant;
      sols.push_back(js);
    }
    // The most fuel-efficient of the settings kept, by the refined fuel where a refinement solved
    // for dr (the interpolated fuel is an estimate of it).
    if ((dropped > 0 || q.refine) && !sols.empty()) {
      // A refinement that did not converge found no setting with the band: it ranks after those that did.
      const auto rank_of = [&](const json& js) {
        const bool solved = js.value("refine_converged", false);
        return std::pair{q.refine && !solved, solved ? js["refined_fuel"].get<double>() : js["fuel"].get<double>()};
      };
      std::stable_sort(sols.begin(), sols.end(), [&](const json& a, const json& b) { return rank_of(a) < rank_of(b); });
      // Two grid intervals can refine to the one setting (to 1e-9 of the band, so their dr agree far
      // closer than any two settings of the map): it is listed once, where it ranks.
      const auto same_refined = [](const json& a, const json& b) {
        if (!a.value("refine_converged", false) || !b.value("refine_converged", false)) return false;
        const double x = a["refined_dr"].get<double>(), y = b["refined_dr"].get<double>();
        return std::fabs(x - y) <= 1e-8 * std::fabs(x);
      };
      sols.erase(std::unique(sols.begin(), sols.end(), same_refined), sols.end());
      for (json& js : sols) js["most_fuel_efficient"] = false;
      sols.front()["most_fuel_efficient"] = true;
    }
  } else {
    std::vector<double> seeds;
    for (const LookupSolution& s : ans.solutions) {
      seeds.push_back(s.dr);
      json e = {{"dr", s.dr}, {"actband", s.actband}, {"fuel", s.fuel}, {"grid_dr", {s.dr_lo, s.dr_hi}}};
      estimates.push_back(e);
    }
    const SimulatedLookup sim =
        lookup_by_simulation(spec, td, bbar, pbar, band, seeds,
                             q.scan_points != 0 ? static_cast<std::size_t>(q.scan_points) : kScanPoints);
    reach_lo = sim.band_min;
    reach_hi = sim.band_max;
    scan_info = {{"points", sim.scan_points},      {"dr", {sim.dr_min, sim.dr_max}},
                 {"dr_step", sim.dr_step},         {"dr_step_km", 2.0 * sim.dr_step * spec.rb_km},
                 {"simulations", sim.simulations}, {"orbits", spec.base.orbits}};
    for (std::size_t i = 0; i < sim.solutions.size(); ++i) {
      const BracketedSolution& s = sim.solutions[i];
      const std::string status =
          s.converged ? "converged" : "not converged in " + std::to_string(s.simulations) + " simulations";
      json js = {{"dr", s.at.dr},
                 {"eth", s.at.eth},
                 {"band_km", 2.0 * s.at.dr * spec.rb_km},
                 {"actband", s.at.actband},
                 {"rel_error", s.rel_error},
                 {"scan_dr", {s.lo, s.hi}},
                 {"most_fuel_efficient", i == sim.best},
                 {"refine_status", status},
                 {"refine_converged", s.converged},
                 {"refine_simulations", s.simulations},
                 {"refined_dr", s.at.dr},
                 {"refined_actband", s.at.actband},
                 {"refined_rel_error", s.rel_error}};
      js["actband_km"] = s.at.actband * spec.rb_km;
      add_setting(js, s.at, units, "");
      sols.push_back(js);
    }
    for (const BracketedSolution& s : sim.jumps)
      jumps.push_back({{"dr", s.at.dr},
                       {"dr_width", s.hi - s.lo},
                       {"band_below", s.band_below},
                       {"band_above", s.band_above},
                       {"band_below_km", s.band_below * spec.rb_km},
                       {"band_above_km", s.band_above * spec.rb_km}});
  }

  json out = {{"catalogue", catalogue_path},
              {"band", band},
              {"band_km", band * spec.rb_km},
              {"td", td},
              {"bbar", bbar},
              {"pbar", pbar},
              {"method", on_grid ? "catalogue" : "simulation"},
              {"orbits", spec.base.orbits},
              {"cells", ans.cells},
              {"weights", ans.weights},
              {"skipped_intervals", ans.skipped_intervals},
              // null where no point of the configuration is ok (on the grid)
              {"reachable_band", no_ok_point ? json(nullptr) : json{reach_lo, reach_hi}},
              {"reachable_band_km", no_ok_point ? json(nullptr) : json{reach_lo * spec.rb_km, reach_hi * spec.rb_km}},
              {"solutions", sols}};
  if (!on_grid) {
    out["scan"] = scan_info;
    out["jumps"] = jumps;
    out["catalogue_estimates"] = estimates;
  }
  if (q.settled) out["settled"] = true;
  if (q.mission_orbits != 0.0) {
    out["mission_orbits"] = q.mission_orbits;
    out["dropped_for_mission"] = dropped;
  }
  if (units.dimensional) out["units"] = {{"m_b_kg", units.mass_kg}, {"t_b_s", units.tb_s}, {"r_b_km", spec.rb_km}};
  if (own_propellant) {
    out["propellant"] = propellant;
    if (units.dimensional) out["propellant_kg"] = propellant * units.mass_kg;
    if (!on_grid)  // each solution is a simulation: its fuel is known
      for (json& js : out["solutions"]) js["propellant_short"] = js["fuel"].get<double>() > propellant;
  }
  return out;
}

}  // namespace orbmaint::leo
