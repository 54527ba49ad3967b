// src/leo/catalogue.cpp: see catalogue.hpp.
#include "orbmaint/io/leo/catalogue.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "json_values.hpp"
#include "orbmaint/io/leo/cvode_sliding.hpp"
#include "taylor_lanes.hpp"

namespace orbmaint::leo {

using nlohmann::json;

namespace {

using io::json_number;
using io::key_path;

std::vector<double> values(const json& v, const std::string& where) { return io::json_values(v, where); }

// Exactly one of two keys of an object.
std::string one_of(const json& obj, const char* a, const char* b, const std::string& where) {
  if (obj.contains(a) == obj.contains(b))
    throw InvalidInput(key_path(where, a), std::string("give exactly one of ") + a + " and " + b);
  return obj.contains(a) ? a : b;
}

std::string label_of(std::size_t i, std::size_t j, std::size_t k, bool digits) {
  if (digits) return std::to_string(i + 1) + std::to_string(j + 1) + std::to_string(k + 1);
  return std::to_string(i + 1) + "." + std::to_string(j + 1) + "." + std::to_string(k + 1);
}

// The mission keys: horizons (orbits, increasing, in (0, orbits]; `orbits` defaults to the last),
// settle_window (orbits, in [0, orbits]), until_settled (true/false), dry_mass (m_b, in [0, m0)).
void read_mission_settings(const json& j, const std::string& where, CatalogueSpec& s) {
  const bool any =
      j.contains("horizons") || j.contains("settle_window") || j.contains("until_settled") || j.contains("dry_mass");
  if (any && s.options.law != Law::sliding)
    throw InvalidInput(key_path(where, "law"), "must be sliding for horizons, settle_window, until_settled or dry_mass");
  if (j.contains("horizons")) {
    const json& h = j["horizons"];
    const std::string at = key_path(where, "horizons");
    if (!h.is_array() || h.empty() || h.size() > 1000)
      throw InvalidInput(at, "must be a list of 1 to 1000 increasing numbers of orbits");
    for (std::size_t i = 0; i < h.size(); ++i) {
      const double v = json_number(h[i], at + "[" + std::to_string(i) + "]");
      if (!(std::isfinite(v) && v > 0.0 && (i == 0 || v > s.options.horizons.back())))
        throw InvalidInput(at + "[" + std::to_string(i) + "]",
                           "must be a number of orbits > 0 and above the one before");
      s.options.horizons.push_back(v);
    }
    if (!j.contains("orbits")) s.base.orbits = s.options.horizons.back();
    if (!(s.options.horizons.back() <= s.base.orbits))
      throw InvalidInput(at, "must not go beyond orbits (" + number_text(s.base.orbits) + ")");
  }
  if (j.contains("settle_window")) {
    const double w = json_number(j["settle_window"], key_path(where, "settle_window"));
    if (!(std::isfinite(w) && w >= 0.0 && w <= s.base.orbits))
      throw InvalidInput(key_path(where, "settle_window"),
                         "must be a number of orbits in [0, orbits] (0 = no settle detection)");
    s.options.settle_window = w;
  }
  if (j.contains("until_settled"))
    s.options.until_settled = io::json_boolean(j["until_settled"], key_path(where, "until_settled"));
  if (j.contains("dry_mass")) {
    const double d = json_number(j["dry_mass"], key_path(where, "dry_mass"));
    if (!(std::isfinite(d) && d >= 0.0 && d < s.base.m0))
      throw InvalidInput(key_path(where, "dry_mass"), "must be a finite mass with 0 <= dry_mass < m0 (0 = no dry mass)");
    s.base.dry_mass = d;
  }
}

PointStatus point_status(Status s) {
  switch (s) {
    case Status::budget_exhausted: return kBudgetExhausted;
    case Status::decayed: return kDecayed;
    case Status::propellant_exhausted: return kPropellantExhausted;
    case Status::ok: break;
  }
  return kOk;
}

double relative(double a, double b) { return std::fabs(a - b) / std::fmax(std::fabs(b), 1e-300); }

// The conditioning screen (validated in BENCHMARKS.md section 7 on the thesis and mission grids):
// a run whose decision margin (decision_margin.hpp) is at least kScreenMargin over [0, h] keeps its
// decisions under a 1e-12 change of its start, for h up to kScreenMaxOrbits. Beyond that the
// perturbation grows enough to flip decisions taken by margins of 1e-5 (the mission grid at 500
// orbits) to 1e-4 (1000 and 2000 orbits), so a longer run always gets the perturbed run.
constexpr double kScreenMargin = 1e-6;
constexpr double kScreenMaxOrbits = 200.0;

}  // namespace

Problem CatalogueSpec::problem(std::size_t config, std::size_t band) const {
  Problem p = base;
  p.sc.td = td[config];
  p.sc.bbar = bbar[config];
  p.sc.pbar = pbar[config];
  p.dr = dr[band];
  p.eth = eth[band];
  return p;
}

CatalogueSpec read_catalogue_spec(const json& j, const std::string& where, RunFileSource source) {
  std::set<std::string> allowed = {
      "name",     "description",   "grid",          "bands",   "rb_km", "trust", "bbar_per_b_kg_m2", "pbar_times_isp_s",
      "horizons", "settle_window", "until_settled", "dry_mass"};
  for (const auto* group : {&io::kRunSettingNumbers, &io::kRunSettingIntegers, &io::kRunSettingChoices})
    allowed.insert(group->begin(), group->end());
  io::check_keys(j, where, allowed);
  CatalogueSpec s;
  json& r = s.resolved;
  r = json::object();
  for (const char* k : {"name", "description"})
    if (j.contains(k)) r[k] = io::json_string(j[k], key_path(where, k));
  io::read_run_settings(j, where, s.base, s.options);
  read_mission_settings(j, where, s);
  if (source == RunFileSource::user) io::refuse_unused_by_legacy_law(j, where, s.options);
  if (j.contains("rb_km")) s.rb_km = io::json_positive(j["rb_km"], key_path(where, "rb_km"));
  double bbar_per_b = kBbarPerB, pbar_isp = kPbarTimesIsp;
  if (j.contains("bbar_per_b_kg_m2"))
    bbar_per_b = io::json_positive(j["bbar_per_b_kg_m2"], key_path(where, "bbar_per_b_kg_m2"));
  if (j.contains("pbar_times_isp_s")) pbar_isp = io::json_positive(j["pbar_times_isp_s"], key_path(where, "pbar_times_isp_s"));
  // The resolved file lists every setting, in the order and form the catalogue has always stored.
  r["rb_km"] = s.rb_km;
  r["alpha_deg"] = s.base.sc.alpha_deg;
  r["beta_bar"] = s.base.sc.beta_bar;
  r["r0"] = s.base.r0;
  r["m0"] = s.base.m0;
  r["orbits"] = s.base.orbits;
  // (The legacy law has no tolerance, decay floor or integrator choice: its file leaves them out,
  // so that it can be run again as it stands.)
  const bool legacy = s.options.law == Law::legacy;
  if (!legacy) r["tol"] = s.options.tol;
  r["steps_per_orbit"] = s.options.steps_per_orbit;
  if (!legacy) r["decay_floor"] = s.options.decay_floor;
  r["bbar_per_b_kg_m2"] = bbar_per_b;
  r["pbar_times_isp_s"] = pbar_isp;
  r["max_steps"] = s.options.max_steps;
  r["max_events"] = s.options.max_events;
  r["law"] = to_string(s.options.law);
  if (!legacy) r["integrator"] = to_string(s.options.integrator);
  // Mission keys only when given, so a catalogue without them keeps its run_config (and file) as before.
  if (!s.options.horizons.empty()) r["horizons"] = s.options.horizons;
  if (j.contains("settle_window")) r["settle_window"] = s.options.settle_window;
  if (j.contains("until_settled")) r["until_settled"] = s.options.until_settled;
  if (j.contains("dry_mass")) r["dry_mass"] = s.base.dry_mass;
  if (j.contains("trust")) {
    const json& t = j["trust"];
    io::check_keys(t, key_path(where, "trust"), {"error_estimate", "conditioning"});
    if (t.contains("error_estimate"))
      s.error_estimate = io::json_boolean(t["error_estimate"], where + ".trust.error_estimate");
    if (t.contains("conditioning")) s.conditioning = io::json_boolean(t["conditioning"], where + ".trust.conditioning");
  }
  r["trust"] = {{"error_estimate", s.error_estimate}, {"conditioning", s.conditioning}};

  // The configuration grid.
  if (!j.contains("grid")) throw InvalidInput(key_path(where, "grid"), "is required: {td, bbar|b_kg_m2, pbar|isp_s}");
  const json& g = j["grid"];
  io::check_keys(g, key_path(where, "grid"), {"td", "bbar", "b_kg_m2", "pbar", "isp_s"});
  if (!g.contains("td")) throw InvalidInput(where + ".grid.td", "is required");
  const std::vector<double> td = values(g["td"], where + ".grid.td");
  const std::string bkey = one_of(g, "bbar", "b_kg_m2", key_path(where, "grid"));
  const std::string pkey = one_of(g, "pbar", "isp_s", key_path(where, "grid"));
  std::vector<double> bb = values(g[bkey], where + ".grid." + bkey);
  std::vector<double> pb = values(g[pkey], where + ".grid." + pkey);
  // A value given twice would make two points of one (and a map with a vertical step): refused.
  io::require_distinct(td, where + ".grid.td");
  io::require_distinct(bb, where + ".grid." + bkey);
  io::require_distinct(pb, where + ".grid." + pkey);
  for (std::size_t i = 0; i < td.size(); ++i)
    require(td[i] >= 0.0, (where + ".grid.td[" + std::to_string(i) + "]").c_str(), "must be >= 0");
  for (std::size_t i = 0; i < bb.size(); ++i) {
    require(bb[i] > 0.0, (where + ".grid." + bkey + "[" + std::to_string(i) + "]").c_str(), "must be > 0");
    if (bkey == "b_kg_m2") bb[i] *= bbar_per_b;
  }
  for (std::size_t i = 0; i < pb.size(); ++i) {
    require(pb[i] > 0.0, (where + ".grid." + pkey + "[" + std::to_string(i) + "]").c_str(), "must be > 0");
    if (pkey == "isp_s") pb[i] = pbar_isp / pb[i];
  }

  // The band axis.
  if (!j.contains("bands")) throw InvalidInput(key_path(where, "bands"), "is required: {band_km} or {dr}");
  const json& bd = j["bands"];
  io::check_keys(bd, key_path(where, "bands"), {"band_km", "dr"});
  const std::string key = one_of(bd, "band_km", "dr", key_path(where, "bands"));
  const std::vector<double> v = values(bd[key], where + ".bands." + key);
  io::require_distinct(v, where + ".bands." + key);

  // Each axis is bounded by json_values; their products are bounded here, before anything is built.
  const double configs =
      static_cast<double>(td.size()) * static_cast<double>(bb.size()) * static_cast<double>(pb.size());
  const double points = configs * static_cast<double>(v.size());
  const std::string shape = std::to_string(td.size()) + " x " + std::to_string(bb.size()) + " x " +
                            std::to_string(pb.size()) + " configurations";
  if (configs > kMaxCatalogueConfigs)
    throw InvalidInput(key_path(where, "grid"), "gives " + shape + ": at most 1e6 configurations in one catalogue");
  if (points > kMaxCataloguePoints)
    throw InvalidInput(key_path(where, "grid"), "gives " + shape + " x " + std::to_string(v.size()) +
                                            " bands: at most 1e9 points in one catalogue");
  // Each horizon adds a record of every point to the checkpoint.
  const double horizons = static_cast<double>(s.options.horizons.size());
  if (horizons > 0.0 && points * (1.0 + horizons) > kMaxCatalogueRecords)
    throw InvalidInput(key_path(where, "horizons"), "gives " + number_text(points) + " points x " + number_text(horizons) +
                                                " horizons: at most 1e10 points x (1 + horizons) in one catalogue");

  s.n_td = td.size();
  s.n_b = bb.size();
  s.n_p = pb.size();
  const bool digits = s.n_td <= 9 && s.n_b <= 9 && s.n_p <= 9;
  for (std::size_t a = 0; a < s.n_td; ++a)
    for (std::size_t b = 0; b < s.n_b; ++b)
      for (std::size_t c = 0; c < s.n_p; ++c) {
        s.td.push_back(td[a]);
        s.bbar.push_back(bb[b]);
        s.pbar.push_back(pb[c]);
        s.label.push_back(label_of(a, b, c, digits));
      }
  // Resolved to nondimensional lists (B and Isp converted with the factors above), so the stored
  // run_config reads back to the very same doubles.
  r["grid"] = {{"td", td}, {"bbar", bb}, {"pbar", pb}};

  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string at = where + ".bands." + key + "[" + std::to_string(i) + "]";
    require(v[i] >= 0.0, at.c_str(), "must be >= 0");
    const double dr = key == "dr" ? v[i] : (v[i] / 2.0) / s.rb_km;
    s.dr.push_back(dr);
    s.eth.push_back(eth_for_dr(dr));
    s.band_km.push_back(2.0 * dr * s.rb_km);
    if (key == "band_km") s.band_km.back() = v[i];
  }
  r["bands"] = {{key, v}};

  // Every point must be a valid run: check each band, then each configuration, once. A fault of a
  // band's control values (dr, eth, and the decay floor, which must lie below r0 - dr) is named by
  // the band's entry in the run file.
  const auto band_fault = [](const InvalidInput& e) {
    return e.param() == "dr" || e.param() == "eth" || e.param() == "decay_floor";
  };
  {
    // The run-wide settings first, with a band that asks nothing of them (dr = 0): a fault there,
    // such as decay_floor 0 or r0 below the floor, is the run file's key, not a band's.
    Problem p = s.problem(0, 0);
    p.dr = 0.0;
    p.eth = eth_for_dr(0.0);
    try {
      validate(p, s.options);
    } catch (const InvalidInput& e) {
      if (band_fault(e)) throw InvalidInput(key_path(where, e.param()), std::string(e.what()).substr(e.param().size() + 2));
    }
  }
  for (std::size_t b = 0; b < s.n_band(); ++b) {
    try {
      validate(s.problem(0, b), s.options);
    } catch (const InvalidInput& e) {
      if (!band_fault(e)) break;  // not the band's: the configurations' loop names it
      throw InvalidInput(where + ".bands." + key + "[" + std::to_string(b) + "]", e.what());
    }
  }
  for (std::size_t c = 0; c < s.n_config(); ++c) {
    try {
      validate(s.problem(c, 0), s.options);
    } catch (const InvalidInput& e) {
      // Name the configuration only where the fault is its own (a run-wide key fails at the first).
      const bool own = e.param() == "td" || e.param() == "bbar" || e.param() == "pbar";
      throw InvalidInput(key_path(where, e.param()), std::string(e.what()).substr(e.param().size() + 2) +
                                                      (own ? " (configuration " + s.label[c] + ")" : ""));
    }
  }
  return s;
}

namespace {

// A point's record from its run, the trust figures not yet in (err_est NaN).
PointValues record_of(const RecordLayout& layout, const Result& r) {
  const std::size_t nh = layout.horizons;
  PointValues v(layout.width(), 0.0);
  // Block 0: the whole run, as a catalogue without horizons has always stored it.
  double* q = v.data();
  q[kActband] = r.actband;
  q[kRmin] = r.r_min;
  q[kRmax] = r.r_max;
  q[kFuel] = r.fuel;
  q[kFktFuel] = r.fkt_fuel;
  q[kBurns] = static_cast<double>(r.burns);
  q[kSlides] = static_cast<double>(r.slides);
  q[kThrustTime] = r.thrust_time;
  q[kErrEst] = std::nan("");
  q[kStatus] = point_status(r.status);
  // Blocks 1..nh: the same run over [0, h]. The forced-Keplerian fuel grows linearly in time.
  for (std::size_t h = 0; h < nh; ++h) {
    const HorizonResult& hr = r.horizons[h];
    double* b = v.data() + layout.horizon_offset(h);
    b[kActband] = hr.actband;
    b[kRmin] = hr.r_min;
    b[kRmax] = hr.r_max;
    b[kFuel] = hr.fuel;
    b[kFktFuel] = r.t_end > 0.0 ? r.fkt_fuel * std::fmin(kTwoPi * hr.orbits, r.t_end) / r.t_end : 0.0;
    b[kBurns] = static_cast<double>(hr.burns);
    b[kSlides] = static_cast<double>(hr.slides);
    b[kThrustTime] = r.thrust_time;
    b[kErrEst] = std::nan("");
    b[kStatus] = point_status(hr.status);
  }
  if (layout.mission) {
    double* m = v.data() + layout.mission_offset();
    m[kSettleOrbit] = r.settle_orbit;
    m[kSettledActband] = r.settled_actband;
    m[kFuelPerOrbit] = r.fuel_per_orbit;
    m[kExhaustedOrbit] = r.exhausted_orbit;
  }
  return v;
}

// The run of err_est: the same run with a 100x tighter tolerance, or 4x the fixed steps (RK4 error
// / 256, legacy / 4).
Options tight_options(const Options& o) {
  Options tight = o;
  tight.tol = std::fmax(o.tol / 100.0, 1e-15);
  tight.steps_per_orbit = std::fmin(o.steps_per_orbit * 4.0, 1e7);
  tight.max_steps *= 4;
  return tight;
}

}  // namespace

double error_bound(const Options& o, double actband, double tight_actband) {
  const double d = actband == 0.0 ? std::fabs(tight_actband) : relative(actband, tight_actband);
  if (std::isnan(d)) return d;  // (fmax would hide it)
  const bool adaptive = o.law == Law::sliding && o.integrator != IntegratorKind::rk4;
  return std::fmax(kErrEstSafety * d, adaptive ? kErrEstFloorPerTol * std::fmax(o.tol, kErrEstFloorTolMin) : 0.0);
}

namespace {

// err_est, for the whole run and for every horizon, from the tighter run t.
void add_error_estimate(const Options& o, const RecordLayout& layout, const Result& r, const Result& t,
                        PointValues& v) {
  v[kErrEst] = error_bound(o, r.actband, t.actband);
  for (std::size_t h = 0; h < layout.horizons; ++h)
    v[layout.horizon_offset(h) + kErrEst] = error_bound(o, r.horizons[h].actband, t.horizons[h].actband);
}

// Whether the conditioning test needs the perturbed run: some record is ok, and either the screen
// does not apply or a decision was close.
bool needs_perturbed_run(const CatalogueSpec& spec, const Problem& p, const Result& r, const PointValues& v) {
  const bool any_ok =
      v[kStatus] == static_cast<double>(kOk) ||
      std::any_of(r.horizons.begin(), r.horizons.end(), [](const HorizonResult& h) { return h.status == Status::ok; });
  // Screening: a short run whose decisions were all taken by a wide margin keeps them under a
  // 1e-12 change of its start, so its flag (and every horizon's) is known without the perturbed
  // run. NaN (a loop that does not track the margin) counts as close.
  const auto close = [](double margin) { return !(margin >= kScreenMargin); };
  const bool suspect = !(p.orbits <= kScreenMaxOrbits) || close(r.decision_margin) ||
                       std::any_of(r.horizons.begin(), r.horizons.end(),
                                   [&](const HorizonResult& h) { return close(h.decision_margin); });
  return any_ok && (suspect || !spec.screen_conditioning);
}

// The ill_conditioned flags from the perturbed run c.
void add_conditioning(const RecordLayout& layout, const Result& r, const Result& c, PointValues& v) {
  if (v[kStatus] == static_cast<double>(kOk) && (relative(c.actband, r.actband) > 1e-6 || c.status != r.status))
    v[kStatus] = kIllConditioned;
  for (std::size_t h = 0; h < layout.horizons; ++h) {
    double& st = v[layout.horizon_offset(h) + kStatus];
    if (st == static_cast<double>(kOk) &&
        (relative(c.horizons[h].actband, r.horizons[h].actband) > 1e-6 || c.horizons[h].status != r.horizons[h].status))
      st = kIllConditioned;
  }
}

// The perturbed run of the conditioning test for a point with record v. The flags compare only
// records that are ok, so when the whole run is not (its propellant ran out, say), the perturbed
// run stops at the last horizon that is: a point that runs dry at orbit 300 of 2000 needs it to
// orbit 200, not 2000. (Its records up to there are those of the full-length run but for the
// rounding of its last step, far below the 1e-6 the flag tests.)
RunJob perturbed_run(const Options& o, const RecordLayout& layout, Problem p, const PointValues& v) {
  p.r_perturbation = 1e-12;
  RunJob j{p, o};
  if (o.horizons.empty() || o.until_settled || v[kStatus] == static_cast<double>(kOk)) return j;
  std::size_t keep = 0;  // horizons up to the last ok one
  for (std::size_t h = 0; h < layout.horizons; ++h)
    if (v[layout.horizon_offset(h) + kStatus] == static_cast<double>(kOk)) keep = h + 1;
  if (keep == 0) return j;  // (not asked for: no record is ok)
  j.options.horizons.resize(keep);
  j.problem.orbits = j.options.horizons.back();
  j.options.settle_window = 0.0;  // settling is not compared (and its window may exceed the run)
  return j;
}

}  // namespace

std::vector<PointValues> compute_points(const CatalogueSpec& spec, const std::vector<PointIndex>& points) {
  const std::size_t count = points.size();
  const RecordLayout layout = spec.layout();
  // The runs of every point side by side (taylor_lanes.hpp): first each point's run and its
  // tighter run, then the perturbed runs the first ones ask for.
  std::vector<RunJob> jobs;
  for (std::size_t b = 0; b < count; ++b) {
    const Problem p = spec.problem(points[b].config, points[b].band);
    jobs.push_back({p, spec.options});
    if (spec.error_estimate) jobs.push_back({p, tight_options(spec.options)});
  }
  const std::vector<Result> runs = run_side_by_side(jobs);
  const std::size_t per_point = spec.error_estimate ? 2 : 1;
  std::vector<PointValues> values;
  for (std::size_t b = 0; b < count; ++b) {
    const Result& r = runs[b * per_point];
    values.push_back(record_of(layout, r));
    if (spec.error_estimate) add_error_estimate(spec.options, layout, r, runs[b * per_point + 1], values.back());
  }
  if (!spec.conditioning) return values;
  std::vector<RunJob> again;
  std::vector<std::size_t> of_point;
  for (std::size_t b = 0; b < count; ++b)
    if (needs_perturbed_run(spec, jobs[b * per_point].problem, runs[b * per_point], values[b])) {
      again.push_back(perturbed_run(spec.options, layout, jobs[b * per_point].problem, values[b]));
      of_point.push_back(b);
    }
  const std::vector<Result> checks = run_side_by_side(again);
  for (std::size_t i = 0; i < checks.size(); ++i)
    add_conditioning(layout, runs[of_point[i] * per_point], checks[i], values[of_point[i]]);
  return values;
}

PointValues compute_values(const CatalogueSpec& spec, std::size_t config, std::size_t band) {
  return std::move(compute_points(spec, {{config, band}}).front());
}

PointRecord compute_point(const CatalogueSpec& spec, std::size_t config, std::size_t band) {
  const PointValues v = compute_values(spec, config, band);
  PointRecord rec{};
  std::copy(v.begin(), v.begin() + kPointFields, rec.begin());
  return rec;
}

bool plausible_point(const PointRecord& q) {
  const auto whole = [](double v) { return std::isfinite(v) && v >= 0.0 && v == std::floor(v) && v < 2e9; };
  if (!whole(q[kStatus]) || q[kStatus] > static_cast<double>(kPropellantExhausted) || !whole(q[kBurns]) ||
      !whole(q[kSlides]))
    return false;
  for (PointField f : {kActband, kRmin, kRmax, kFuel, kFktFuel, kThrustTime})
    if (!std::isfinite(q[f])) return false;
  return !std::isinf(q[kErrEst]);  // NaN when no error estimate was asked for
}

bool plausible_values(const RecordLayout& layout, const PointValues& v) {
  if (v.size() != layout.width()) return false;
  for (std::size_t h = 0; h <= layout.horizons; ++h) {
    PointRecord q;
    const std::size_t at = h == 0 ? 0 : layout.horizon_offset(h - 1);
    std::copy(v.begin() + static_cast<long>(at), v.begin() + static_cast<long>(at + kPointFields), q.begin());
    if (!plausible_point(q)) return false;
  }
  if (layout.mission)
    for (std::size_t k = 0; k < kMissionFields; ++k)
      if (std::isinf(v[layout.mission_offset() + k])) return false;  // NaN where there is nothing to report
  return true;
}

}  // namespace orbmaint::leo
