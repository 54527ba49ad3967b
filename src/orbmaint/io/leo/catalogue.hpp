// orbmaint/io/leo/catalogue.hpp: the LEO band-map catalogue of Gardner (1994) sections IV-V.
//
// A catalogue is ACTBAND (and fuel, switch counts, a trust figure) for every spacecraft
// configuration of a grid (T/D x B_bar x p_bar) and every control setting of a list of ordered
// bands, each band b giving dr = (b/2)/r_b and E_th = -1/(2(1+dr)). It is computed on the sweep
// engine (sweep.hpp) and stored in HDF5 with dimensions `config` and `band`. A mission catalogue
// (a `horizons` list in the run file) adds a third dimension, `horizon`: the same trajectory seen
// over [0, h] for each horizon h, so one run per point to the last horizon gives every horizon.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "orbmaint/leo/problem.hpp"

namespace orbmaint::leo {

// Table 1 in full precision (docs/model.md section 4): B_bar = 2.403901513e4 * B/150 with B in kg/m^2,
// p_bar = 0.7902309754 * 1000/Isp with Isp in s.
inline constexpr double kBbarPerB = 2.403901513e4 / 150.0;
inline constexpr double kPbarTimesIsp = 0.7902309754 * 1000.0;

// Per-point status, stored as int32 with CF flag attributes.
enum PointStatus : std::int32_t {
  kOk = 0,
  kIllConditioned = 1,
  kBudgetExhausted = 2,
  kDecayed = 3,
  kPropellantExhausted = 4
};
inline const char* const kPointStatusNames = "ok ill_conditioned budget_exhausted decayed";
// The flag meanings of a file that can hold propellant_exhausted (a mission catalogue, or any
// catalogue with such a point; the others keep the four names, as they always had).
inline const char* const kMissionStatusNames = "ok ill_conditioned budget_exhausted decayed propellant_exhausted";

// The values stored per (config, band) point, in this order.
inline constexpr std::size_t kPointFields = 10;
using PointRecord = std::array<double, kPointFields>;
enum PointField : std::size_t {
  kActband,
  kRmin,
  kRmax,
  kFuel,
  kFktFuel,
  kBurns,
  kSlides,
  kThrustTime,
  kErrEst,
  kStatus
};
inline const char* const kPointFieldNames[kPointFields] = {"actband", "r_min",  "r_max",       "fuel",    "fkt_fuel",
                                                           "burns",   "slides", "thrust_time", "err_est", "status"};

inline PointStatus status_of(const PointRecord& q) { return static_cast<PointStatus>(static_cast<int>(q[kStatus])); }

// Values of a mission catalogue stored once per point (NaN where there is nothing to report):
// the last growth of the band, the settled band and the fuel per orbit once settled (settle
// detection asked for), and when the propellant ran out.
inline constexpr std::size_t kMissionFields = 4;
enum MissionField : std::size_t { kSettleOrbit, kSettledActband, kFuelPerOrbit, kExhaustedOrbit };
inline const char* const kMissionFieldNames[kMissionFields] = {"settle_orbit", "settled_actband", "fuel_per_orbit",
                                                               "exhausted_orbit"};

// The checkpoint record of one point: the PointRecord of the whole run, then one PointRecord per
// horizon (the run over [0, h]; thrust_time there is the whole run's), then the mission values
// when they are asked for. Without horizons and mission values it is exactly one PointRecord.
struct RecordLayout {
  std::size_t horizons = 0;
  bool mission = false;
  std::size_t width() const { return kPointFields * (1 + horizons) + (mission ? kMissionFields : 0); }
  std::size_t horizon_offset(std::size_t h) const { return kPointFields * (1 + h); }
  std::size_t mission_offset() const { return kPointFields * (1 + horizons); }
};
using PointValues = std::vector<double>;  // RecordLayout::width() doubles
// The most (configuration, band) points one catalogue may hold (each costs up to three trajectories).
inline constexpr double kMaxCataloguePoints = 1e6;
// With horizons, the most points x (1 + horizons) (each a record of kPointFields doubles in memory).
inline constexpr double kMaxCatalogueRecords = 2e6;

struct CatalogueSpec {
  // Configurations, flattened T/D-major, then B, then Isp (p_bar); label = three 1-based indices.
  std::vector<double> td, bbar, pbar;
  std::vector<std::string> label;
  std::size_t n_td = 0, n_b = 0, n_p = 0;
  // Control settings along the band axis.
  std::vector<double> band_km, dr, eth;
  double rb_km = 6638.137;
  Problem base;                // alpha, beta_bar, r0, m0, orbits (td/bbar/pbar/dr/eth are set per point)
  Options options;             // law, integrator, tolerance, budgets
  bool error_estimate = true;  // err_est from a second run: 100x tighter tol (taylor, dopri5, cvode)
                               // or 4x the fixed steps (rk4, legacy)
  bool conditioning = true;    // ill_conditioned test: start radius perturbed by 1e-12
  // The perturbed run only where the run's decision margin is small (decision_margin.hpp) or the
  // run is long; false runs it at every point (the tests compare the two; not a run-file key).
  bool screen_conditioning = true;
  nlohmann::json resolved;  // the fully resolved run file (stored as config_json)
  // Mission settings live in base (dry_mass) and options (horizons, settle_window, until_settled).

  std::size_t n_config() const { return td.size(); }
  std::size_t n_band() const { return band_km.size(); }
  const std::vector<double>& horizons() const { return options.horizons; }
  // The per-point mission values are stored when settling or a dry mass is asked for.
  bool mission_values() const { return options.settle_window > 0.0 || options.until_settled || base.dry_mass > 0.0; }
  RecordLayout layout() const { return {options.horizons.size(), mission_values()}; }
  Problem problem(std::size_t config, std::size_t band) const;
};

// Parses and checks a catalogue run file; errors are InvalidInput naming "<where>.<key>".
CatalogueSpec read_catalogue_spec(const nlohmann::json& j, const std::string& where);

// One point, with its trust figure and status. Pure: depends only on (spec, config, band).
// compute_values gives the whole record (RecordLayout); compute_point its first PointRecord.
PointValues compute_values(const CatalogueSpec& spec, std::size_t config, std::size_t band);
PointRecord compute_point(const CatalogueSpec& spec, std::size_t config, std::size_t band);

struct BuildOptions {
  std::string out;
  std::vector<std::string> inputs;  // files the run reads: never to be written over
  int threads = 0;                  // 0: all cores
  bool resume = false, force = false, quiet = false;
  std::size_t batch = 1000;  // points per checkpoint: each costs an fsync and a barrier (~15 ms)
};

// Computes the whole catalogue and writes it to opt.out (output_file.hpp: checked and locked
// first, appearing only when complete). Progress goes to OUT.checkpoint after every batch; with
// `resume` its valid records are used and only the rest computed. SIGINT/SIGTERM stop it after the
// batch in flight with sweep::Interrupted, the checkpoint kept. Returns the points.
std::vector<PointRecord> build_catalogue(const CatalogueSpec& spec, const BuildOptions& opt);

// The HDF5 file of a finished catalogue (records indexed config * n_band + band), as bytes.
std::string encode_catalogue(const CatalogueSpec& spec, const std::vector<PointValues>& results);

// Whether a record read back (from a checkpoint) can be a computed point: status one of the five,
// counts whole and non-negative, radii, fuel and times finite. Anything else is recomputed.
bool plausible_point(const PointRecord& q);
bool plausible_values(const RecordLayout& layout, const PointValues& v);

// A catalogue read back into memory, at one of its horizons: `points` hold the run over [0, h]
// (a catalogue without horizons has one, its `orbits`), and `spec` is the run file's narrowed to
// that run (orbits = h, no horizons or settle detection; the dry mass kept), so a setting
// simulated with it answers for the same horizon.
struct Catalogue {
  CatalogueSpec spec;
  std::vector<double> horizons;                             // the file's horizons (empty without them)
  std::vector<PointRecord> points;                          // config * n_band + band, at the selected horizon
  std::size_t horizon = 0;                                  // index into spec.horizons() (0 without horizons)
  std::vector<std::array<double, kMissionFields>> mission;  // per point, when the file holds them
  // The run file's run before the narrowing above (its orbits, horizons and settle detection), so a
  // setting re-simulated with them gives every horizon and the settle values of the catalogue.
  double mission_run_orbits = 0;
  Options mission_options;
  // horizon_orbits: the horizon to read, in orbits (0: the first; a catalogue without horizons
  // has only its `orbits`). Another value is InvalidInput("horizon", ...).
  static Catalogue load(const std::string& path, double horizon_orbits = 0.0);
  const PointRecord& at(std::size_t config, std::size_t band) const { return points[config * spec.n_band() + band]; }
};

}  // namespace orbmaint::leo
