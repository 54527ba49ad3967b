// apps/orbmaint.cpp: the orbmaint command line.
//
//   orbmaint simulate [--config F.json] [--legacy-input F] [flags]   one LEO maintenance trajectory
//   orbmaint catalogue --config F.json --out F.h5                     the band maps of a grid
//   orbmaint lookup --catalogue F.h5 --label 234 --band X             (dr, E_th) for a requested band
//   orbmaint geo --config F.json --out F.h5                           the GEO two-burn map
//
// This file holds the flags and the dispatch; each subcommand's work is in apps/cmd_*.cpp.
// Exit status: 0 success, 2 bad input (one line on stderr naming the parameter; nothing written),
// 128 + the signal when SIGINT or SIGTERM stops it, 1 any other failure.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "mpi_team.hpp"
#include "orbmaint/io/leo/lanes_setting.hpp"
#include "orbmaint/io/leo/table1.hpp"
#include "orbmaint/io/sweep.hpp"
#include "orbmaint/leo/problem.hpp"
#include "orbmaint/version.hpp"

namespace {

// The exit statuses of every command but lookup (whose footer adds what "no setting" means).
constexpr const char* kExitStatus =
    "Exit status: 0 done, 2 bad input (one line on stderr naming the parameter; nothing written), 130 or 143 "
    "interrupted by SIGINT or SIGTERM (nothing written), 1 any other failure.";
constexpr const char* kCatalogueExitStatus =
    "Exit status: 0 done, 2 bad input (one line on stderr naming the parameter; nothing written), 130 or 143 "
    "interrupted by SIGINT or SIGTERM (the finished points are kept; it prints the command that resumes), "
    "1 any other failure.";

using orbmaint::cli::json;
using namespace orbmaint::cli;

// A flag that, when given, sets one key of the command-line layer.
struct NumberFlag {
  const char* flag;
  const char* key;
  const char* help;
  std::string text = {};
  CLI::Option* opt = nullptr;
};

// This very command line with --resume (added if absent), quoted for a POSIX shell.
std::string resume_command(int argc, char** argv) {
  std::string cmd;
  bool has_resume = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    has_resume = has_resume || a == "--resume";
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789-_./=:,+@%") == std::string::npos;
    std::string quoted = "'";
    for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    cmd += (i ? " " : "") + (plain ? a : quoted + "'");
  }
  return has_resume ? cmd : cmd + " --resume";
}

// A number given on the command line: a decimal such as 75, -0.5 or 1e-3, finite. Numeric flags
// are read as text and converted here, because CLI11 reads an empty value as 0 and accepts hex.
bool is_decimal(const std::string& text) {
  static const std::regex decimal(R"([+-]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][+-]?[0-9]+)?)");
  return std::regex_match(text, decimal);
}

double flag_number(const std::string& flag, const std::string& text) {
  if (!is_decimal(text))
    throw orbmaint::leo::InvalidInput(flag, "'" + text + "' is not a number (give a decimal such as 75, 0.5 or 1e-3)");
  const double v = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(v))
    throw orbmaint::leo::InvalidInput(flag, "'" + text + "' is out of range (numbers must be finite, |x| < 1.8e308)");
  return v;
}

// "50,100,200" -> [50, 100, 200]; the values are checked with the run (leo::validate).
json parse_horizons(const std::string& text) {
  json out = json::array();
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    if (item.empty())
      throw orbmaint::leo::InvalidInput("horizons",
                                        "must be a comma-separated list of numbers of orbits, not '" + text + "'");
    out.push_back(flag_number("--horizons", item));
    at = comma + 1;
  }
  return out;
}

// CLI11's Range says "Value abc not in range 1 to 1024" for "abc" and "1.5" alike: say what is allowed.
CLI::Validator whole_number(long lo, long hi) {
  const std::string allowed = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, allowed](std::string& text) -> std::string {
        // Any decimal that is a whole number, 1000 or 1e3 (the decimals flag_number reads; no hex,
        // no spaces), as the budgets of simulate take them.
        const double v = is_decimal(text) ? std::strtod(text.c_str(), nullptr) : std::nan("");
        if (!(v >= lo && v <= hi) || v != std::floor(v)) return "must be " + allowed + " (got '" + text + "')";
        text = std::to_string(static_cast<long>(v));  // what the option then reads as an integer
        return "";
      },
      "in [" + std::to_string(lo) + " - " + std::to_string(hi) + "]");
}

// CLI11's messages for the two commonest slips, a misspelled command and a misspelled flag, name
// neither what was typed nor what is allowed: say both.
std::string parse_error_line(CLI::App& app, int argc, char** argv, const CLI::ParseError& e) {
  if (argc < 2 || std::string(argv[1]).rfind("-", 0) == 0) return e.what();
  const std::string first = argv[1];
  std::string commands;
  CLI::App* sub = nullptr;
  for (CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
    commands += (commands.empty() ? "" : ", ") + s->get_name();
    if (s->get_name() == first) sub = s;
  }
  if (!sub) return "'" + first + "' is not a command (allowed: " + commands + "; see orbmaint --help)";
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      if (a.rfind("--", 0) != 0) continue;
      const std::string name = a.substr(0, a.find('='));
      if (!sub->get_option_no_throw(name))
        return name + ": unknown option of orbmaint " + first + " (see orbmaint " + first + " --help)";
    }
  }
  return e.what();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "orbmaint: single-burn orbit-maintenance mapping (Gardner 1994). Nondimensional units: "
      "length r_b, mass m_b, time t_b = sqrt(r_b^3/mu) (one orbit = 2*pi), energy mu/r_b."};
  app.set_version_flag("--version", std::string(orbmaint::kVersion));
  app.require_subcommand(1);

  CLI::App* sim = app.add_subcommand("simulate", "Propagate one trajectory under the single-burn control law");
  std::string config, legacy, series, arcs;
  bool as_json = false;
  std::string law, integrator;
  sim->add_option("--config", config,
                  "JSON run file (keys as the flags below, with _ for -; or a "
                  "dimensional \"spacecraft\" block)")
      ->check(CLI::ExistingFile);
  sim->add_option("--legacy-input", legacy, "the 1994 input file of Appendix D (nine lines: value, then name)")
      ->check(CLI::ExistingFile);
  std::vector<NumberFlag> numbers = {
      {"--td", "td", "thrust capability / initial drag T/D (nondimensional, >= 0) [75]"},
      {"--bbar", "bbar", "ballistic coefficient B/(rho_b r_b) (nondimensional, > 0) [24039.01513]"},
      {"--pbar", "pbar", "mass-flow parameter V_b/(g0 Isp) (nondimensional, >= 0) [0.7902309754]"},
      {"--beta-bar", "beta_bar", "atmosphere r_b / scale height (nondimensional, >= 0) [140.728674]"},
      {"--alpha-deg", "alpha_deg", "thrust elevation above the local horizontal, degrees, |alpha| < 90 [70]"},
      {"--r0", "r0", "initial circular radius, r_b, > 0 [1]"},
      {"--m0", "m0", "initial mass, m_b, > 0 [1]"},
      {"--dr", "dr", "allowed decay before thrusting, r_th = r0 - dr (r_b, 0 <= dr < r0) [0.001035681]"},
      {"--eth", "eth", "thrust cut-off specific energy E_th (mu/r_b, < 0) [-0.499492695]"},
      {"--band-km", "band_km",
       "ordered band (the control setting, not the achieved ACTBAND), km, >= 0: sets "
       "dr = (ordered band/2)/r_b and E_th = -1/(2(1+dr)) [none: --dr and --eth]"},
      {"--rb-km", "rb_km", "base radius r_b for the ordered band --band-km, km, > 0 [6638.137]"},
      {"--orbits", "orbits", "length of run, orbits (2*pi t_b each), in (0, 1e5] [50]"},
      {"--tol", "tol", "dopri5, taylor, cvode and cvode-bdf relative and absolute tolerance, in [1e-15, 1e-2] [1e-12]"},
      {"--steps-per-orbit", "steps_per_orbit", "rk4 and legacy fixed steps per orbit (legacy STEP = 1/this), in [8, 1e7] [5000]"},
      {"--print-interval", "print_interval", "series record interval, orbits, > 0, for --series [0.1]"},
      {"--decay-floor", "decay_floor", "sliding: stop with status decayed below this radius, r_b, in (0, r0 - dr) [0.985]"},
      {"--dry-mass", "dry_mass", "sliding: mass with the propellant spent, m_b, 0 <= dry mass < m0 [0: none]"},
      {"--settle-window", "settle_window",
       "sliding: the band is settled after this many orbits without growth [0: off]"},
  };
  for (NumberFlag& n : numbers) n.opt = sim->add_option(n.flag, n.text, n.help)->type_name("NUMBER");
  sim->footer(kExitStatus);
  std::string sim_label;
  CLI::Option* o_sim_label = sim->add_option("--label", sim_label,
                                             "a Table 1 configuration by its three 1-based indices (T/D, B, Isp): "
                                             "234 = T/D 75, B 150 kg/m^2, Isp 1000 s; sets td, bbar, pbar");
  std::string max_steps, max_events;
  CLI::Option* o_steps =
      sim->add_option("--max-steps", max_steps, "budget of integration steps, a whole number in [1, 1e12] [1e8]")
          ->type_name("NUMBER");
  CLI::Option* o_events =
      sim->add_option("--max-events", max_events, "budget of located events, a whole number in [1, 1e12] [1e6]")
          ->type_name("NUMBER");
  CLI::Option* o_law = sim->add_option("--law", law,
                                       "control law: sliding (continuous-time limit, default) or "
                                       "legacy (the 1994 program step by step)");
  CLI::Option* o_int = sim->add_option("--integrator", integrator,
                                       "sliding-law integrator: taylor (adaptive "
                                       "Taylor series, default), dopri5 (adaptive Runge-Kutta 5(4)), rk4 (fixed step), "
                                       "cvode (SUNDIALS Adams) or cvode-bdf");
  sim->add_option("--series", series, "write the time series (ORBPAR+ORBEL+ORBETC columns) to this CSV file");
  sim->add_option("--arcs", arcs, "write the thrusting arcs (orbit_begin, orbit_end, burn|slide) to this CSV file");
  sim->add_flag("--json", as_json, "print one JSON object instead of the text summary");
  std::string horizons;
  bool until_settled = false;
  CLI::Option* o_hor = sim->add_option("--horizons", horizons,
                                       "sliding: also report the run over [0, h] for "
                                       "each h of this comma list (orbits, increasing, <= --orbits)");
  CLI::Option* o_until = sim->add_flag("--until-settled", until_settled,
                                       "sliding: stop once the band has settled "
                                       "(window 500 orbits unless --settle-window) or at --orbits");

  CLI::App* cat = app.add_subcommand("catalogue",
                                     "Compute the band maps of a configuration grid into HDF5 (under mpirun: "
                                     "shared by the ranks, rank 0 writing; the file is the same)");
  std::string cat_config;
  orbmaint::leo::BuildOptions build;
  bool cat_json = false;
  cat->add_option("--config", cat_config, "catalogue run file (JSON: grid, bands, alpha_deg, orbits, law, ...)")
      ->required()
      ->check(CLI::ExistingFile);
  cat->add_option("--out", build.out, "output HDF5 file (written beside, renamed into place when complete)")
      ->required();
  cat->add_option("--threads", build.threads, "OpenMP threads (per rank under mpirun) [the cores this process may use]")
      ->transform(whole_number(1, 1024));
  cat->add_flag(
      "--resume", build.resume,
      "continue from the checkpoint OUT.checkpoint (an existing OUT is replaced only with a checkpoint or --force)");
  cat->add_flag("--force", build.force, "replace an existing output (and discard its checkpoint)");
  cat->add_flag("--quiet", build.quiet, "no progress bar");
  cat->add_option("--checkpoint-every", build.batch,
                  "points per checkpoint batch at most (whole blocks: up to 1024 bands of one configuration) [1000]")
      ->transform(whole_number(1, 1000000));
  cat->add_flag("--json", cat_json, "print the summary as JSON");
  cat->footer(kCatalogueExitStatus);

  CLI::App* look = app.add_subcommand(
      "lookup",
      "Control settings (dr, E_th) that give a requested actual band (ACTBAND): from the catalogue for a "
      "grid configuration, by simulating the spacecraft for any other");
  look->footer(
      "Exit status: 0 an answer (also when no setting gives the band: then `solutions` is empty and the "
      "text says why: the reachable band range, no ok point, or every setting dropped by --mission-orbits), "
      "2 bad input (one line on stderr naming the parameter), 1 any other failure.");
  LookupRequest lq;
  std::string l_td, l_bbar, l_pbar, l_band, l_band_km;
  look->add_option("--catalogue", lq.catalogue, "catalogue HDF5 file from orbmaint catalogue")->required();
  CLI::Option* o_label = look->add_option("--label", lq.label,
                                          "configuration label, e.g. 234 (Table 1 indices of "
                                          "T/D, B, Isp)");
  CLI::Option* o_ltd =
      look->add_option("--td", l_td, "thrust capability / initial drag T/D, > 0 (with --bbar and --pbar; off the grid: simulated)")->type_name("NUMBER");
  CLI::Option* o_lb = look->add_option("--bbar", l_bbar, "ballistic coefficient B/(rho_b r_b) (nondimensional, > 0)")->type_name("NUMBER");
  CLI::Option* o_lp = look->add_option("--pbar", l_pbar, "mass-flow parameter V_b/(g0 Isp) (nondimensional, > 0)")->type_name("NUMBER");
  CLI::Option* o_lsc = look->add_option("--spacecraft", lq.spacecraft,
                                        "a simulate run file (dimensional spacecraft "
                                        "block: results also in km, kg, days; or td/bbar/pbar)")
                           ->check(CLI::ExistingFile);
  CLI::Option* o_band =
      look->add_option("--band", l_band, "requested actual band (ACTBAND), > 0, in --band-units")->type_name("NUMBER");
  CLI::Option* o_band_km = look->add_option("--band-km", l_band_km,
                                            "requested actual band (ACTBAND), km "
                                            "(with the catalogue's r_b)")
                               ->type_name("NUMBER");
  o_band->excludes(o_band_km);
  CLI::Option* o_bunits =
      look->add_option("--band-units", lq.band_units, "units of --band: nondim (r_b, default) or km");
  look->add_option("--scan-points", lq.scan_points, "off the grid: settings scanned along the ordered-band line, 2 to 1e6 [800]")
      ->transform(whole_number(2, 1000000));
  look->add_flag("--verify", lq.verify, "on the grid: re-simulate each solution and report the achieved band");
  look->add_flag("--refine", lq.refine,
                 "on the grid: solve for dr by simulation until the band matches to 1e-9 "
                 "relative (off the grid every answer is refined)");
  look->add_flag("--json", lq.as_json, "print one JSON object");
  std::string l_horizon;
  CLI::Option* o_lhorizon = look->add_option("--horizon", l_horizon,
                                             "answer from this horizon of a mission catalogue, "
                                             "orbits (one of its horizons) [the first]")
                                ->type_name("NUMBER");
  look->add_flag("--settled", lq.settled,
                 "answer from the settled band of a mission catalogue (its settle values) instead of a horizon");
  std::string l_mission;
  CLI::Option* o_lmission = look->add_option("--mission-orbits", l_mission,
                                             "keep only settings whose band stays within the request and whose "
                                             "propellant lasts this many orbits (<= the catalogue's last horizon)")
                                ->type_name("NUMBER");

  CLI::App* geo_cmd =
      app.add_subcommand("geo", "GEO two-burn station acquisition: split ratio x burn times map (Chouw 2013)");
  std::string geo_config, geo_out;
  int geo_threads = 0;
  bool geo_force = false, geo_json = false;
  geo_cmd
      ->add_option("--config", geo_config,
                   "GEO study run file (JSON: elements with angle units, epoch, first_burn, "
                   "separation_h, ratio, target_longitude_deg, ...)")
      ->required()
      ->check(CLI::ExistingFile);
  geo_cmd->add_option("--out", geo_out, "output HDF5 file (written beside, renamed into place when complete)")
      ->required();
  geo_cmd
      ->add_option("--threads", geo_threads, "OpenMP threads [the cores this process may use]")
      ->transform(whole_number(1, 1024));
  geo_cmd->add_flag("--force", geo_force, "replace an existing output");
  geo_cmd->add_flag("--json", geo_json, "print the summary as one JSON object");
  geo_cmd->footer(kExitStatus);

  // Under mpirun every rank sees the same flags and files: rank 0 alone reports what is wrong, each
  // line in one write so that the launcher's forwarding cannot split it.
  const bool quiet = orbmaint::cli::secondary_rank();
  const auto say = [](const std::string& line) {
    const std::string text = line + "\n";
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return quiet ? 0 : app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return quiet ? 0 : app.exit(e);
  } catch (const CLI::Success& e) {
    return quiet ? 0 : app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (!quiet) say("orbmaint: " + parse_error_line(app, argc, argv, e));
    return 2;
  }

  try {
    orbmaint::leo::check_lanes_setting();
    // Only the catalogue is shared by ranks; anything else would run once per rank, each the same.
    if (!cat->parsed() && orbmaint::cli::several_ranks())
      throw orbmaint::leo::InvalidInput("mpi", "only `orbmaint catalogue` runs across MPI ranks: run " +
                                                   app.get_subcommands().front()->get_name() + " as one process");
    if (sim->parsed()) {
      json flags = json::object();
      for (const NumberFlag& n : numbers)
        if (n.opt->count()) flags[n.key] = flag_number(n.flag, n.text);
      if (o_steps->count()) flags["max_steps"] = flag_number("--max-steps", max_steps);
      if (o_events->count()) flags["max_events"] = flag_number("--max-events", max_events);
      if (o_law->count()) flags["law"] = law;
      if (o_int->count()) flags["integrator"] = integrator;
      if (o_sim_label->count()) {
        for (const char* k : {"td", "bbar", "pbar"})
          if (flags.contains(k))
            throw orbmaint::leo::InvalidInput("--label",
                                              std::string("conflicts with --") + k + ": give one or the other");
        const orbmaint::leo::Table1Configuration c = orbmaint::leo::table1_configuration(sim_label, "--label");
        flags["td"] = c.td;
        flags["bbar"] = c.bbar;
        flags["pbar"] = c.pbar;
      }
      if (o_hor->count()) flags["horizons"] = parse_horizons(horizons);
      if (o_until->count()) flags["until_settled"] = true;
      return run_simulate(config, legacy, flags, series, arcs, as_json);
    }
    if (cat->parsed()) return run_catalogue(cat_config, build, cat_json);
    if (geo_cmd->parsed()) return run_geo(geo_config, geo_out, geo_threads, geo_force, geo_json);
    if (look->parsed()) {
      if (o_band->count()) lq.band = flag_number("--band", l_band);
      if (o_lhorizon->count()) {
        lq.horizon = flag_number("--horizon", l_horizon);
        if (!(lq.horizon > 0.0)) throw orbmaint::leo::InvalidInput("horizon", "must be a number of orbits > 0");
      }
      if (o_lmission->count()) {
        lq.mission_orbits = flag_number("--mission-orbits", l_mission);
        if (!(lq.mission_orbits > 0.0))
          throw orbmaint::leo::InvalidInput("mission-orbits", "must be a number of orbits > 0");
      }
      if (o_band_km->count()) lq.band_km = flag_number("--band-km", l_band_km);
      if (o_ltd->count()) lq.td = flag_number("--td", l_td);
      if (o_lb->count()) lq.bbar = flag_number("--bbar", l_bbar);
      if (o_lp->count()) lq.pbar = flag_number("--pbar", l_pbar);
      const int ways = (o_label->count() ? 1 : 0) + (o_lsc->count() ? 1 : 0) +
                       ((o_ltd->count() || o_lb->count() || o_lp->count()) ? 1 : 0);
      if (ways != 1)
        throw orbmaint::leo::InvalidInput("lookup", "give exactly one of --label, --td/--bbar/--pbar, --spacecraft");
      if (!o_label->count() && !o_lsc->count() && !(o_ltd->count() && o_lb->count() && o_lp->count()))
        throw orbmaint::leo::InvalidInput("lookup", "--td, --bbar and --pbar go together");
      if (o_bunits->count() && o_band_km->count())
        throw orbmaint::leo::InvalidInput("band-units", "is for --band; --band-km is in km already");
      if (o_label->count() && lq.label.empty())  // an empty label would mean "none" further on
        throw orbmaint::leo::InvalidInput("--label", "must be a configuration of the catalogue (such as 234), not empty");
      lq.has_band = o_band->count() > 0;
      lq.has_band_km = o_band_km->count() > 0;
      if (!lq.has_band && !lq.has_band_km)
        throw orbmaint::leo::InvalidInput("--band", "is required: --band or --band-km");
      return run_lookup(lq);
    }
  } catch (const orbmaint::sweep::QuietExit&) {
    return 0;
  } catch (const orbmaint::leo::InvalidInput& e) {
    // The libraries, shared with Python, name a parameter bare (`label:`, `out:`); where it came
    // from a flag the user typed, it is named as typed. A bare name that no flag gave stays as it
    // is: a run file's key, a default's, or a value read from a --spacecraft file.
    bool a_flag = false;
    for (const CLI::App* sub : {sim, cat, look, geo_cmd})
      if (sub->parsed())
        if (const CLI::Option* o = sub->get_option_no_throw("--" + e.param())) a_flag = o->count() > 0;
    if (!quiet) say(std::string("orbmaint: ") + (a_flag ? "--" : "") + e.what());
    return 2;
  } catch (const orbmaint::sweep::Interrupted& e) {
    if (!quiet)
      say(std::string("orbmaint: ") + e.what() +
          (e.resumable() ? "; to continue, run: " + resume_command(argc, argv) : std::string()));
    return 128 + e.signal();
  } catch (const std::exception& e) {
    if (!quiet) say(std::string("orbmaint: error: ") + e.what());
    return 1;
  }
  return 0;
}
