// apps/cmd_catalogue.cpp: orbmaint catalogue (the band maps); lookup is in apps/cmd_lookup.cpp.

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "mpi_team.hpp"
#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/catalogue_run.hpp"

namespace orbmaint::cli {

int run_catalogue(const std::string& config, const orbmaint::leo::BuildOptions& opt, bool as_json) {
  using namespace orbmaint;
  const leo::CatalogueSpec spec = leo::read_catalogue_spec(io::read_json_file(config), "config");
  leo::BuildOptions build = opt;
  build.inputs.push_back(config);
  // Started by mpirun: the ranks share the catalogue (rank 0 reports; the others end quietly).
  const std::unique_ptr<sweep::Team> team = join_mpi_job();
  build.team = team.get();
  const json out = leo::run_catalogue(spec, build);
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  const json& status = out["status"];
  const std::size_t resumed = out["resumed_points"].get<std::size_t>();
  const std::string from_checkpoint =
      resumed > 0 ? " (" + std::to_string(resumed) + " of them from the checkpoint)" : std::string();
  const auto count = [](std::size_t n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  std::printf("orbmaint catalogue: %s x %s = %s%s in %.2f s -> %s\n", count(spec.n_config(), "configuration").c_str(),
              count(spec.n_band(), "band").c_str(), count(out["points"].get<std::size_t>(), "point").c_str(),
              from_checkpoint.c_str(), out["seconds"].get<double>(), opt.out.c_str());
  // With horizons, the counts and err_est are those of the whole run (to `orbits`); the file holds
  // every horizon's.
  char over[96] = "";
  if (spec.layout().horizons > 0)
    std::snprintf(over, sizeof over, " over the whole run (%g orbits)", spec.base.orbits);
  std::printf("  status%s: %ld ok, %ld ill_conditioned, %ld budget_exhausted, %ld decayed", over, status["ok"].get<long>(),
              status["ill_conditioned"].get<long>(), status["budget_exhausted"].get<long>(),
              status["decayed"].get<long>());
  // Only where it occurs, so the summary of a catalogue without it reads as before.
  if (status.contains("propellant_exhausted") && status["propellant_exhausted"].get<long>() > 0)
    std::printf(", %ld propellant_exhausted", status["propellant_exhausted"].get<long>());
  std::printf("\n");
  if (spec.error_estimate && out["max_err_est_ok"].is_null())
    std::printf("  largest err_est among ok points: none (no point is ok)\n");
  else if (spec.error_estimate)
    std::printf("  largest err_est among ok points%s: %.2e (relative ACTBAND)\n", over, out["max_err_est_ok"].get<double>());
  return 0;
}

}  // namespace orbmaint::cli
