// apps/orbmaint.cpp: the orbmaint command line.
//
//   orbmaint simulate [--config F.json] [--legacy-input F] [flags]   one LEO maintenance trajectory
//   orbmaint catalogue --config F.json --out F.h5                     the band maps of a grid
//   orbmaint lookup --catalogue F.h5 --label 234 --band X             (dr, E_th) for a requested band
//
// Exit status: 0 success, 2 bad input (one line on stderr naming the parameter; nothing written),
// 1 any other failure.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "config.hpp"
#include "geo/study.hpp"
#include "leo/catalogue.hpp"
#include "leo/cvode_sliding.hpp"
#include "leo/lookup.hpp"
#include "orbmaint/leo/simulate.hpp"
#include "sweep.hpp"
#include "report.hpp"
#include "orbmaint/version.hpp"

namespace {

using orbmaint::io::json;

// A flag that, when given, sets one key of the command-line layer.
struct NumberFlag {
  const char* flag;
  const char* key;
  const char* help;
  double value = 0.0;
  CLI::Option* opt = nullptr;
};

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

int run_simulate(const std::string& config, const std::string& legacy, const json& flags, const std::string& series,
                 const std::string& arcs, bool as_json) {
  using namespace orbmaint;
  json merged = json::object();
  if (!legacy.empty()) merged = io::merge_layers(merged, io::normalise_layer(io::read_legacy_input(legacy), "legacy-input"));
  if (!config.empty()) merged = io::merge_layers(merged, io::normalise_layer(io::read_json_file(config), "config"));
  merged = io::merge_layers(merged, io::normalise_layer(flags, "flag"));
  if (!series.empty() && !merged.contains("print_interval")) merged["print_interval"] = 0.1;
  io::RunSpec spec = io::resolve(merged);
  if (!series.empty()) {
    if (spec.options.print_interval <= 0.0) throw leo::InvalidInput("print-interval", "must be > 0 orbits with --series");
    if (::access(directory_of(series).c_str(), W_OK) != 0)
      throw leo::InvalidInput("series", "directory of '" + series + "' does not exist or is not writable");
  } else {
    spec.options.print_interval = 0.0;  // nothing asked for: do not collect a series
    spec.resolved.erase("print_interval");
    spec.inputs.erase("print_interval");
  }
  if (!arcs.empty() && ::access(directory_of(arcs).c_str(), W_OK) != 0)
    throw leo::InvalidInput("arcs", "directory of '" + arcs + "' does not exist or is not writable");
  const leo::Result r = leo::run_trajectory(spec.problem, spec.options);
  if (!series.empty()) io::write_series_csv(series, r);
  if (!arcs.empty()) io::write_arcs_csv(arcs, r);
  if (as_json) {
    json out = io::result_to_json(r, spec.inputs, spec.resolved);
    if (!series.empty()) out["series"] = series;
    if (!arcs.empty()) out["arcs"] = arcs;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << io::result_to_text(r, spec.resolved);
  }
  return 0;
}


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

struct LookupRequest {
  std::string catalogue, label, spacecraft, band_units = "nondim";
  double td = 0, bbar = 0, pbar = 0, band = 0;
  bool verify = false, refine = false, as_json = false;
};

// Achieved ACTBAND of the catalogue's run at control dr (E_th on the ordered-band line).
double simulate_band(const orbmaint::leo::CatalogueSpec& spec, double td, double bbar, double pbar, double dr) {
  using namespace orbmaint::leo;
  Problem p = spec.base;
  p.sc.td = td;
  p.sc.bbar = bbar;
  p.sc.pbar = pbar;
  p.dr = dr;
  p.eth = -1.0 / (2.0 * (1.0 + dr));
  return run_trajectory(p, spec.options).actband;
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
      const io::RunSpec sc = io::resolve(io::normalise_layer(io::read_json_file(q.spacecraft), "spacecraft"));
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
      const double got = simulate_band(spec, td, bbar, pbar, s.dr);
      js["verified_actband"] = got;
      js["verified_rel_error"] = (got - band) / band;
    }
    if (q.refine) {
      // Illinois on f(dr) = simulated ACTBAND - band over the grid interval, from the estimate.
      auto g = [&](double dr) { return simulate_band(spec, td, bbar, pbar, dr) - band; };
      double a = s.dr_lo, b = s.dr_hi, ga = g(a), gb = g(b);
      int side = 0, iters = 0;
      double x = s.dr, gx = g(x);
      if (ga * gb > 0.0) {
        js["refine_status"] = "no sign change of the simulated band over the grid interval";
      } else {
        while (std::fabs(gx) > 1e-9 * band && iters < 100) {
          if ((gx < 0) == (ga < 0)) {
            a = x;
            ga = gx;
            if (side == -1) gb *= 0.5;
            side = -1;
          } else {
            b = x;
            gb = gx;
            if (side == +1) ga *= 0.5;
            side = +1;
          }
          x = b - gb * (b - a) / (gb - ga);
          gx = g(x);
          ++iters;
        }
        js["refine_status"] = std::fabs(gx) <= 1e-9 * band ? "converged" : "not converged in 100 simulations";
        js["refined_dr"] = x;
        js["refined_eth"] = -1.0 / (2.0 * (1.0 + x));
        js["refined_band_km"] = 2.0 * x * spec.rb_km;
        js["refined_actband"] = gx + band;
        js["refined_rel_error"] = gx / band;
        js["refine_simulations"] = iters + 3;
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

int run_geo(const std::string& config, const std::string& out, int threads, bool force, bool as_json) {
  using namespace orbmaint;
  const geo::GeoStudySpec spec = geo::read_geo_spec(io::read_json_file(config), "config");
  if (::access(directory_of(out).c_str(), W_OK) != 0)
    throw leo::InvalidInput("out", "directory of '" + out + "' does not exist or is not writable");
  if (::access(out.c_str(), F_OK) == 0 && !force) throw leo::InvalidInput("out", "'" + out + "' exists: use --force to replace it");
  const double t0 = sweep::wall_seconds();
  const geo::GeoResults res = geo::run_geo_study(spec, threads);
  const double dt = sweep::wall_seconds() - t0;
  const geo::GeoSelection sel = geo::select(spec, res);
  const std::size_t p = geo::nominal_separation(spec);
  const geo::GeoHistory best = geo::history(spec, 0, spec.separation_h[p], sel.best_ratio[p]);
  const geo::GeoHistory target =
      spec.has_target ? geo::history(spec, 0, spec.separation_h[p], sel.target_ratio[p]) : geo::GeoHistory{};
  const std::string tmp = out + ".tmp";
  geo::write_geo_h5(tmp, spec, res, sel, best, target);
  if (std::rename(tmp.c_str(), out.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + out + "'");
  }
  json summary = geo::geo_summary(spec, res, sel);
  summary["seconds"] = dt;
  summary["out"] = out;
  if (as_json) {
    std::cout << summary.dump(2) << "\n";
    return 0;
  }
  std::printf("orbmaint geo: %zu first-burn times x %zu separations x %zu splits = %zu cases in %.3f s -> %s\n",
              spec.start_s.size(), spec.separation_h.size(), spec.ratio.size(), res.ecc.size(), dt, out.c_str());
  std::printf("  initial drift %+.4f deg/day; selection by %s\n", summary["initial_drift_deg_day"].get<double>(),
              summary["selection"].get<std::string>().c_str());
  std::printf("  %-19s  %8s  %-24s  %-34s  %s\n", "first burn (UTC)", "dV m/s", "min-e split @ nominal",
              spec.has_target ? "target-longitude split @ nominal" : "", "min over separations");
  for (const json& s : summary["starts"]) {
    std::printf("  %-19s  %8.4f  x=%.2f e=%.3e D=%+.4f  ", s["first_burn_utc"].get<std::string>().c_str(),
                s["dv_total_m_s"].get<double>(), s["min_ecc"]["ratio"].get<double>(), s["min_ecc"]["ecc"].get<double>(),
                s["min_ecc"]["drift_deg_day"].get<double>());
    if (s.contains("target"))
      std::printf("x=%.2f e=%.3e lon=%+8.3f  ", s["target"]["ratio"].get<double>(), s["target"]["ecc"].get<double>(),
                  s["target"]["longitude_deg"].get<double>());
    std::printf("e=%.3e at %.2f h\n", s["over_separations"]["ecc_min"].get<double>(),
                s["over_separations"]["separation_h_at_min"].get<double>());
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"orbmaint: single-burn orbit-maintenance mapping (Gardner 1994). Nondimensional units: "
               "length r_b, mass m_b, time t_b = sqrt(r_b^3/mu) (one orbit = 2*pi), energy mu/r_b."};
  app.set_version_flag("--version", std::string(orbmaint::kVersion));
  app.require_subcommand(1);

  CLI::App* sim = app.add_subcommand("simulate", "Propagate one trajectory under the single-burn control law");
  std::string config, legacy, series, arcs;
  bool as_json = false;
  std::string law, integrator;
  sim->add_option("--config", config, "JSON run file (keys as the flags below, with _ for -; or a "
                                      "dimensional \"spacecraft\" block)")->check(CLI::ExistingFile);
  sim->add_option("--legacy-input", legacy, "the 1994 input file of Appendix D (nine lines: value, then name)")
      ->check(CLI::ExistingFile);
  std::vector<NumberFlag> numbers = {
      {"--td", "td", "thrust capability / initial drag T/D (nondimensional, >= 0) [75]"},
      {"--bbar", "bbar", "ballistic coefficient B/(rho_b r_b) (nondimensional, > 0) [24039.01513]"},
      {"--pbar", "pbar", "mass-flow parameter V_b/(g0 Isp) (nondimensional) [0.7902309754]"},
      {"--beta-bar", "beta_bar", "atmosphere r_b / scale height (nondimensional) [140.728674]"},
      {"--alpha-deg", "alpha_deg", "thrust elevation above the local horizontal, degrees, |alpha| < 90 [70]"},
      {"--r0", "r0", "initial circular radius, r_b [1]"},
      {"--m0", "m0", "initial mass, m_b [1]"},
      {"--dr", "dr", "allowed decay before thrusting, r_th = r0 - dr (r_b) [0.001035681]"},
      {"--eth", "eth", "thrust cut-off specific energy E_th (mu/r_b, < 0) [-0.499492695]"},
      {"--band-km", "band_km", "ordered band, km: sets dr = (band/2)/r_b and E_th = -1/(2(1+dr))"},
      {"--rb-km", "rb_km", "base radius r_b for --band-km, km [6638.137]"},
      {"--orbits", "orbits", "length of run, orbits (2*pi t_b each) [50]"},
      {"--tol", "tol", "dopri5/taylor/cvode relative and absolute tolerance [1e-12]"},
      {"--steps-per-orbit", "steps_per_orbit", "rk4 and legacy fixed steps per orbit (legacy STEP = 1/this) [5000]"},
      {"--print-interval", "print_interval", "series record interval, orbits [0.1 with --series]"},
      {"--decay-floor", "decay_floor", "sliding: stop with status decayed below this radius, r_b [0.985]"},
  };
  for (NumberFlag& n : numbers) n.opt = sim->add_option(n.flag, n.value, n.help);
  long max_steps = 0, max_events = 0;
  CLI::Option* o_steps = sim->add_option("--max-steps", max_steps, "budget of integration steps [1e8]");
  CLI::Option* o_events = sim->add_option("--max-events", max_events, "budget of located events [1e6]");
  CLI::Option* o_law = sim->add_option("--law", law, "control law: sliding (continuous-time limit, default) or "
                                                     "legacy (the 1994 program step by step)");
  CLI::Option* o_int = sim->add_option("--integrator", integrator, "sliding-law integrator: taylor (adaptive "
                                                                   "Taylor series, default), dopri5 (adaptive Runge-Kutta 5(4)), rk4 (fixed step), cvode (SUNDIALS Adams) or cvode-bdf");
  sim->add_option("--series", series, "write the time series (ORBPAR+ORBEL+ORBETC columns) to this CSV file");
  sim->add_option("--arcs", arcs, "write the thrusting arcs (orbit_begin, orbit_end, burn|slide) to this CSV file");
  sim->add_flag("--json", as_json, "print one JSON object instead of the text summary");

  CLI::App* cat = app.add_subcommand("catalogue", "Compute the band maps of a configuration grid into HDF5");
  std::string cat_config;
  orbmaint::leo::BuildOptions build;
  bool cat_json = false;
  cat->add_option("--config", cat_config, "catalogue run file (JSON: grid, bands, alpha_deg, orbits, law, ...)")
      ->required()
      ->check(CLI::ExistingFile);
  cat->add_option("--out", build.out, "output HDF5 file (written beside, renamed into place when complete)")->required();
  cat->add_option("--threads", build.threads, "OpenMP threads [all cores]")->check(CLI::Range(1, 1024));
  cat->add_flag("--resume", build.resume, "continue from the checkpoint OUT.checkpoint");
  cat->add_flag("--force", build.force, "replace an existing output (and discard its checkpoint)");
  cat->add_flag("--quiet", build.quiet, "no progress bar");
  cat->add_option("--checkpoint-every", build.batch, "points per checkpoint batch [1000]")->check(CLI::Range(1, 1000000));
  cat->add_flag("--json", cat_json, "print the summary as JSON");

  CLI::App* look = app.add_subcommand("lookup", "Control settings (dr, E_th) that give a requested band");
  LookupRequest lq;
  look->add_option("--catalogue", lq.catalogue, "catalogue HDF5 file from orbmaint catalogue")->required();
  CLI::Option* o_label = look->add_option("--label", lq.label, "configuration label, e.g. 234");
  CLI::Option* o_ltd = look->add_option("--td", lq.td, "T/D (with --bbar and --pbar: interpolated between grid configurations)");
  CLI::Option* o_lb = look->add_option("--bbar", lq.bbar, "nondimensional ballistic coefficient");
  CLI::Option* o_lp = look->add_option("--pbar", lq.pbar, "nondimensional mass-flow parameter");
  CLI::Option* o_lsc = look->add_option("--spacecraft", lq.spacecraft, "a simulate run file (dimensional spacecraft or td/bbar/pbar)")
                           ->check(CLI::ExistingFile);
  look->add_option("--band", lq.band, "requested actual band (ACTBAND), in --band-units")->required();
  look->add_option("--band-units", lq.band_units, "nondim (r_b, default) or km");
  look->add_flag("--verify", lq.verify, "re-simulate each solution and report the achieved band");
  look->add_flag("--refine", lq.refine, "solve for dr by simulation until the band matches to 1e-9 relative");
  look->add_flag("--json", lq.as_json, "print one JSON object");

  CLI::App* geo_cmd = app.add_subcommand("geo", "GEO two-burn station acquisition: split ratio x burn times map (Chouw 2013)");
  std::string geo_config, geo_out;
  int geo_threads = 0;
  bool geo_force = false, geo_json = false;
  geo_cmd->add_option("--config", geo_config, "GEO study run file (JSON: elements with angle units, epoch, first_burn, "
                                               "separation_h, ratio, target_longitude_deg, ...)")
      ->required()
      ->check(CLI::ExistingFile);
  geo_cmd->add_option("--out", geo_out, "output HDF5 file (written beside, renamed into place when complete)")->required();
  geo_cmd->add_option("--threads", geo_threads, "OpenMP threads [all cores]")->check(CLI::Range(1, 1024));
  geo_cmd->add_flag("--force", geo_force, "replace an existing output");
  geo_cmd->add_flag("--json", geo_json, "print the summary as one JSON object");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "orbmaint: " << e.what() << "\n";
    return 2;
  }

  try {
    if (sim->parsed()) {
      json flags = json::object();
      for (const NumberFlag& n : numbers)
        if (n.opt->count()) flags[n.key] = n.value;
      if (o_steps->count()) flags["max_steps"] = max_steps;
      if (o_events->count()) flags["max_events"] = max_events;
      if (o_law->count()) flags["law"] = law;
      if (o_int->count()) flags["integrator"] = integrator;
      return run_simulate(config, legacy, flags, series, arcs, as_json);
    }
    if (cat->parsed()) return run_catalogue(cat_config, build, cat_json);
    if (geo_cmd->parsed()) return run_geo(geo_config, geo_out, geo_threads, geo_force, geo_json);
    if (look->parsed()) {
      const int ways = (o_label->count() ? 1 : 0) + (o_lsc->count() ? 1 : 0) +
                       ((o_ltd->count() || o_lb->count() || o_lp->count()) ? 1 : 0);
      if (ways != 1) throw orbmaint::leo::InvalidInput("lookup", "give exactly one of --label, --td/--bbar/--pbar, --spacecraft");
      if (!o_label->count() && !o_lsc->count() && !(o_ltd->count() && o_lb->count() && o_lp->count()))
        throw orbmaint::leo::InvalidInput("lookup", "--td, --bbar and --pbar go together");
      return run_lookup(lq);
    }
  } catch (const orbmaint::leo::InvalidInput& e) {
    std::cerr << "orbmaint: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "orbmaint: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
