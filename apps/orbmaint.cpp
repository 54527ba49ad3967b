// apps/orbmaint.cpp: the orbmaint command line.
//
//   orbmaint simulate [--config F.json] [--legacy-input F] [flags]   one LEO maintenance trajectory
//
// Exit status: 0 success, 2 bad input (one line on stderr naming the parameter; nothing written),
// 1 any other failure.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "config.hpp"
#include "orbmaint/leo/simulate.hpp"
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
                 bool as_json) {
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
  const leo::Result r = leo::simulate(spec.problem, spec.options);
  if (!series.empty()) io::write_series_csv(series, r);
  if (as_json) {
    json out = io::result_to_json(r, spec.inputs, spec.resolved);
    if (!series.empty()) out["series"] = series;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << io::result_to_text(r, spec.resolved);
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
  std::string config, legacy, series;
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
      {"--tol", "tol", "dopri5 relative and absolute tolerance [1e-12]"},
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
  CLI::Option* o_int = sim->add_option("--integrator", integrator, "sliding-law integrator: dopri5 (adaptive, "
                                                                   "default) or rk4 (fixed step)");
  sim->add_option("--series", series, "write the time series (ORBPAR+ORBEL+ORBETC columns) to this CSV file");
  sim->add_flag("--json", as_json, "print one JSON object instead of the text summary");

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
      return run_simulate(config, legacy, flags, series, as_json);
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
