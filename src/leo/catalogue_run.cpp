// src/leo/catalogue_run.cpp: a catalogue built and summarised (see catalogue_run.hpp).

#include "orbmaint/io/leo/catalogue_run.hpp"

#include <stdexcept>
#include <vector>

#include "orbmaint/io/sweep.hpp"

namespace orbmaint::leo {

nlohmann::json run_catalogue(const CatalogueSpec& spec, const BuildOptions& opt) {
  using nlohmann::json;
  const double t0 = sweep::wall_seconds();
  const CatalogueSummary sum = build_catalogue(spec, opt);
  const double dt = sweep::wall_seconds() - t0;
  const auto& counts = sum.status_counts;
  json status = {
      {"ok", counts[0]}, {"ill_conditioned", counts[1]}, {"budget_exhausted", counts[2]}, {"decayed", counts[3]}};
  // Where it can occur, so the summary of a catalogue without it reads as before.
  if (counts[4] > 0 || spec.layout().horizons > 0 || spec.layout().mission) status["propellant_exhausted"] = counts[4];
  return {{"out", opt.out},
          {"configs", spec.n_config()},
          {"bands", spec.n_band()},
          {"points", sum.points},
          {"resumed_points", sum.resumed},
          {"seconds", dt},
          // null without error estimates, and where no point is ok (there is no largest then)
          {"max_err_est_ok", spec.error_estimate && counts[0] > 0 ? json(sum.max_err_est_ok) : json(nullptr)},
          {"status", status}};
}

}  // namespace orbmaint::leo
