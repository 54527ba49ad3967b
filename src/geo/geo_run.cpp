// src/geo/geo_run.cpp: the GEO study run, written and summarised (see geo_run.hpp).

#include "orbmaint/io/geo/geo_run.hpp"

#include "orbmaint/io/output_file.hpp"
#include "orbmaint/io/sweep.hpp"

namespace orbmaint::geo {

nlohmann::json run_geo(const GeoStudySpec& spec, const GeoRunRequest& r, const SweepRunner& around_sweep) {
  io::OutputFiles outputs({{"out", r.out}}, r.inputs);
  outputs.refuse_existing(r.force);
  GeoResults res;
  double dt = 0;
  const auto sweep = [&] {
    const double t0 = sweep::wall_seconds();
    res = run_geo_study(spec, r.threads);
    dt = sweep::wall_seconds() - t0;
  };
  // A study keeps no checkpoint, so a signal stops it within a point (run_geo_study skips the rest)
  // or before its file is committed, and the unwinding removes the outputs; the caller hears of it
  // (sweep::Interrupted) and hands the signal on, so that Python's Ctrl-C raises KeyboardInterrupt
  // at once, not after the study. One that comes once the file is committed is handed on as if it
  // had come after the call.
  sweep::StopOnSignal stop;
  const auto stop_if_told = [&] {
    if (const int sig = sweep::StopOnSignal::received())
      throw sweep::Interrupted(sig, "the study stopped and nothing was written (a study has no checkpoint)");
  };
  if (around_sweep) around_sweep(sweep);
  else sweep();
  stop_if_told();
  const GeoSelection sel = select(spec, res);
  const std::size_t p = nominal_separation(spec);
  const GeoHistory best = history(spec, 0, spec.separation_h[p], sel.best_ratio[p]);
  const GeoHistory target =
      spec.has_target ? history(spec, 0, spec.separation_h[p], sel.target_ratio[p]) : GeoHistory{};
  outputs.write(0, encode_geo_h5(spec, res, sel, best, target));
  stop_if_told();
  outputs.commit();
  if (const int late = stop.finish()) ::raise(late);
  nlohmann::json summary = geo_summary(spec, res, sel);
  summary["seconds"] = dt;
  summary["out"] = r.out;
  return summary;
}

}  // namespace orbmaint::geo
