// orbmaint/io/geo/study.hpp: the GEO two-burn station-acquisition sweep (Chouw 2013): configuration,
// the ratio x first-burn start x separation map, selections, HDF5 and JSON outputs.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "orbmaint/geo/time_model.hpp"
#include "orbmaint/geo/two_burn.hpp"

namespace orbmaint::geo {

struct GeoStudySpec {
  TwoBurnSettings settings;  // its to_earth_fixed follows `earth`
  EarthOrientation earth;    // time model and inertial frame of the longitudes
  Elements elements;         // as resolved, radians
  std::string epoch_iso;
  std::vector<double> start_s;  // first-burn epochs, s after the epoch
  std::vector<std::string> start_iso;
  std::vector<double> separation_h;  // hours between the burns
  std::vector<double> ratio;         // share of the delta-V in the first burn, 0..1
  bool has_target = false;
  double target_lon_deg = 0.0;
  double nominal_separation_h = 12.0;  // for the summary "@ 12" columns and the histories
  double history_step_s = 600.0;
  nlohmann::json resolved;  // the fully resolved run file
};

// Parses and checks a run file; errors are leo::InvalidInput("<where>.<key>", ...).
GeoStudySpec read_geo_spec(const nlohmann::json& j, const std::string& where);

struct GeoResults {
  // [start][separation][ratio], flattened in that order.
  std::vector<double> ecc, drift, lon, dv1, dv2;
  std::vector<double> dv_total_m_s;  // per start
  std::size_t index(std::size_t s, std::size_t p, std::size_t r, const GeoStudySpec& g) const {
    return (s * g.separation_h.size() + p) * g.ratio.size() + r;
  }
};

// Every point of the sweep on `threads` OpenMP threads (0: all). While a sweep::StopOnSignal has
// recorded a signal, the points not yet begun are skipped (left zero): the caller discards them.
GeoResults run_geo_study(const GeoStudySpec& spec, int threads);

// Selections per (start, separation): the minimum-eccentricity split, and (with a target) the split
// whose final longitude is closest to it, with its eccentricity.
struct GeoSelection {
  std::vector<double> best_ratio, best_ecc, best_drift;      // [start][separation]
  std::vector<double> target_ratio, target_ecc, target_lon;  // [start][separation], NaN without a target
};
GeoSelection select(const GeoStudySpec& spec, const GeoResults& res);

// Time history (hours after the first burn, longitude, drift, eccentricity) of one case, and the
// case: its first-burn start (index), separation and split.
struct GeoHistory {
  std::vector<double> t_h, lon_deg, drift_deg_day, ecc;
  std::size_t start = 0;
  double separation_h = 0, ratio = 0;
};
GeoHistory history(const GeoStudySpec& spec, std::size_t start, double separation_h, double ratio);

// The HDF5 file, as bytes; `best` and `target` are the histories of the first start's selections at
// the nominal separation (target empty without a target longitude).
std::string encode_geo_h5(const GeoStudySpec& spec, const GeoResults& res, const GeoSelection& sel,
                          const GeoHistory& best, const GeoHistory& target);
// Index of the separation closest to the nominal one.
std::size_t nominal_separation(const GeoStudySpec& spec);
nlohmann::json geo_summary(const GeoStudySpec& spec, const GeoResults& res, const GeoSelection& sel);

}  // namespace orbmaint::geo
