// apps/cmd_geo.cpp: orbmaint geo, the GEO two-burn station-acquisition map.

#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "config.hpp"
#include "geo/study.hpp"
#include "output_file.hpp"
#include "sweep.hpp"

namespace orbmaint::cli {

int run_geo(const std::string& config, const std::string& out, int threads, bool force, bool as_json) {
  using namespace orbmaint;
  const geo::GeoStudySpec spec = geo::read_geo_spec(io::read_json_file(config), "config");
  io::OutputFiles outputs({{"out", out}}, {config});
  outputs.refuse_existing(force);
  const double t0 = sweep::wall_seconds();
  const geo::GeoResults res = geo::run_geo_study(spec, threads);
  const double dt = sweep::wall_seconds() - t0;
  const geo::GeoSelection sel = geo::select(spec, res);
  const std::size_t p = geo::nominal_separation(spec);
  const geo::GeoHistory best = geo::history(spec, 0, spec.separation_h[p], sel.best_ratio[p]);
  const geo::GeoHistory target =
      spec.has_target ? geo::history(spec, 0, spec.separation_h[p], sel.target_ratio[p]) : geo::GeoHistory{};
  outputs.write(0, geo::encode_geo_h5(spec, res, sel, best, target));
  outputs.commit();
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

}  // namespace orbmaint::cli
