// apps/cmd_geo.cpp: orbmaint geo, the GEO two-burn station-acquisition map.

#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "orbmaint/io/config.hpp"
#include "orbmaint/io/geo/geo_run.hpp"

namespace orbmaint::cli {

int run_geo(const std::string& config, const std::string& out, int threads, bool force, bool as_json) {
  using namespace orbmaint;
  const geo::GeoStudySpec spec = geo::read_geo_spec(io::read_json_file(config), "config");
  const json summary = geo::run_geo(spec, {out, {config}, threads, force});
  if (as_json) {
    std::cout << summary.dump(2) << "\n";
    return 0;
  }
  std::printf("orbmaint geo: %zu first-burn times x %zu separations x %zu splits = %zu cases in %.3f s -> %s\n",
              spec.start_s.size(), spec.separation_h.size(), spec.ratio.size(), summary["points"].get<std::size_t>(),
              summary["seconds"].get<double>(), out.c_str());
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
