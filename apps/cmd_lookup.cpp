// apps/cmd_lookup.cpp: orbmaint lookup, the control settings (dr, E_th) that give a requested band.
//
// A grid configuration is answered from the catalogue (PCHIP along dr; --verify and --refine
// simulate). Any other spacecraft is answered by simulating it: a scan along the ordered-band
// line and a bracketed solve per crossing (leo/lookup.hpp); the catalogue's interpolated
// estimates are extra scan points and are listed beside the answer.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "orbmaint/io/leo/lookup_request.hpp"

namespace orbmaint::cli {

namespace {

// Why a solution must not be trusted as printed (every reason, or empty).
std::string doubt_of(const json& s) {
  std::string why;
  const auto add = [&](const char* reason) { why += (why.empty() ? "" : "; ") + std::string(reason); };
  if (s.contains("refine_status") && !s.value("refine_converged", false)) add("refinement not converged");
  if (s.contains("verified_rel_error") && s["verified_rel_error"].is_number() &&
      std::fabs(s["verified_rel_error"].get<double>()) > 1e-3)
    add(s.value("refine_converged", false) ? "verified band off by more than 1e-3: use the refined dr"
                                           : "verified band off by more than 1e-3");
  if (s.value("propellant_short", false)) add("burns more propellant than the spacecraft carries");
  return why;
}

// One line of a mission catalogue's solution: its band at each horizon, once settled, when its
// propellant runs out, and whether it grows past the request after the horizon answered from.
bool finite(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

void print_mission(const json& s) {
  std::printf("       bands:");
  const char* sep = " ";
  for (const json& h : s["bands_by_horizon"]) {
    std::printf("%s%g orbits %.4f km", sep, h["orbits"].get<double>(), h["actband_km"].get<double>());
    sep = ", ";
  }
  if (s.contains("settled")) {
    const json& st = s["settled"];
    if (finite(st["actband"]))
      std::printf("; settled %.4f km from orbit %.1f", st["actband_km"].get<double>(), st["orbit"].get<double>());
    else std::printf("; not settled");
  }
  if (s.contains("exhausted_orbit") && finite(s["exhausted_orbit"]))
    std::printf("; propellant out at orbit %.1f", s["exhausted_orbit"].get<double>());
  if (s.contains("grows")) {
    // The first horizon past the request, then, if it grew on, the largest band and the first
    // horizon that has it (a band over [0, t] never shrinks).
    std::printf("  !! grows to %.4f km by orbit %g", s["grows"]["actband_km"].get<double>(),
                s["grows"]["orbits"].get<double>());
    const json* top = nullptr;
    for (const json& h : s["bands_by_horizon"])
      if (finite(h["actband"]) && (!top || h["actband"].get<double>() > (*top)["actband"].get<double>())) top = &h;
    if (top && (*top)["actband"].get<double>() > s["grows"]["actband"].get<double>())
      std::printf(", %.4f km by orbit %g", (*top)["actband_km"].get<double>(), (*top)["orbits"].get<double>());
  }
  std::printf("\n");
}

}  // namespace

int run_lookup(const LookupRequest& q) {
  using namespace orbmaint;
  if (q.band_units != "nondim" && q.band_units != "km")
    throw leo::InvalidInput("band-units", "must be nondim or km, not '" + q.band_units + "'");
  if (q.has_band == q.has_band_km) throw leo::InvalidInput("band", "give exactly one of --band and --band-km");
  leo::LookupRequest request;
  request.label = q.label;
  request.td = q.td;
  request.bbar = q.bbar;
  request.pbar = q.pbar;
  request.spacecraft_file = q.spacecraft;
  request.band = q.has_band ? q.band : q.band_km;
  request.band_in_km = !q.has_band || q.band_units == "km";
  request.band_param = q.has_band ? "band" : "band-km";
  request.scan_points = q.scan_points;
  request.verify = q.verify;
  request.refine = q.refine;
  request.settled = q.settled;
  request.mission_orbits = q.mission_orbits;
  // The spacecraft before the catalogue is read, so bad input is refused first.
  const leo::LookupSpacecraft sc = leo::lookup_spacecraft(request);
  // The run file and coordinates, then the values of only the configurations the answer uses.
  leo::Catalogue cat = leo::load_lookup_catalogue(q.catalogue, q.horizon, q.settled);
  cat.read(leo::lookup_configurations(cat.spec, request, sc));
  const leo::LookupTable table(cat);
  const json out = leo::lookup(cat, table, q.catalogue, request, sc);
  if (q.as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }

  const bool on_grid = out["method"] == "catalogue", dimensional = out.contains("units");
  const double band = out["band"].get<double>(), td = out["td"].get<double>(), bbar = out["bbar"].get<double>(),
               pbar = out["pbar"].get<double>(), orbits = out["orbits"].get<double>();
  const json &sols = out["solutions"], &cells = out["cells"], &weights = out["weights"];
  const json &reach = out["reachable_band"], &reach_km = out["reachable_band_km"];
  // The spacecraft's parameters in full (the shortest decimals that read back): copied into
  // --td/--bbar/--pbar, they name the same configuration.
  std::printf("orbmaint lookup: band %.9f (%.4f km) for T/D %s, B_bar %s, p_bar %s\n", band,
              out["band_km"].get<double>(), leo::number_text(td).c_str(), leo::number_text(bbar).c_str(),
              leo::number_text(pbar).c_str());
  if (on_grid) {
    std::printf("  from configuration %s\n", cells.front().get_ref<const std::string&>().c_str());
  } else {
    const json& scan_info = out["scan"];
    std::printf(
        "  by simulation: %zu settings along the ordered-band line, dr %.3g ... %.6g (step %.3g, %.4f km "
        "ordered band), %d runs of %g orbits\n",
        scan_info["points"].get<std::size_t>(), scan_info["dr"][0].get<double>(), scan_info["dr"][1].get<double>(),
        scan_info["dr_step"].get<double>(), scan_info["dr_step_km"].get<double>(), scan_info["simulations"].get<int>(),
        orbits);
    std::printf("  catalogue neighbours");
    for (std::size_t i = 0; i < cells.size(); ++i)
      std::printf(" %s(w %.3g)", cells[i].get_ref<const std::string&>().c_str(), weights[i].get<double>());
    const std::size_t n_estimates = out["catalogue_estimates"].size();
    std::printf(": %zu interpolated estimate%s\n", n_estimates, n_estimates == 1 ? "" : "s");
  }
  const std::size_t dropped = out.value("dropped_for_mission", std::size_t{0});
  if (sols.empty() && dropped > 0)
    std::printf("  no control setting keeps that band through %g orbits: %zu give%s it over %g orbits, but the band "
                "grows past it or the propellant runs out\n",
                out["mission_orbits"].get<double>(), dropped, dropped == 1 ? "s" : "", orbits);
  else if (sols.empty() && reach.is_null())
    std::printf("  no control setting gives that band: no point of this configuration's map is ok over %g orbits "
                "(each decayed, ran out of propellant or budget, or is ill-conditioned)\n",
                orbits);
  else if (sols.empty())
    std::printf(
        "  no control setting gives that band: reachable bands %.9f ... %.9f (%.4f ... %.4f km) over %g orbits\n",
        reach[0].get<double>(), reach[1].get<double>(), reach_km[0].get<double>(), reach_km[1].get<double>(), orbits);
  bool any_doubt = false;
  for (const json& s : sols) {
    std::printf("  %s dr %.9f  E_th %.9f  ordered band %.4f km  fuel %.6f (FKT %.6f)",
                s["most_fuel_efficient"].get<bool>() ? "*" : " ", s["dr"].get<double>(), s["eth"].get<double>(),
                s["band_km"].get<double>(), s["fuel"].get<double>(), s["fkt_fuel"].get<double>());
    if (!on_grid) std::printf("  simulated %.9f (%+.1e)", s["actband"].get<double>(), s["rel_error"].get<double>());
    if (s.contains("verified_actband") && s["verified_actband"].is_number())
      std::printf("  verified %.9f (%+.1e)", s["verified_actband"].get<double>(),
                  s["verified_rel_error"].get<double>());
    if (on_grid && s.contains("refined_dr"))
      std::printf("  refined dr %.12f band %.9f (%+.1e) fuel %.6f", s["refined_dr"].get<double>(),
                  s["refined_actband"].get<double>(), s["refined_rel_error"].get<double>(),
                  s["refined_fuel"].get<double>());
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
      if (dimensional)
        std::printf(" (%.4f days), fuel %.3f kg (FKT %.3f kg)", s[p + "thrust_time_days"].get<double>(),
                    s[p + "fuel_kg"].get<double>(), s[p + "fkt_fuel_kg"].get<double>());
      std::printf("\n");
    } else if (dimensional) {
      std::printf("       fuel %.3f kg (FKT %.3f kg)\n", s["fuel_kg"].get<double>(), s["fkt_fuel_kg"].get<double>());
    }
    if (s.contains("bands_by_horizon")) print_mission(s);
  }
  for (const json& j : out.value("jumps", json::array()))
    std::printf("  !! the band jumps over the request at dr %.9f (from %.9f to %.9f): no setting gives it there\n",
                j["dr"].get<double>(), j["band_below"].get<double>(), j["band_above"].get<double>());
  if (!sols.empty()) std::printf("  (* most fuel-efficient%s)\n", any_doubt ? "; !! do not trust as printed" : "");
  // Interpolated settings that nothing re-simulated: say how far they may be trusted.
  bool checked = !on_grid || q.refine || sols.empty();
  for (const json& s : sols) checked = checked || s.contains("verified_actband");
  if (!checked)
    std::printf("  settings interpolated between the catalogue's bands, not simulated: --verify re-simulates "
                "each, --refine solves for dr\n");
  // A band can keep growing after the catalogue's last orbit: say how far the answer reaches.
  if (out.contains("mission_orbits") && !(sols.empty() && dropped > 0))
    std::printf("  %zu setting%s dropped: band past the request or propellant out within %g orbits\n",
                out["dropped_for_mission"].get<std::size_t>(), out["dropped_for_mission"] == 1 ? "" : "s",
                out["mission_orbits"].get<double>());
  if (q.settled)
    std::printf("  bands once settled (the catalogue's settle values; fuel over its last horizon, %g orbits)\n",
                orbits);
  else if (cat.horizons.empty())
    std::printf(
        "  bands over the catalogue's %g orbits only; for a longer mission use a catalogue with horizons "
        "(configs/thesis-1994-mission.json)\n",
        orbits);
  else
    std::printf("  bands over %g orbits (horizon %zu of %zu of this catalogue; --horizon N for another)\n", orbits,
                cat.horizon + 1, cat.horizons.size());
  if (const std::size_t skipped = out["skipped_intervals"].get<std::size_t>())
    std::printf("  %zu grid interval%s skipped: a point there is not ok\n", skipped, skipped == 1 ? "" : "s");
  if (out.contains("propellant")) {
    std::printf("  the spacecraft carries %.6f m_b of propellant", out["propellant"].get<double>());
    if (out.contains("propellant_kg")) std::printf(" (%.3f kg)", out["propellant_kg"].get<double>());
    std::printf(": !! marks a setting that burns more over %g orbits\n", orbits);
  }
  return 0;
}

}  // namespace orbmaint::cli
