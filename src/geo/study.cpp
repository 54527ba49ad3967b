// src/geo/study.cpp: see study.hpp.
#include "orbmaint/io/geo/study.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <regex>
#include <set>

#include "h5file.hpp"
#include "json_values.hpp"
#include "orbmaint/io/sweep.hpp"
#include "orbmaint/leo/problem.hpp"
#include "orbmaint/version.hpp"

namespace orbmaint::geo {

using leo::InvalidInput;
using nlohmann::json;
using io::key_path;

namespace {

double number(const json& v, const std::string& where) { return io::json_number(v, where); }
std::vector<double> range(const json& v, const std::string& where) { return io::json_values(v, where); }

// Limits on what one study may ask for, checked before any work (each names itself in the message).
constexpr double kMaxCases = 1e7;           // start x separation x split cases (5 doubles each, twice)
constexpr std::size_t kMaxConfigBytes = 60000;  // the resolved run file, an HDF5 attribute (at most 64 KiB)
constexpr double kMaxHistorySamples = 1e6;  // samples of one history
constexpr double kMaxRk4Steps = 1e10;       // RK4 steps of the whole sweep
constexpr double kMaxHours = 1e6;           // any duration, hours (114 years)
constexpr double kMinStepS = 1e-3;          // any step, s: far above the spacing of doubles near 1e10 s

std::string count_text(double n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", n);
  return buf;
}

// A date-time read from a run file: its Julian date (for the Earth's rotation), and its seconds
// since 2000-01-01T00:00:00 counted from the calendar fields. The latter is exact to well below a
// microsecond (|s| < 3.2e9), where a Julian date near 2.456e6 resolves only about 40 us: times
// between two date-times (the burns after the epoch, a range's span) are taken from it.
struct DateTime {
  double jd;
  double seconds;
};

// Days from 2000-01-01 to y-mo-d of the Gregorian calendar.
long days_since_2000(int y, int mo, int d) {
  const int yy = mo <= 2 ? y - 1 : y;
  const long era_day = 365L * yy + yy / 4 - yy / 100 + yy / 400 + (153 * (mo + (mo > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  return era_day - 730425L;  // the same count for 2000-01-01
}

// "YYYY-MM-DDTHH:MM:SS(.sss)" -> Julian date (UTC). Years 1901-2099: the Julian-date formula
// (earth_rotation.hpp) holds in that range only. No leap second: UTC is taken as uniform time.
DateTime parse_epoch(const json& v, const std::string& where) {
  const std::string form = "a date-time YYYY-MM-DDTHH:MM:SS";
  if (!v.is_string()) throw InvalidInput(where, "must be " + form + " (a string)");
  const std::string s = v.get<std::string>();
  static const std::regex pattern(R"(([0-9]{4})-([0-9]{2})-([0-9]{2})T([0-9]{2}):([0-9]{2}):([0-9]{2}([.][0-9]+)?))");
  std::smatch m;
  if (!std::regex_match(s, m, pattern)) throw InvalidInput(where, "'" + s + "' is not " + form);
  const int y = std::stoi(m[1]), mo = std::stoi(m[2]), d = std::stoi(m[3]), h = std::stoi(m[4]), mi = std::stoi(m[5]);
  const double sec = std::stod(m[6]);
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  static const int month_days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const auto bad = [&](const std::string& why) {
    throw InvalidInput(where, "'" + s + "' is not a valid date-time: " + why);
  };
  if (y < 1901 || y > 2099) bad("the year must be in 1901..2099");
  if (mo < 1 || mo > 12) bad("the month must be 01..12");
  const int days = month_days[mo - 1] + (mo == 2 && leap ? 1 : 0);
  if (d < 1 || d > days) bad("the day must be 01.." + std::to_string(days) + " in that month");
  if (h > 23) bad("the hour must be 00..23");
  if (mi > 59) bad("the minute must be 00..59");
  if (!(sec < 60.0)) bad("the seconds must be in [0, 60)");
  return {julian_date(y, mo, d, h, mi, sec), 86400.0 * static_cast<double>(days_since_2000(y, mo, d)) +
                                                (3600.0 * h + 60.0 * mi + sec)};
}

// The date-time as the run file writes it, from its seconds since 2000-01-01 (the inverse of
// days_since_2000, after H. Hinnant's civil_from_days), to the microsecond: fractions of a second
// are kept (trailing zeros dropped), so a stored run file reads back to the same times.
std::string iso_of(const DateTime& t) {
  // (An instant within half a microsecond of 2100-01-01 is written as the last microsecond of 2099,
  // the parser's last year, so the label reads back.)
  const long long total_us = std::min(std::llround(t.seconds * 1e6), 3155759999999999LL);
  constexpr long long kDayUs = 86400LL * 1000000LL;
  const long long day = total_us >= 0 ? total_us / kDayUs : -((-total_us + kDayUs - 1) / kDayUs);
  const long long us_of_day = total_us - day * kDayUs;
  const long long z = day + 730425;  // days since 0000-03-01
  const long long era = z / 146097, doe = z - era * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100), mp = (5 * doy + 2) / 153;
  const int d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1), m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  const int y = static_cast<int>(yoe + era * 400 + (m <= 2 ? 1 : 0));
  const long long secs = us_of_day / 1000000, us = us_of_day % 1000000;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02lld:%02lld:%02lld", y, m, d, secs / 3600, (secs / 60) % 60,
                secs % 60);
  std::string out = buf;
  if (us != 0) {
    std::snprintf(buf, sizeof buf, ".%06lld", us);
    std::string frac = buf;
    while (frac.back() == '0') frac.pop_back();
    out += frac;
  }
  return out;
}

// An angle given as <name>_deg or <name>_rad (exactly one), in radians, within [lo_deg, hi_deg]
// (an angle far outside one turn is a unit or typing slip, and loses its digits).
double angle(const json& el, const std::string& name, const std::string& where, double lo_deg, double hi_deg) {
  const bool d = el.contains(name + "_deg"), r = el.contains(name + "_rad");
  if (d == r)
    throw InvalidInput(key_path(where, name + "_deg"), "give exactly one of " + name + "_deg and " + name + "_rad");
  const std::string key = key_path(where, name + (d ? "_deg" : "_rad"));
  const double x = d ? number(el[name + "_deg"], key) * kDeg : number(el[name + "_rad"], key);
  if (!(x >= lo_deg * kDeg && x <= hi_deg * kDeg))
    throw InvalidInput(key, d ? "must be in [" + leo::number_text(lo_deg) + ", " + leo::number_text(hi_deg) + "] degrees"
                              : "must be in [" + leo::number_text(lo_deg * kDeg) + ", " +
                                    leo::number_text(hi_deg * kDeg) + "] radians");
  return x;
}


// time_model, frame and dut1_s (time_model.hpp), checked against the epoch when ERFA is used.
EarthOrientation read_earth_orientation(const json& j, const std::string& where, double jd0, json& resolved) {
  EarthOrientation m;
  const json tm = j.value("time_model", json("document")), fr = j.value("frame", json("tod"));
  if (tm == "document") m.time_model = TimeModel::document;
  else if (tm == "erfa") m.time_model = TimeModel::erfa;
  else throw InvalidInput(key_path(where, "time_model"), "must be document or erfa");
  if (fr == "tod") m.frame = Frame::tod;
  else if (fr == "gcrs") m.frame = Frame::gcrs;
  else throw InvalidInput(key_path(where, "frame"), "must be tod or gcrs");
  resolved["time_model"] = name_of(m.time_model);
  resolved["frame"] = name_of(m.frame);
  if (m.time_model == TimeModel::document) {
    if (m.frame != Frame::tod)
      throw InvalidInput(key_path(where, "frame"), "gcrs needs time_model erfa (the document's chain is true-of-date)");
    if (j.contains("dut1_s"))
      throw InvalidInput(key_path(where, "dut1_s"), "only with time_model erfa (the document's chain takes UT1 = UTC)");
    return m;
  }
  const std::string dw = key_path(where, "dut1_s");
  if (!j.contains("dut1_s"))
    throw InvalidInput(dw, "is required with time_model erfa (UT1 - UTC in seconds, |dut1_s| <= 0.9)");
  const json& d = j["dut1_s"];
  if (!d.is_number() || !std::isfinite(d.get<double>()) || !(std::fabs(d.get<double>()) <= 0.9))
    throw InvalidInput(dw, "must be a finite number of seconds with |dut1_s| <= 0.9 (UT1 - UTC)");
  m.dut1_s = d.get<double>();
  resolved["dut1_s"] = m.dut1_s;
  try {
    time_scales(jd0, m.dut1_s);
  } catch (const std::domain_error& e) {
    throw InvalidInput(key_path(where, "epoch"), std::string("time_model erfa: ") + e.what());
  }
  return m;
}

}  // namespace

GeoStudySpec read_geo_spec(const json& j, const std::string& where) {
  io::check_keys(j, where,
                 {"name", "description", "decoding", "elements", "epoch", "first_burn", "separation_h", "ratio",
                  "propagate_after_h", "target_longitude_deg", "propagator", "rk4_step_s", "dv_reference",
                  "nominal_separation_h", "history_step_s", "time_model", "frame", "dut1_s"});
  GeoStudySpec g;
  json& r = g.resolved;
  for (const char* k : {"name", "description", "decoding"})
    if (j.contains(k)) r[k] = io::json_string(j[k], key_path(where, k));
  // A duration in hours: finite, > 0 (or >= 0), at most kMaxHours.
  auto hours = [](const json& v, const std::string& at, bool zero_ok) {
    const double h = number(v, at);
    if (!(zero_ok ? h >= 0.0 : h > 0.0) || h > kMaxHours)
      throw InvalidInput(at, std::string("must be in ") + (zero_ok ? "[0" : "(0") + ", 1e6] hours");
    return h;
  };

  if (!j.contains("elements")) throw InvalidInput(key_path(where, "elements"), "is required (an object)");
  const json& el = j["elements"];
  const std::string ew = key_path(where, "elements");
  io::check_keys(el, ew,
                 {"a_km", "e", "i_deg", "i_rad", "raan_deg", "raan_rad", "argp_deg", "argp_rad", "nu_deg", "nu_rad"});
  if (!el.contains("a_km")) throw InvalidInput(ew + ".a_km", "is required");
  if (!el.contains("e")) throw InvalidInput(ew + ".e", "is required");
  g.elements.a = number(el["a_km"], ew + ".a_km");
  g.elements.e = number(el["e"], ew + ".e");
  if (!(g.elements.a > 0.0)) throw InvalidInput(ew + ".a_km", "must be > 0");
  if (!(g.elements.e >= 0.0 && g.elements.e < 1.0)) throw InvalidInput(ew + ".e", "must be in [0, 1) (elliptic orbit)");
  // The drift-nulling delta-V, dV = D0 V/3, is the linear theory of a near-geostationary orbit: far
  // from it the burns can leave the ellipse (and D0 V/3 means nothing).
  const double geo_a = geo_radius(g.settings.mu);
  if (std::fabs(g.elements.a / geo_a - 1.0) > 0.1)
    throw InvalidInput(ew + ".a_km", "must be within 10% of the geostationary radius " +
                                         std::to_string(geo_a).substr(0, 8) + " km (near-GEO drift theory)");
  if (g.elements.e > 0.1) throw InvalidInput(ew + ".e", "must be at most 0.1 (near-GEO drift theory)");
  g.elements.i = angle(el, "i", ew, 0.0, 180.0);
  g.elements.raan = angle(el, "raan", ew, -360.0, 360.0);
  g.elements.argp = angle(el, "argp", ew, -360.0, 360.0);
  g.elements.nu = angle(el, "nu", ew, -360.0, 360.0);
  if (g.elements.a * (1.0 - g.elements.e) <= 6378.137)
    throw InvalidInput(ew + ".a_km", "perigee a(1 - e) must be above the Earth's radius (6378.137 km)");
  r["elements"] = {{"a_km", g.elements.a},        {"e", g.elements.e},           {"i_rad", g.elements.i},
                   {"raan_rad", g.elements.raan}, {"argp_rad", g.elements.argp}, {"nu_rad", g.elements.nu}};

  if (!j.contains("epoch")) throw InvalidInput(key_path(where, "epoch"), "is required");
  const DateTime epoch = parse_epoch(j["epoch"], key_path(where, "epoch"));
  g.settings.jd0 = epoch.jd;
  g.epoch_iso = j["epoch"].get<std::string>();
  r["epoch"] = g.epoch_iso;
  g.settings.s0 = elements_to_state(g.elements);
  g.earth = read_earth_orientation(j, where, g.settings.jd0, r);
  if (g.earth.time_model != TimeModel::document)
    g.settings.to_earth_fixed = [m = g.earth](double jd) { return inertial_to_earth_fixed(m, jd); };

  if (!j.contains("first_burn")) throw InvalidInput(key_path(where, "first_burn"), "is required");
  const json& fb = j["first_burn"];
  std::vector<DateTime> starts;
  if (fb.is_string()) {
    starts.push_back(parse_epoch(fb, key_path(where, "first_burn")));
  } else if (fb.is_object()) {
    io::check_keys(fb, key_path(where, "first_burn"), {"start", "stop", "step_h"});
    if (!fb.contains("start")) throw InvalidInput(where + ".first_burn.start", "is required");
    const DateTime a = parse_epoch(fb["start"], where + ".first_burn.start");
    const DateTime b = fb.contains("stop") ? parse_epoch(fb["stop"], where + ".first_burn.stop") : a;
    const double step_h = fb.contains("step_h") ? hours(fb["step_h"], where + ".first_burn.step_h", false) : 1.0;
    const double span_h = (b.seconds - a.seconds) / 3600.0;  // from the calendar fields: whole hours are whole
    std::vector<double> hours_after;
    try {
      hours_after = range({{"start", 0.0}, {"stop", span_h}, {"step", step_h}}, key_path(where, "first_burn"));
    } catch (const InvalidInput& e) {  // the range's step is this object's step_h
      const std::string what = std::string(e.what()).substr(e.param().size() + 2);
      throw InvalidInput(key_path(where, "first_burn") + ".step_h", what);
    }
    for (double hh : hours_after) starts.push_back({a.jd + hh / 24.0, a.seconds + hh * 3600.0});
  } else {
    throw InvalidInput(key_path(where, "first_burn"), "must be a date-time or {start, stop, step_h}");
  }
  for (const DateTime& burn : starts) {
    const double t = burn.seconds - epoch.seconds;
    if (!(t >= 0.0))
      throw InvalidInput(key_path(where, "first_burn"), "is before the epoch: the epoch must not be after the burn");
    g.start_s.push_back(t);
    g.start_iso.push_back(iso_of(burn));
  }
  r["first_burn"] = g.start_iso;

  g.separation_h =
      j.contains("separation_h") ? range(j["separation_h"], key_path(where, "separation_h")) : std::vector<double>{12.0};
  for (double s : g.separation_h)
    if (!(s > 0.0) || s > kMaxHours) throw InvalidInput(key_path(where, "separation_h"), "must be in (0, 1e6] hours");
  g.ratio = j.contains("ratio") ? range(j["ratio"], key_path(where, "ratio"))
                                : range({{"start", 0.0}, {"stop", 1.0}, {"step", 0.01}}, "ratio");
  for (double x : g.ratio)
    if (!(x >= -1e-12 && x <= 1.0 + 1e-12))
      throw InvalidInput(key_path(where, "ratio"), "must lie within 0..1 (share of the delta-V in burn 1)");
  io::require_distinct(g.separation_h, key_path(where, "separation_h"));
  io::require_distinct(g.ratio, key_path(where, "ratio"));
  r["separation_h"] = g.separation_h;
  r["ratio"] = g.ratio;
  g.settings.t_after =
      3600.0 *
      (j.contains("propagate_after_h") ? hours(j["propagate_after_h"], key_path(where, "propagate_after_h"), true) : 24.0);
  r["propagate_after_h"] = g.settings.t_after / 3600.0;
  if (j.contains("target_longitude_deg")) {
    g.has_target = true;
    g.target_lon_deg = number(j["target_longitude_deg"], key_path(where, "target_longitude_deg"));
    if (!(g.target_lon_deg > -180.0 && g.target_lon_deg <= 180.0))
      throw InvalidInput(key_path(where, "target_longitude_deg"), "must be in (-180, 180] degrees east");
    r["target_longitude_deg"] = g.target_lon_deg;
  }
  const std::string prop =
      j.contains("propagator") ? io::json_choice(j["propagator"], key_path(where, "propagator"), {"kepler", "rk4"}) : "kepler";
  g.settings.propagator = prop == "kepler" ? Propagator::kepler : Propagator::rk4;
  r["propagator"] = prop;
  if (j.contains("rk4_step_s")) g.settings.rk4_step = number(j["rk4_step_s"], key_path(where, "rk4_step_s"));
  if (!(g.settings.rk4_step >= kMinStepS && g.settings.rk4_step <= 3600.0))
    throw InvalidInput(key_path(where, "rk4_step_s"), "must be in [0.001, 3600] s");
  r["rk4_step_s"] = g.settings.rk4_step;
  const std::string dvr = j.contains("dv_reference")
                              ? io::json_choice(j["dv_reference"], key_path(where, "dv_reference"), {"v_burn", "v_geo"})
                              : "v_burn";
  g.settings.dv_reference = dvr == "v_burn" ? DvReference::v_burn : DvReference::v_geo;
  r["dv_reference"] = dvr;
  if (j.contains("nominal_separation_h")) {
    // Given, it must be one of the separations; the default (12 h) falls back to the nearest.
    const std::string nw = key_path(where, "nominal_separation_h");
    g.nominal_separation_h = hours(j["nominal_separation_h"], nw, false);
    if (std::fabs(g.separation_h[nominal_separation(g)] - g.nominal_separation_h) > 1e-9) {
      std::string list;
      for (std::size_t p = 0; p < g.separation_h.size() && p < 8; ++p)
        list += (p ? ", " : "") + leo::number_text(g.separation_h[p]);
      throw InvalidInput(nw, "must be one of separation_h (" + list + (g.separation_h.size() > 8 ? ", ..." : "") + ")");
    }
  }
  r["nominal_separation_h"] = g.nominal_separation_h;
  if (j.contains("history_step_s")) g.history_step_s = number(j["history_step_s"], key_path(where, "history_step_s"));
  if (!(g.history_step_s >= kMinStepS)) throw InvalidInput(key_path(where, "history_step_s"), "must be >= 0.001 s");
  r["history_step_s"] = g.history_step_s;

  // What the study will run, bounded before it starts.
  const double ns = static_cast<double>(g.start_s.size()), np = static_cast<double>(g.separation_h.size()),
               nr = static_cast<double>(g.ratio.size());
  // A study too large is named by its largest sweep, the one to shorten: by its values for the
  // cases, by its bytes in the resolved run file for the attribute below.
  const auto largest = [&](double a, double b, double c) {
    return key_path(where, a >= b && a >= c ? "ratio" : (b >= c ? "separation_h" : "first_burn"));
  };
  const std::string longest = largest(nr, np, ns);
  if (ns * np * nr > kMaxCases)
    throw InvalidInput(longest, "the study has " + std::to_string(g.start_s.size()) + " first-burn times x " +
                                             std::to_string(g.separation_h.size()) + " separations x " +
                                             std::to_string(g.ratio.size()) + " splits: at most 1e7 cases");
  const double after_s = g.settings.t_after;
  const double nominal_s = g.separation_h[nominal_separation(g)] * 3600.0;
  const double samples = std::ceil(nominal_s / g.history_step_s) + std::ceil(after_s / g.history_step_s) + 1.0;
  if (samples > kMaxHistorySamples)
    throw InvalidInput(
        key_path(where, "history_step_s"),
        "gives " + count_text(samples) + " history samples over separation + propagate_after_h: at most 1e6");
  if (g.settings.propagator == Propagator::rk4) {
    const double h = g.settings.rk4_step;
    double steps = 0.0;
    for (double t1 : g.start_s) steps += std::ceil(t1 / h) + 1.0;
    for (double sep : g.separation_h) steps += ns * nr * (std::ceil(sep * 3600.0 / h) + std::ceil(after_s / h) + 2.0);
    if (steps > kMaxRk4Steps)
      throw InvalidInput(key_path(where, "rk4_step_s"),
                         "gives " + count_text(steps) + " RK4 steps over the study: at most 1e10");
  }
  // The resolved run file, every sweep value listed, goes into the file as the config_json
  // attribute, which HDF5 keeps in the object header: at most 64 KiB.
  const std::size_t config_bytes = r.dump().size();
  if (config_bytes > kMaxConfigBytes)
    throw InvalidInput(largest(static_cast<double>(r["ratio"].dump().size()),
                               static_cast<double>(r["separation_h"].dump().size()),
                               static_cast<double>(r["first_burn"].dump().size())),
                       "the resolved run file lists " +
                                    std::to_string(g.start_s.size() + g.separation_h.size() + g.ratio.size()) +
                                    " sweep values (" + std::to_string(config_bytes) +
                                    " bytes): at most 60000 bytes fit the file's config_json attribute; use fewer values");
  return g;
}

GeoResults run_geo_study(const GeoStudySpec& g, int threads) {
  const std::size_t ns = g.start_s.size(), np = g.separation_h.size(), nr = g.ratio.size();
  GeoResults res;
  const std::size_t n = ns * np * nr;
  res.ecc.resize(n);
  res.drift.resize(n);
  res.lon.resize(n);
  res.dv1.resize(n);
  res.dv2.resize(n);
  // The state at each first-burn epoch is shared by all its separations and ratios.
  std::vector<StateRV> at_t1(ns);
  std::vector<double> dv(ns);
  for (std::size_t s = 0; s < ns; ++s) {
    at_t1[s] = propagate(g.settings.s0, 0.0, g.start_s[s], g.settings);
    dv[s] = drift_nulling_dv(at_t1[s], g.settings);
    res.dv_total_m_s.push_back(dv[s] * 1e3);
  }
  // ERFA's rotation costs ~100 us: evaluate it once per final epoch (start x separation), not per split.
  TwoBurnSettings cfg = g.settings;
  if (g.earth.time_model != TimeModel::document) {
    auto table = std::make_shared<std::map<double, Eigen::Matrix3d>>();
    for (std::size_t s = 0; s < ns; ++s)
      for (std::size_t p = 0; p < np; ++p) {
        const double jd = cfg.jd0 + (g.start_s[s] + g.separation_h[p] * 3600.0 + cfg.t_after) / 86400.0;
        table->emplace(jd, g.settings.to_earth_fixed(jd));
      }
    cfg.to_earth_fixed = [table, all = g.settings.to_earth_fixed](double jd) {
      const auto it = table->find(jd);
      return it != table->end() ? it->second : all(jd);
    };
  }
  std::vector<std::array<double, 5>> out(n);
  std::vector<char> done(n, 0);
  sweep::run<5>(
      out, done,
      [&](std::size_t i) {
        // Stopped by a signal (run_geo): the rest is skipped, and the study is not used.
        if (sweep::StopOnSignal::received()) return std::array<double, 5>{};
        const std::size_t s = i / (np * nr), p = (i / nr) % np, k = i % nr;
        const TwoBurnOutcome o =
            run_two_burn(at_t1[s], g.start_s[s], g.separation_h[p] * 3600.0, g.ratio[k], dv[s], cfg);
        return std::array<double, 5>{o.ecc, o.drift_deg_day, o.lon_deg, o.dv1_m_s, o.dv2_m_s};
      },
      threads > 0 ? threads : omp_get_max_threads(), std::max<std::size_t>(n, 1),
      [](const std::vector<std::size_t>&) {});
  for (std::size_t i = 0; i < n; ++i) {
    res.ecc[i] = out[i][0];
    res.drift[i] = out[i][1];
    res.lon[i] = out[i][2];
    res.dv1[i] = out[i][3];
    res.dv2[i] = out[i][4];
  }
  return res;
}

GeoSelection select(const GeoStudySpec& g, const GeoResults& res) {
  const std::size_t ns = g.start_s.size(), np = g.separation_h.size(), nr = g.ratio.size();
  GeoSelection sel;
  const double nan = std::nan("");
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t p = 0; p < np; ++p) {
      std::size_t best = 0, tgt = 0;
      double best_dlon = HUGE_VAL;
      for (std::size_t k = 0; k < nr; ++k) {
        const std::size_t i = res.index(s, p, k, g);
        if (res.ecc[i] < res.ecc[res.index(s, p, best, g)]) best = k;
        if (g.has_target) {
          double d = std::fabs(res.lon[i] - g.target_lon_deg);
          d = std::fmin(d, 360.0 - d);
          if (d < best_dlon) {
            best_dlon = d;
            tgt = k;
          }
        }
      }
      const std::size_t ib = res.index(s, p, best, g), it = res.index(s, p, tgt, g);
      sel.best_ratio.push_back(g.ratio[best]);
      sel.best_ecc.push_back(res.ecc[ib]);
      sel.best_drift.push_back(res.drift[ib]);
      sel.target_ratio.push_back(g.has_target ? g.ratio[tgt] : nan);
      sel.target_ecc.push_back(g.has_target ? res.ecc[it] : nan);
      sel.target_lon.push_back(g.has_target ? res.lon[it] : nan);
    }
  return sel;
}

std::size_t nominal_separation(const GeoStudySpec& g) {
  std::size_t nominal = 0;
  for (std::size_t p = 0; p < g.separation_h.size(); ++p)
    if (std::fabs(g.separation_h[p] - g.nominal_separation_h) <
        std::fabs(g.separation_h[nominal] - g.nominal_separation_h))
      nominal = p;
  return nominal;
}

std::string encode_geo_h5(const GeoStudySpec& g, const GeoResults& res, const GeoSelection& sel, const GeoHistory& best,
                          const GeoHistory& target) {
  h5::File f = h5::File::create_in_memory();
  f.add_dimension("start", g.start_s.size());
  f.add_dimension("separation", g.separation_h.size());
  f.add_dimension("split", g.ratio.size());
  std::vector<double> start_h;
  for (double s : g.start_s) start_h.push_back(s / 3600.0);
  f.write("start_h", start_h, {"start"}, "h", "first-burn epoch, hours after the initial epoch");
  f.write("start_utc", g.start_iso, "start", "first-burn epoch, UTC");
  f.write("separation_h", g.separation_h, {"separation"}, "h", "time between the two burns");
  f.write("ratio", g.ratio, {"split"}, "1", "share of the drift-nulling delta-V in the first burn");
  f.write("dv_total", res.dv_total_m_s, {"start"}, "m/s", "single-impulse delta-V that nulls the drift, D0 V/3");
  const std::vector<std::string> d3 = {"start", "separation", "split"};
  const std::string coords3 = "start_h start_utc separation_h ratio";
  struct V {
    const char* name;
    const std::vector<double>* data;
    const char* units;
    const char* long_name;
  };
  for (const V& v : {V{"final_ecc", &res.ecc, "1", "final eccentricity"},
                     V{"final_drift", &res.drift, "degree/day", "final drift rate (eastward positive)"},
                     V{"final_longitude", &res.lon, "degrees_east", "final longitude"},
                     V{"dv1", &res.dv1, "m/s", "first burn"}, V{"dv2", &res.dv2, "m/s", "second burn"}}) {
    f.write(v.name, *v.data, d3, v.units, v.long_name);
    f.set_attribute(v.name, "coordinates", coords3);
  }
  const std::vector<std::string> d2 = {"start", "separation"};
  const std::string coords2 = "start_h start_utc separation_h";
  for (const V& v :
       {V{"best_ratio", &sel.best_ratio, "1", "split with the minimum final eccentricity"},
        V{"best_ecc", &sel.best_ecc, "1", "minimum final eccentricity over the splits"},
        V{"best_drift", &sel.best_drift, "degree/day", "final drift of the minimum-eccentricity split"},
        V{"target_ratio", &sel.target_ratio, "1", "split whose final longitude is closest to the target"},
        V{"target_ecc", &sel.target_ecc, "1", "final eccentricity of the target-longitude split"},
        V{"target_longitude", &sel.target_lon, "degrees_east", "final longitude of the target-longitude split"}}) {
    f.write(v.name, *v.data, d2, v.units, v.long_name);
    f.set_attribute(v.name, "coordinates", coords2);
  }
  // Histories of the selected cases (first start, nominal separation), for the profile figures.
  for (const auto& [tag, h] : {std::pair<const char*, const GeoHistory*>{"best", &best}, {"target", &target}}) {
    if (h->t_h.empty()) continue;
    const std::string dim = std::string("time_") + tag;
    f.add_dimension(dim, h->t_h.size());
    const std::string pre = std::string("history_") + tag + "_";
    f.write(pre + "t_h", h->t_h, {dim}, "h", std::string("hours after the first burn (") + tag + " split)");
    f.write(pre + "longitude", h->lon_deg, {dim}, "degrees_east", "longitude");
    f.write(pre + "drift", h->drift_deg_day, {dim}, "degree/day", "drift rate");
    f.write(pre + "ecc", h->ecc, {dim}, "1", "eccentricity");
    for (const char* v : {"longitude", "drift", "ecc"}) f.set_attribute(pre + v, "coordinates", pre + "t_h");
    // The case the history is of, so the file says it.
    f.set_attribute(pre + "t_h", "case_start_utc", g.start_iso[h->start]);
    f.set_attribute(pre + "t_h", "case_separation_h", h->separation_h);
    f.set_attribute(pre + "t_h", "case_ratio", h->ratio);
  }
  f.set_attribute("/", "epoch_utc", g.epoch_iso);
  f.set_attribute("/", "time_model", name_of(g.earth.time_model));
  f.set_attribute("/", "frame", name_of(g.earth.frame));
  if (g.earth.time_model == TimeModel::erfa) f.set_attribute("/", "dut1_s", g.earth.dut1_s);
  f.set_attribute("/", "propagator", g.settings.propagator == Propagator::kepler ? "kepler" : "rk4");
  f.set_attribute("/", "mu_km3_s2", g.settings.mu);
  f.set_attribute("/", "geo_radius_km", geo_radius(g.settings.mu));
  f.set_attribute("/", "initial_drift_deg_day", drift_deg_per_day(drift_rate(g.elements.a, g.settings.mu)));
  if (g.has_target) f.set_attribute("/", "target_longitude_deg", g.target_lon_deg);
  f.set_attribute("/", "orbmaint_version", kVersion);
  f.set_attribute("/", "config_json", g.resolved.dump());
  return f.image();
}

json geo_summary(const GeoStudySpec& g, const GeoResults& res, const GeoSelection& sel) {
  const std::size_t np = g.separation_h.size();
  const std::size_t nominal = nominal_separation(g);
  json starts = json::array();
  for (std::size_t s = 0; s < g.start_s.size(); ++s) {
    const std::size_t i = s * np + nominal;
    std::size_t pmin = 0;
    double rmin = HUGE_VAL, rmax = -HUGE_VAL;
    const std::vector<double>& e = g.has_target ? sel.target_ecc : sel.best_ecc;
    const std::vector<double>& x = g.has_target ? sel.target_ratio : sel.best_ratio;
    for (std::size_t p = 0; p < np; ++p) {
      if (e[s * np + p] < e[s * np + pmin]) pmin = p;
      rmin = std::fmin(rmin, x[s * np + p]);
      rmax = std::fmax(rmax, x[s * np + p]);
    }
    json js = {
        {"first_burn_utc", g.start_iso[s]},
        {"dv_total_m_s", res.dv_total_m_s[s]},
        {"min_ecc", {{"ratio", sel.best_ratio[i]}, {"ecc", sel.best_ecc[i]}, {"drift_deg_day", sel.best_drift[i]}}},
        {"nominal_separation_h", g.separation_h[nominal]}};
    if (g.has_target)
      js["target"] = {{"ratio", sel.target_ratio[i]}, {"ecc", sel.target_ecc[i]}, {"longitude_deg", sel.target_lon[i]}};
    js["over_separations"] = {{"ecc_min", e[s * np + pmin]},
                              {"separation_h_at_min", g.separation_h[pmin]},
                              {"ratio_min", rmin},
                              {"ratio_max", rmax}};
    starts.push_back(js);
  }
  json summary = {{"epoch_utc", g.epoch_iso},
                  {"time_model", name_of(g.earth.time_model)},
                  {"frame", name_of(g.earth.frame)},
                  {"initial_drift_deg_day", drift_deg_per_day(drift_rate(g.elements.a, g.settings.mu))},
                  {"geo_radius_km", geo_radius(g.settings.mu)},
                  {"points", res.ecc.size()},
                  {"selection", g.has_target ? "target longitude" : "minimum eccentricity"},
                  {"starts", starts},
                  {"inputs", g.resolved}};
  if (g.earth.time_model == TimeModel::erfa) summary["dut1_s"] = g.earth.dut1_s;
  return summary;
}

GeoHistory history(const GeoStudySpec& g, std::size_t start, double separation_h, double ratio) {
  GeoHistory h;
  h.start = start;
  h.separation_h = separation_h;
  h.ratio = ratio;
  const TwoBurnSettings& cfg = g.settings;
  const double t1 = g.start_s.at(start);
  StateRV s = propagate(cfg.s0, 0.0, t1, cfg);
  const double dv = drift_nulling_dv(s, cfg);
  auto sample = [&](double t, const StateRV& x) {
    h.t_h.push_back((t - t1) / 3600.0);
    h.lon_deg.push_back(longitude_at(x.r, t, cfg));
    h.drift_deg_day.push_back(drift_deg_per_day(drift_rate(semi_major_axis(x, cfg.mu), cfg.mu)));
    h.ecc.push_back(eccentricity_vector(x, cfg.mu).norm());
  };
  // Exact Kepler hops of history_step_s between the events, whatever the sweep's propagator.
  TwoBurnSettings kep = cfg;
  kep.propagator = Propagator::kepler;
  auto coast = [&](StateRV x, double ta, double tb) {
    for (double t = ta; t < tb;) {
      const double tn = std::fmin(tb, t + g.history_step_s);
      x = propagate(x, t, tn, kep);
      t = tn;
      sample(t, x);
    }
    return x;
  };
  sample(t1, s);
  s = tangential_burn(s, ratio * dv);
  s = coast(s, t1, t1 + separation_h * 3600.0);
  s = tangential_burn(s, (1.0 - ratio) * dv);
  coast(s, t1 + separation_h * 3600.0, t1 + separation_h * 3600.0 + cfg.t_after);
  return h;
}

}  // namespace orbmaint::geo
