// apps/commands.hpp: the subcommands of the orbmaint command line, one file each.
//
// Each run_* returns the exit status; bad input is thrown as leo::InvalidInput (status 2 in main).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "orbmaint/io/leo/catalogue.hpp"

namespace orbmaint::cli {

using nlohmann::json;

// simulate: layers legacy file < JSON config < flags, then one trajectory (apps/cmd_simulate.cpp).
int run_simulate(const std::string& config, const std::string& legacy, const json& flags, const std::string& series,
                 const std::string& arcs, bool as_json);

// catalogue (apps/cmd_catalogue.cpp).
int run_catalogue(const std::string& config, const leo::BuildOptions& opt, bool as_json);

// lookup (apps/cmd_lookup.cpp). The band asked for is the actual band (ACTBAND), given as --band
// (in --band-units) or --band-km.
struct LookupRequest {
  std::string catalogue, label, spacecraft, band_units = "nondim";
  double td = 0, bbar = 0, pbar = 0, band = 0, band_km = 0;
  bool has_band = false, has_band_km = false;
  long scan_points = 0;  // off-grid scan resolution (0: leo::kScanPoints)
  double horizon = 0;      // the catalogue's horizon to answer from, orbits (0: its first)
  bool verify = false, refine = false, as_json = false;
  bool settled = false;       // answer from the settled band of a mission catalogue
  double mission_orbits = 0;  // keep settings that hold the band and last this many orbits (0: all)
};

int run_lookup(const LookupRequest& q);

// geo (apps/cmd_geo.cpp).
int run_geo(const std::string& config, const std::string& out, int threads, bool force, bool as_json);

}  // namespace orbmaint::cli
