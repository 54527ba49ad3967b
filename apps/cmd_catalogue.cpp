// apps/cmd_catalogue.cpp: orbmaint catalogue (the band maps) and orbmaint lookup (the inverse).

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "config.hpp"
#include "leo/lookup.hpp"
#include "sweep.hpp"

namespace orbmaint::cli {

int run_catalogue(const std::string& config, const orbmaint::leo::BuildOptions& opt, bool as_json) {
  using namespace orbmaint;
  const leo::CatalogueSpec spec = leo::read_catalogue_spec(io::read_json_file(config), "config");
  if (::access(directory_of(opt.out).c_str(), W_OK) != 0)
    throw leo::InvalidInput("out", "directory of '" + opt.out + "' does not exist or is not writable");
  const double t0 = sweep::wall_seconds();
  leo::build_catalogue(spec, opt);
  const double dt = sweep::wall_seconds() - t0;
  const leo::Catalogue cat = leo::Catalogue::load(opt.out);
  long counts[4] = {0, 0, 0, 0};
  double worst_err = 0.0;
  for (const leo::PointRecord& q : cat.points) {
    ++counts[leo::status_of(q)];
    if (leo::status_of(q) == leo::kOk && q[leo::kErrEst] > worst_err) worst_err = q[leo::kErrEst];
  }
  const std::size_t n = cat.points.size();
  if (as_json) {
    json out = {{"out", opt.out}, {"configs", spec.n_config()}, {"bands", spec.n_band()}, {"points", n},
                {"seconds", dt}, {"max_err_est_ok", spec.error_estimate ? json(worst_err) : json(nullptr)},
                {"status", {{"ok", counts[0]}, {"ill_conditioned", counts[1]}, {"budget_exhausted", counts[2]},
                            {"decayed", counts[3]}}}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("orbmaint catalogue: %zu configurations x %zu bands = %zu points in %.2f s -> %s\n", spec.n_config(),
                spec.n_band(), n, dt, opt.out.c_str());
    std::printf("  status: %ld ok, %ld ill_conditioned, %ld budget_exhausted, %ld decayed\n", counts[0], counts[1],
                counts[2], counts[3]);
    if (spec.error_estimate) std::printf("  largest err_est among ok points: %.2e (relative ACTBAND)\n", worst_err);
  }
  return 0;
}

int run_lookup(const LookupRequest& q) {
  using namespace orbmaint;
  const leo::Catalogue cat = leo::Catalogue::load(q.catalogue);
  const leo::LookupTable table(cat);
  const leo::CatalogueSpec& spec = cat.spec;
  if (q.band_units != "nondim" && q.band_units != "km")
    throw leo::InvalidInput("band-units", "must be nondim or km, not '" + q.band_units + "'");
  if (!std::isfinite(q.band) || !(q.band > 0.0)) throw leo::InvalidInput("band", "must be a finite band > 0");
  const double band = q.band_units == "km" ? q.band / spec.rb_km : q.band;
  double td = q.td, bbar = q.bbar, pbar = q.pbar;
  std::string warning;  // a spacecraft whose atmosphere or thrust angle is not the catalogue's
  leo::LookupAnswer ans;
  if (!q.label.empty()) {
    ans = table.by_label(q.label, band);
    const auto i = static_cast<std::size_t>(std::find(spec.label.begin(), spec.label.end(), q.label) - spec.label.begin());
    td = spec.td[i];
    bbar = spec.bbar[i];
    pbar = spec.pbar[i];
  } else {
    if (!q.spacecraft.empty()) {
      const io::RunSpec sc = io::resolve(io::normalise_layer(io::read_json_file(q.spacecraft, "spacecraft"), "spacecraft"));
      td = sc.problem.sc.td;
      bbar = sc.problem.sc.bbar;
      pbar = sc.problem.sc.pbar;
      const double db = std::fabs(sc.problem.sc.beta_bar / spec.base.sc.beta_bar - 1.0);
      if (db > 1e-6 || sc.problem.sc.alpha_deg != spec.base.sc.alpha_deg)
        warning = "the spacecraft's beta_bar " + std::to_string(sc.problem.sc.beta_bar) + " and alpha " +
                  std::to_string(sc.problem.sc.alpha_deg) + " deg are not the catalogue's (" +
                  std::to_string(spec.base.sc.beta_bar) + ", " + std::to_string(spec.base.sc.alpha_deg) +
                  " deg): the catalogue's are used";
    }
    for (const auto& [v, name] : {std::pair{td, "td"}, std::pair{bbar, "bbar"}, std::pair{pbar, "pbar"}})
      if (!std::isfinite(v) || !(v > 0.0)) throw leo::InvalidInput(name, "must be a finite number > 0");
    ans = table.by_parameters(td, bbar, pbar, band);
  }
  json sols = json::array();
  for (const leo::LookupSolution& s : ans.solutions) {
    json js = {{"dr", s.dr},       {"eth", s.eth},           {"band_km", s.band_km},
               {"actband", s.actband}, {"fuel", s.fuel},     {"fkt_fuel", s.fkt_fuel},
               {"grid_dr", {s.dr_lo, s.dr_hi}}, {"most_fuel_efficient", s.most_fuel_efficient}};
    if (q.verify) {
      const double got = leo::simulated_band(spec, td, bbar, pbar, s.dr);
      js["verified_actband"] = got;
      js["verified_rel_error"] = (got - band) / band;
    }
    if (q.refine) {
      const leo::Refinement rf = leo::refine_by_simulation(spec, td, bbar, pbar, s, band);
      js["refine_status"] = rf.status;
      js["refine_simulations"] = rf.simulations;
      if (rf.bracketed) {
        js["refined_dr"] = rf.dr;
        js["refined_eth"] = rf.eth;
        js["refined_band_km"] = rf.band_km;
        js["refined_actband"] = rf.actband;
        js["refined_rel_error"] = rf.rel_error;
      }
    }
    sols.push_back(js);
  }
  json out = {{"catalogue", q.catalogue}, {"band", band},      {"band_km", band * spec.rb_km},
              {"td", td},                 {"bbar", bbar},      {"pbar", pbar},
              {"cells", ans.cells},       {"weights", ans.weights}, {"skipped_intervals", ans.skipped_intervals},
              {"solutions", sols}};
  if (!warning.empty()) out["warning"] = warning;
  if (q.as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("orbmaint lookup: band %.9f (%.4f km) for T/D %.6g, B_bar %.10g, p_bar %.10g\n", band,
              band * spec.rb_km, td, bbar, pbar);
  std::printf("  from configuration%s", ans.cells.size() > 1 ? "s" : "");
  for (std::size_t i = 0; i < ans.cells.size(); ++i)
    std::printf(" %s%s", ans.cells[i].c_str(),
                ans.cells.size() > 1 ? [&] {
                  char w[32];
                  std::snprintf(w, sizeof w, "(w %.3g)", ans.weights[i]);
                  return std::string(w);
                }().c_str()
                                     : "");
  std::printf("\n");
  if (sols.empty()) std::printf("  no control setting of this catalogue gives that band\n");
  for (const json& s : sols) {
    std::printf("  %s dr %.9f  E_th %.9f  ordered band %.4f km  fuel %.6f (FKT %.6f)",
                s["most_fuel_efficient"].get<bool>() ? "*" : " ", s["dr"].get<double>(), s["eth"].get<double>(),
                s["band_km"].get<double>(), s["fuel"].get<double>(), s["fkt_fuel"].get<double>());
    if (s.contains("verified_actband"))
      std::printf("  verified %.9f (%+.1e)", s["verified_actband"].get<double>(), s["verified_rel_error"].get<double>());
    if (s.contains("refined_dr"))
      std::printf("  refined dr %.12f (%+.1e)", s["refined_dr"].get<double>(), s["refined_rel_error"].get<double>());
    std::printf("\n");
  }
  if (!sols.empty()) std::printf("  (* most fuel-efficient)\n");
  if (ans.skipped_intervals) std::printf("  %zu grid intervals skipped: a point there is not ok\n", ans.skipped_intervals);
  if (!warning.empty()) std::printf("  warning: %s\n", warning.c_str());
  return 0;
}

}  // namespace orbmaint::cli
