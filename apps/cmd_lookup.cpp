// apps/cmd_lookup.cpp: orbmaint lookup, the control settings (dr, E_th) that give a requested band.
//
// A grid configuration is answered from the catalogue (PCHIP along dr; --verify and --refine
// simulate). Any other spacecraft is answered by simulating it: a scan along the ordered-band
// line and a bracketed solve per crossing (leo/lookup.hpp); the catalogue's interpolated
// estimates are extra scan points and are listed beside the answer.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "config.hpp"
#include "leo/lookup.hpp"

namespace orbmaint::cli {

namespace {

// A result's physical units: km from the catalogue's r_b; kg and days only for a spacecraft
// given dimensionally (its mass is m_b, t_b = sqrt(r_b^3/mu)).
struct Units {
  double rb_km = 0;
  bool dimensional = false;
  double mass_kg = 0, tb_s = 0;
};

void add_units(json& js, const Units& u, const char* band_key, double band, const char* fuel_key = nullptr,
               double fuel = 0, const char* fkt_key = nullptr, double fkt = 0) {
  js[std::string(band_key) + "_km"] = band * u.rb_km;
  if (!u.dimensional) return;
  if (fuel_key) js[std::string(fuel_key) + "_kg"] = fuel * u.mass_kg;
  if (fkt_key) js[std::string(fkt_key) + "_kg"] = fkt * u.mass_kg;
}

void add_setting(json& js, const leo::SimulatedSetting& s, const Units& u, const std::string& prefix) {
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

// The mark of a solution that must not be trusted as printed.
std::string doubt_of(const json& s) {
  if (s.contains("refine_status") && !s.value("refine_converged", false)) return "refinement not converged";
  if (s.contains("verified_rel_error") && std::fabs(s["verified_rel_error"].get<double>()) > 1e-3)
    return s.value("refine_converged", false) ? "verified band off by more than 1e-3: use the refined dr"
                                              : "verified band off by more than 1e-3";
  return "";
}

}  // namespace

int run_lookup(const LookupRequest& q) {
  using namespace orbmaint;
  if (q.band_units != "nondim" && q.band_units != "km")
    throw leo::InvalidInput("band-units", "must be nondim or km, not '" + q.band_units + "'");
  if (q.has_band == q.has_band_km) throw leo::InvalidInput("band", "give exactly one of --band and --band-km");
  const double given = q.has_band ? q.band : q.band_km;
  const char* band_flag = q.has_band ? "band" : "band-km";
  if (!std::isfinite(given) || !(given > 0.0))
    throw leo::InvalidInput(band_flag, "must be a finite actual band > 0");
  if (q.scan_points < 2 || q.scan_points > 1000000)
    throw leo::InvalidInput("scan-points", "must be an integer in [2, 1000000]");

  // The spacecraft, before the catalogue is read, so bad input is refused first.
  double td = q.td, bbar = q.bbar, pbar = q.pbar;
  Units units;
  std::string warning;  // a spacecraft whose atmosphere, thrust angle or r_b is not the catalogue's
  json sc_beta;         // the spacecraft file's beta_bar, alpha and r_b, checked once the catalogue is read
  if (!q.spacecraft.empty()) {
    const json file = io::read_json_file(q.spacecraft, "spacecraft");
    const json layer = io::normalise_layer(file, "spacecraft");
    if (!layer.contains("spacecraft"))
      for (const char* k : {"td", "bbar", "pbar"})
        if (!layer.contains(k))
          throw leo::InvalidInput(std::string("spacecraft.") + k,
                                  "is required (give td, bbar and pbar, or a dimensional \"spacecraft\" block)");
    const io::RunSpec sc = io::resolve(layer);
    td = sc.problem.sc.td;
    bbar = sc.problem.sc.bbar;
    pbar = sc.problem.sc.pbar;
    sc_beta = {{"beta_bar", sc.problem.sc.beta_bar}, {"alpha_deg", sc.problem.sc.alpha_deg},
               {"rb_km", sc.resolved.value("rb_km", 0.0)}};
    if (layer.contains("spacecraft")) {
      const json& block = layer["spacecraft"];
      units.dimensional = true;
      units.mass_kg = block["mass_kg"].get<double>();
      const double mu = block.value("mu_km3_s2", 398600.4418);
      const double rb = sc.resolved["rb_km"].get<double>();
      units.tb_s = std::sqrt(rb * rb * rb / mu);
    }
  }
  if (q.label.empty())
    for (const auto& [v, name] : {std::pair{td, "td"}, std::pair{bbar, "bbar"}, std::pair{pbar, "pbar"}})
      if (!std::isfinite(v) || !(v > 0.0)) throw leo::InvalidInput(name, "must be a finite number > 0");

  const leo::Catalogue cat = leo::Catalogue::load(q.catalogue);
  const leo::LookupTable table(cat);
  const leo::CatalogueSpec& spec = cat.spec;
  units.rb_km = spec.rb_km;
  const double band = q.has_band && q.band_units == "nondim" ? given : given / spec.rb_km;
  if (!sc_beta.is_null()) {
    const double db = std::fabs(sc_beta["beta_bar"].get<double>() / spec.base.sc.beta_bar - 1.0);
    const double rb = sc_beta["rb_km"].get<double>();
    if (db > 1e-6 || sc_beta["alpha_deg"].get<double>() != spec.base.sc.alpha_deg ||
        (rb > 0.0 && std::fabs(rb / spec.rb_km - 1.0) > 1e-9))
      warning = "the spacecraft's beta_bar " + std::to_string(sc_beta["beta_bar"].get<double>()) + ", alpha " +
                std::to_string(sc_beta["alpha_deg"].get<double>()) + " deg or r_b are not the catalogue's (" +
                std::to_string(spec.base.sc.beta_bar) + ", " + std::to_string(spec.base.sc.alpha_deg) + " deg, " +
                std::to_string(spec.rb_km) + " km): the catalogue's are used";
  }

  // On the grid when a label is given or the parameters are a configuration's to 1e-12.
  std::size_t config = spec.n_config();
  if (!q.label.empty()) {
    config = static_cast<std::size_t>(std::find(spec.label.begin(), spec.label.end(), q.label) - spec.label.begin());
    if (config == spec.n_config())
      throw leo::InvalidInput("label", "'" + q.label + "' is not a configuration of this catalogue");
    td = spec.td[config];
    bbar = spec.bbar[config];
    pbar = spec.pbar[config];
  } else {
    auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-12 * std::fabs(b); };
    for (std::size_t i = 0; i < spec.n_config() && config == spec.n_config(); ++i)
      if (same(td, spec.td[i]) && same(bbar, spec.bbar[i]) && same(pbar, spec.pbar[i])) config = i;
  }
  const bool on_grid = config < spec.n_config();
  // Off the grid the interpolated answer is the scan's seed and is refused outside the grid.
  const leo::LookupAnswer ans = on_grid ? table.by_config(config, band) : table.by_parameters(td, bbar, pbar, band);

  json sols = json::array(), jumps = json::array(), estimates = json::array();
  double reach_lo = 0, reach_hi = 0;
  json scan_info;
  if (on_grid) {
    // The reachable range of this configuration: its catalogue values at the ok points.
    bool first = true;
    for (std::size_t b = 0; b < spec.n_band(); ++b) {
      const leo::PointRecord& p = cat.at(config, b);
      if (leo::status_of(p) != leo::kOk) continue;
      reach_lo = first ? p[leo::kActband] : std::min(reach_lo, p[leo::kActband]);
      reach_hi = first ? p[leo::kActband] : std::max(reach_hi, p[leo::kActband]);
      first = false;
    }
    for (const leo::LookupSolution& s : ans.solutions) {
      json js = {{"dr", s.dr},       {"eth", s.eth},           {"band_km", s.band_km},
                 {"actband", s.actband}, {"fuel", s.fuel},     {"fkt_fuel", s.fkt_fuel},
                 {"grid_dr", {s.dr_lo, s.dr_hi}}, {"most_fuel_efficient", s.most_fuel_efficient}};
      add_units(js, units, "actband", s.actband, "fuel", s.fuel, "fkt_fuel", s.fkt_fuel);
      if (q.verify) {
        const double got = leo::simulated_band(spec, td, bbar, pbar, s.dr);
        js["verified_actband"] = got;
        js["verified_actband_km"] = got * spec.rb_km;
        js["verified_rel_error"] = (got - band) / band;
      }
      if (q.refine) {
        const leo::Refinement rf = leo::refine_by_simulation(spec, td, bbar, pbar, s, band);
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
      sols.push_back(js);
    }
  } else {
    std::vector<double> seeds;
    for (const leo::LookupSolution& s : ans.solutions) {
      seeds.push_back(s.dr);
      json e = {{"dr", s.dr}, {"actband", s.actband}, {"fuel", s.fuel}, {"grid_dr", {s.dr_lo, s.dr_hi}}};
      estimates.push_back(e);
    }
    const leo::SimulatedLookup sim = leo::lookup_by_simulation(spec, td, bbar, pbar, band, seeds, q.scan_points);
    reach_lo = sim.band_min;
    reach_hi = sim.band_max;
    scan_info = {{"points", sim.scan_points}, {"dr", {sim.dr_min, sim.dr_max}}, {"dr_step", sim.dr_step},
                 {"dr_step_km", 2.0 * sim.dr_step * spec.rb_km}, {"simulations", sim.simulations},
                 {"orbits", spec.base.orbits}};
    for (std::size_t i = 0; i < sim.solutions.size(); ++i) {
      const leo::BracketedSolution& s = sim.solutions[i];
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
    for (const leo::BracketedSolution& s : sim.jumps)
      jumps.push_back({{"dr", s.at.dr},
                       {"dr_width", s.hi - s.lo},
                       {"band_below", s.band_below},
                       {"band_above", s.band_above},
                       {"band_below_km", s.band_below * spec.rb_km},
                       {"band_above_km", s.band_above * spec.rb_km}});
  }

  json out = {{"catalogue", q.catalogue},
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
              {"reachable_band", {reach_lo, reach_hi}},
              {"reachable_band_km", {reach_lo * spec.rb_km, reach_hi * spec.rb_km}},
              {"solutions", sols}};
  if (!on_grid) {
    out["scan"] = scan_info;
    out["jumps"] = jumps;
    out["catalogue_estimates"] = estimates;
  }
  if (units.dimensional) out["units"] = {{"m_b_kg", units.mass_kg}, {"t_b_s", units.tb_s}, {"r_b_km", spec.rb_km}};
  if (!warning.empty()) out["warning"] = warning;
  if (q.as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }

  std::printf("orbmaint lookup: band %.9f (%.4f km) for T/D %.6g, B_bar %.10g, p_bar %.10g\n", band,
              band * spec.rb_km, td, bbar, pbar);
  if (on_grid) {
    std::printf("  from configuration %s\n", ans.cells.front().c_str());
  } else {
    std::printf("  by simulation: %zu settings along the ordered-band line, dr %.3g ... %.6g (step %.3g, %.4f km "
                "ordered band), %d runs of %g orbits\n",
                scan_info["points"].get<std::size_t>(), scan_info["dr"][0].get<double>(),
                scan_info["dr"][1].get<double>(), scan_info["dr_step"].get<double>(),
                scan_info["dr_step_km"].get<double>(), scan_info["simulations"].get<int>(), spec.base.orbits);
    std::printf("  catalogue neighbours");
    for (std::size_t i = 0; i < ans.cells.size(); ++i) std::printf(" %s(w %.3g)", ans.cells[i].c_str(), ans.weights[i]);
    std::printf(": %zu interpolated estimate%s\n", estimates.size(), estimates.size() == 1 ? "" : "s");
  }
  if (sols.empty())
    std::printf("  no control setting gives that band: reachable bands %.9f ... %.9f (%.4f ... %.4f km) over %g orbits\n",
                reach_lo, reach_hi, reach_lo * spec.rb_km, reach_hi * spec.rb_km, spec.base.orbits);
  bool any_doubt = false;
  for (const json& s : sols) {
    std::printf("  %s dr %.9f  E_th %.9f  ordered band %.4f km  fuel %.6f (FKT %.6f)",
                s["most_fuel_efficient"].get<bool>() ? "*" : " ", s["dr"].get<double>(), s["eth"].get<double>(),
                s["band_km"].get<double>(), s["fuel"].get<double>(), s["fkt_fuel"].get<double>());
    if (!on_grid) std::printf("  simulated %.9f (%+.1e)", s["actband"].get<double>(), s["rel_error"].get<double>());
    if (s.contains("verified_actband"))
      std::printf("  verified %.9f (%+.1e)", s["verified_actband"].get<double>(), s["verified_rel_error"].get<double>());
    if (on_grid && s.contains("refined_dr"))
      std::printf("  refined dr %.12f band %.9f (%+.1e)", s["refined_dr"].get<double>(),
                  s["refined_actband"].get<double>(), s["refined_rel_error"].get<double>());
    const std::string doubt = doubt_of(s);
    if (!doubt.empty()) {
      std::printf("  !! %s", doubt.c_str());
      any_doubt = true;
    }
    std::printf("\n");
    if (on_grid && s.contains("refine_status") && !s["refine_converged"].get<bool>())
      std::printf("       refine: %s\n", s["refine_status"].get<std::string>().c_str());
    const std::string p = s.contains("r_min") ? "" : "refined_";
    if (s.contains(p + "r_min")) {
      std::printf("       radius %.4f ... %.4f km, thrust %.4f orbits", s[p + "r_min_km"].get<double>(),
                  s[p + "r_max_km"].get<double>(), s[p + "thrust_time_orbits"].get<double>());
      if (units.dimensional)
        std::printf(" (%.4f days), fuel %.3f kg (FKT %.3f kg)", s[p + "thrust_time_days"].get<double>(),
                    s[p + "fuel_kg"].get<double>(), s[p + "fkt_fuel_kg"].get<double>());
      std::printf("\n");
    } else if (units.dimensional) {
      std::printf("       fuel %.3f kg (FKT %.3f kg)\n", s["fuel_kg"].get<double>(), s["fkt_fuel_kg"].get<double>());
    }
  }
  for (const json& j : jumps)
    std::printf("  !! the band jumps over the request at dr %.9f (from %.9f to %.9f): no setting gives it there\n",
                j["dr"].get<double>(), j["band_below"].get<double>(), j["band_above"].get<double>());
  if (!sols.empty()) std::printf("  (* most fuel-efficient%s)\n", any_doubt ? "; !! do not trust as printed" : "");
  if (ans.skipped_intervals) std::printf("  %zu grid intervals skipped: a point there is not ok\n", ans.skipped_intervals);
  if (!warning.empty()) std::printf("  warning: %s\n", warning.c_str());
  return 0;
}

}  // namespace orbmaint::cli
