// apps/orbmaint.cpp: the orbmaint command line.
//
//   orbmaint simulate [--config F.json] [--legacy-input F] [flags]   one LEO maintenance trajectory
//   orbmaint catalogue --config F.json --out F.h5                     the band maps of a grid
//   orbmaint lookup --catalogue F.h5 --label 234 --band X             (dr, E_th) for a requested band
//   orbmaint geo --config F.json --out F.h5                           the GEO two-burn map
//
// This file holds the flags and the dispatch; each subcommand's work is in apps/cmd_*.cpp.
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

#include "commands.hpp"
#include "orbmaint/leo/problem.hpp"
#include "orbmaint/version.hpp"

namespace {

using orbmaint::cli::json;
using namespace orbmaint::cli;

// A flag that, when given, sets one key of the command-line layer.
struct NumberFlag {
  const char* flag;
  const char* key;
  const char* help;
  double value = 0.0;
  CLI::Option* opt = nullptr;
};

// "50,100,200" -> [50, 100, 200]; the values are checked with the run (leo::validate).
json parse_horizons(const std::string& text) {
  json out = json::array();
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size())
      throw orbmaint::leo::InvalidInput("horizons", "must be a comma-separated list of numbers of orbits, not '" + text + "'");
    out.push_back(v);
    at = comma + 1;
  }
  return out;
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
      {"--dry-mass", "dry_mass", "sliding: mass with the propellant spent, m_b, 0 <= dry mass < m0 [0: none]"},
      {"--settle-window", "settle_window", "sliding: the band is settled after this many orbits without growth [0: off]"},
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
  std::string horizons;
  bool until_settled = false;
  CLI::Option* o_hor = sim->add_option("--horizons", horizons, "sliding: also report the run over [0, h] for "
                                                               "each h of this comma list (orbits, increasing, <= --orbits)");
  CLI::Option* o_until = sim->add_flag("--until-settled", until_settled, "sliding: stop once the band has settled "
                                                                         "(window 500 orbits unless --settle-window) or at --orbits");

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
      if (o_hor->count()) flags["horizons"] = parse_horizons(horizons);
      if (o_until->count()) flags["until_settled"] = true;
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
