// orbmaint/io/leo/catalogue_run.hpp: one `orbmaint catalogue` run, from its spec to its summary.
//
// The command line prints the summary as text or JSON and the Python module returns it, so both
// count the statuses the same way.
#pragma once

#include <nlohmann/json.hpp>

#include "orbmaint/io/leo/catalogue.hpp"

namespace orbmaint::leo {

// Builds the catalogue (build_catalogue: checked, locked, written when complete) and returns the
// summary `orbmaint catalogue --json` prints: out, configs, bands, points, resumed_points (of them,
// taken from a checkpoint by --resume), seconds (wall time of
// the build), max_err_est_ok (null without error estimates or without an ok point), status (counts
// per status; with horizons, over the whole run).
nlohmann::json run_catalogue(const CatalogueSpec& spec, const BuildOptions& opt);

}  // namespace orbmaint::leo
