// orbmaint/io/leo/catalogue.hpp: the LEO band-map catalogue of Gardner (1994) sections IV-V.
//
// A catalogue is ACTBAND (and fuel, switch counts, a trust figure) for every spacecraft
// configuration of a grid (T/D x B_bar x p_bar) and every control setting of a list of ordered
// bands, each band b giving dr = (b/2)/r_b and E_th = -1/(2(1+dr)). It is computed in blocks on
// the block sweep (block_sweep.hpp; one process or MPI ranks) and stored in HDF5
// (catalogue_file.hpp) with dimensions `td`, `bbar`, `pbar` and `band`. A mission catalogue (a `horizons` list in the run file) adds a fifth dimension,
// `horizon`: the same trajectory seen over [0, h] for each horizon h, so one run per point to the
// last horizon gives every horizon.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "orbmaint/io/team.hpp"
#include "orbmaint/leo/problem.hpp"

namespace orbmaint::h5 {
class File;
}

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
// The most configurations of one catalogue (each held in memory: coordinates and label), the most
// (configuration, band) points (each up to three trajectories) and points x (1 + horizons) (each a
// record of kPointFields doubles in the checkpoint on disk).
inline constexpr double kMaxCatalogueConfigs = 1e6;
inline constexpr double kMaxCataloguePoints = 1e9;
inline constexpr double kMaxCatalogueRecords = 1e10;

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
  nlohmann::json resolved;  // the fully resolved run file (stored as run_config)
  // Mission settings live in base (dry_mass) and options (horizons, settle_window, until_settled).

  std::size_t n_config() const { return td.size(); }
  std::size_t n_band() const { return band_km.size(); }
  const std::vector<double>& horizons() const { return options.horizons; }
  // The per-point mission values are stored when settling or a dry mass is asked for.
  bool mission_values() const { return options.settle_window > 0.0 || options.until_settled || base.dry_mass > 0.0; }
  RecordLayout layout() const { return {options.horizons.size(), mission_values()}; }
  Problem problem(std::size_t config, std::size_t band) const;
};

// Parses and checks a catalogue run file; errors are InvalidInput naming "<where>.<key>". A
// catalogue's own stored run file (RunFileSource::stored) lists every setting, so the settings a law
// ignores are not refused there: files of earlier versions list them for the legacy law too.
enum class RunFileSource { user, stored };
CatalogueSpec read_catalogue_spec(const nlohmann::json& j, const std::string& where,
                                  RunFileSource source = RunFileSource::user);

// One point, with its trust figure and status. Pure: depends only on (spec, config, band).
// compute_values gives the whole record (RecordLayout); compute_point its first PointRecord.
PointValues compute_values(const CatalogueSpec& spec, std::size_t config, std::size_t band);
PointRecord compute_point(const CatalogueSpec& spec, std::size_t config, std::size_t band);

// err_est, a bound on the relative ACTBAND error of a run with options o: twice its relative
// difference from the tighter run (100x tighter tolerance, or 4x the fixed steps), and for the
// adaptive integrators at least 1000 tol (1000 x 1e-12 below tol 1e-12), the accuracy the reference
// itself reaches. Validated against a tol 1e-15 reference on every ok point of the thesis and
// mission grids at tol 1e-9 to 1e-12 (BENCHMARKS.md section 7, docs/control-law.md section 5).
inline constexpr double kErrEstSafety = 2.0, kErrEstFloorPerTol = 1000.0, kErrEstFloorTolMin = 1e-12;
double error_bound(const Options& o, double actband, double tight_actband);
// Several points, each exactly as compute_values gives it; their runs are made side by side
// (src/leo/taylor_lanes.hpp), which is faster.
struct PointIndex {
  std::size_t config, band;
};
std::vector<PointValues> compute_points(const CatalogueSpec& spec, const std::vector<PointIndex>& points);

struct BuildOptions {
  std::string out;
  std::vector<std::string> inputs;  // files the run reads: never to be written over
  int threads = 0;                  // 0: all cores
  bool resume = false, force = false, quiet = false;
  std::size_t batch = 1000;     // points per checkpoint at most: each costs an fsync and a barrier (~15 ms)
  sweep::Team* team = nullptr;  // the MPI ranks sharing the run (team.hpp); nullptr: this process alone
};

// What a finished catalogue holds, counted as its points were written (on rank 0).
struct CatalogueSummary {
  std::size_t points = 0;
  std::size_t resumed = 0;              // of them, taken from the checkpoint rather than computed
  std::array<long, 5> status_counts{};  // by PointStatus, of the whole run
  double max_err_est_ok = 0.0;          // the largest err_est of an ok point (0 without error estimates)
};

// Computes the whole catalogue and writes it to opt.out (output_file.hpp: checked and locked
// first, appearing only when complete), block by block (catalogue_file.hpp), so memory holds the
// batches in flight, never the grid. Every batch goes to OUT.checkpoint before the file; with
// `resume` the checkpoint's whole blocks are used and only the rest computed. SIGINT/SIGTERM stop
// it after the batches in flight with sweep::Interrupted, the checkpoint kept. With a team of
// several ranks, rank 0 checks, coordinates and writes, and returns the summary; the other ranks
// compute and end with sweep::QuietExit (status 0: rank 0's status is the job's).
CatalogueSummary build_catalogue(const CatalogueSpec& spec, const BuildOptions& opt);

// Whether a record read back (from a checkpoint) can be a computed point: status one of the five,
// counts whole and non-negative, radii, fuel and times finite. Anything else is recomputed.
bool plausible_point(const PointRecord& q);
bool plausible_values(const RecordLayout& layout, const PointValues& v);

// A catalogue file opened at one of its horizons (catalogue_file.cpp): the run file and every
// coordinate read and checked, and the point values of the configurations read so far (read()),
// so a lookup reads only the configurations it uses. `points` hold the run over [0, h] (a
// catalogue without horizons has one, its `orbits`), and `spec` is the run file's narrowed to
// that run (orbits = h, no horizons or settle detection; the dry mass kept), so a setting
// simulated with it answers for the same horizon.
struct Catalogue {
  CatalogueSpec spec;
  std::string path;
  std::vector<double> horizons;  // the file's horizons (empty without them)
  std::size_t horizon = 0;       // index into spec.horizons() (0 without horizons)
  bool mission_values = false;   // the file holds the per-point mission values
  // ACTBAND is the settled band (settled_actband) and a point that did not settle is not ok
  // (load_lookup_catalogue's settled answer); set before the values are read.
  bool settled = false;
  // The run file's run before the narrowing above (its orbits, horizons and settle detection), so a
  // setting re-simulated with them gives every horizon and the settle values of the catalogue.
  double mission_run_orbits = 0;
  Options mission_options;
  std::vector<std::size_t> configs;                         // the configurations read, in the order read
  std::vector<PointRecord> points;                          // configs.size() x n_band, at the selected horizon
  std::vector<std::array<double, kMissionFields>> mission;  // the same points' mission values, when the file has them

  // horizon_orbits: the horizon to read, in orbits (0: the first; a catalogue without horizons
  // has only its `orbits`). Another value is InvalidInput("horizon", ...). Reads no point values.
  static Catalogue open(const std::string& path, double horizon_orbits = 0.0);
  // open() and read() of every configuration.
  static Catalogue load(const std::string& path, double horizon_orbits = 0.0);
  // A catalogue held in memory only (no file; tests, computed points): every configuration's
  // points, indexed config * n_band + band.
  static Catalogue from_points(CatalogueSpec spec, std::vector<PointRecord> points);
  // Reads the values of these configurations (those not read yet), checking each as it is read:
  // status values that exist and finite values at every ok point.
  void read(const std::vector<std::size_t>& config_indices);
  void read_all();
  bool has(std::size_t config) const { return config < slot_.size() && slot_[config] != kNotRead; }
  // A point of a configuration read (std::out_of_range otherwise).
  const PointRecord& at(std::size_t config, std::size_t band) const {
    return points[slot(config) * spec.n_band() + band];
  }
  const std::array<double, kMissionFields>& mission_at(std::size_t config, std::size_t band) const {
    return mission.at(slot(config) * spec.n_band() + band);
  }

 private:
  static constexpr std::size_t kNotRead = static_cast<std::size_t>(-1);
  std::size_t slot(std::size_t config) const;
  std::vector<std::size_t> slot_;  // configuration -> its index in `configs`, or kNotRead
  // The file as open() opened it, kept for read() (shared by copies; none for from_points).
  std::shared_ptr<const h5::File> file_;
  int max_status_ = kDecayed;  // the highest status the file says it can hold
  std::string status_names_;
};

}  // namespace orbmaint::leo
