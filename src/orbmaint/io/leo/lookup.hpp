// orbmaint/io/leo/lookup.hpp: the inverse question: which (dr, E_th) give a requested band?
//
// For one spacecraft configuration the catalogue holds ACTBAND at the grid's control settings
// dr_j (E_th on the ordered-band line, E_th = -1/(2(1+dr))). Along dr the map is interpolated by
// a monotone piecewise cubic (Fritsch-Carlson PCHIP), which is monotone wherever the data are, so
// each grid interval whose end values straddle the request holds exactly one solution and none
// is invented between grid points. The map is not one-to-one (thesis section V.D, Figure 13):
// every solution is returned, sorted by fuel. A configuration between grid nodes is interpolated
// multilinearly in (log T/D, log B_bar, log p_bar) from the 8 surrounding configurations: a first
// estimate only, because the map jumps and is multi-valued, so interpolating it between
// configurations can miss or misplace solutions. The answer for such a spacecraft comes from
// simulating it (lookup_by_simulation below), with the interpolated estimates as extra scan points.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "orbmaint/io/leo/catalogue.hpp"
#include "orbmaint/leo/result.hpp"

namespace orbmaint::leo {

struct LookupSolution {
  double dr = 0, eth = 0, band_km = 0;
  double actband = 0;             // the interpolated (predicted) ACTBAND: the request
  double fuel = 0, fkt_fuel = 0;  // interpolated at dr
  double dr_lo = 0, dr_hi = 0;    // the grid interval that holds it
  bool most_fuel_efficient = false;
};

struct LookupAnswer {
  std::vector<LookupSolution> solutions;  // sorted by fuel
  std::vector<std::string> cells;         // labels of the configurations used (1 on the grid, up to 8 off it)
  std::vector<double> weights;            // their interpolation weights
  std::size_t skipped_intervals = 0;      // intervals left out because a point there is not "ok"
};

// Piecewise cubic Hermite interpolation with Fritsch-Carlson slopes (monotone where the data are),
// over each stretch of finite values separately: an interval with a NaN end evaluates to NaN, and
// a NaN shapes no other interval.
class Pchip {
 public:
  Pchip(const std::vector<double>& x, const std::vector<double>& y);
  double operator()(double x) const;
  double eval_in(std::size_t k, double x) const;  // on interval [x_k, x_k+1]
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

 private:
  void set_slopes(std::size_t first, std::size_t last);  // of the finite stretch y_[first..last]
  std::vector<double> x_, y_, d_;
};

// The grid configurations a spacecraft between grid nodes is interpolated from (multilinear in
// log T/D, log B_bar, log p_bar) and their weights, zero weights left out; one configuration on
// the grid. InvalidInput naming td, bbar or pbar outside the grid.
struct GridCell {
  std::vector<std::size_t> configs;
  std::vector<double> weights;
};
GridCell grid_cell(const CatalogueSpec& spec, double td, double bbar, double pbar);

// Loads nothing itself: built from the configurations a Catalogue has read (update() adds those
// read since), then answers queries from memory.
class LookupTable {
 public:
  explicit LookupTable(const Catalogue& c);
  // Builds the rows of configurations the catalogue has read since.
  void update();
  // By configuration label ("234"); throws InvalidInput for an unknown label.
  LookupAnswer by_label(const std::string& label, double band) const;
  // By configuration index (label order of the catalogue). The configuration must have been read
  // (std::out_of_range otherwise), as must the grid_cell of by_parameters.
  LookupAnswer by_config(std::size_t config, double band) const;
  // By nondimensional parameters, interpolating between grid configurations; refuses outside it.
  LookupAnswer by_parameters(double td, double bbar, double pbar, double band) const;
  const Catalogue& catalogue() const { return c_; }
  ~LookupTable();

 private:
  struct Row {
    std::vector<double> actband, fuel, fkt;  // along dr ascending
    std::vector<char> ok;
  };
  struct Interpolants;  // the three PCHIPs of a row
  LookupAnswer solve(const Row& row, const Interpolants& f, double band) const;
  Row row_of(std::size_t config) const;
  Interpolants interpolants_of(const Row& row) const;
  std::unordered_map<std::size_t, Row> rows_;  // the configurations read, by index
  std::unordered_map<std::size_t, Interpolants> interpolants_;
  std::unordered_map<std::string, std::size_t> index_;  // label -> configuration
  const Catalogue& c_;
  std::vector<double> dr_sorted_;
  std::vector<std::size_t> band_order_;  // band index of dr_sorted_[k]
};

// ---- Answers by simulation -----------------------------------------------------------------

// One control setting on the ordered-band line, simulated with the catalogue's settings.
struct SimulatedSetting {
  double dr = 0, eth = 0, actband = 0, r_min = 0, r_max = 0, fuel = 0, fkt_fuel = 0, thrust_time = 0;
  long burns = 0, slides = 0;
  Status status = Status::ok;
};
// ACTBAND simulated with the catalogue's settings for a configuration at control dr, E_th on the
// ordered-band line (the --verify of a lookup).
double simulated_band(const CatalogueSpec& spec, double td, double bbar, double pbar, double dr);

// The --refine of an on-grid lookup: solve_bracket on simulated ACTBAND(dr) - band over the
// solution's grid interval, to 1e-9 relative. When that interval shows no sign change, or the
// band jumps over the request inside it, the interval and its two neighbours are scanned by
// simulation (16 steps per interval) and the solution nearest the estimate is taken.
struct Refinement {
  bool bracketed = false;  // the simulated band changes sign over the interval
  bool converged = false;
  std::string status;
  double dr = 0, eth = 0, band_km = 0, actband = 0, rel_error = 0;
  SimulatedSetting at;  // the refined setting's whole simulation
  int simulations = 0;
};
Refinement refine_by_simulation(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                const LookupSolution& estimate, double band);

SimulatedSetting simulate_setting(const CatalogueSpec& spec, double td, double bbar, double pbar, double dr);
// The same for several settings, in order (their runs side by side: faster, the same numbers).
std::vector<SimulatedSetting> simulate_settings(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                                const std::vector<double>& drs);

// The simulated band minus the request has opposite signs at the ends of [lo, hi]. Illinois
// regula falsi (the bracket is kept) until |band - request| <= 1e-9 request: a solution. The
// map has jumps (a perigee grazing r_th turns a burn on or off), so the bracket may instead
// shrink to a dr-width of 1e-11 dr with the band still off on both sides: the band jumps over
// the request there and no setting gives it (jump = true). At most kMaxRefineSimulations runs.
struct BracketedSolution {
  SimulatedSetting at;                    // the best setting found (the solution, or the jump's nearer side)
  bool converged = false;                 // |rel_error| <= 1e-9
  bool jump = false;                      // the band is discontinuous over the request at `at.dr`
  double rel_error = 0;                   // (at.actband - band) / band
  double band_below = 0, band_above = 0;  // a jump: the band on either side of it
  double lo = 0, hi = 0;                  // the final bracket in dr
  int simulations = 0;
};
inline constexpr int kMaxRefineSimulations = 100;
inline constexpr double kRefineRelTol = 1e-9;
BracketedSolution solve_bracket(const CatalogueSpec& spec, double td, double bbar, double pbar, double band,
                                const SimulatedSetting& lo, const SimulatedSetting& hi);

// The scan along the ordered-band line: dr = k (dr_max / points), k = 1 ... points, over the
// catalogue's band range (dr = 0 is left out: there the exact answer is the FKT circle and the
// band is ill-conditioned), plus the extra points `seeds` (the catalogue's estimates). The
// default resolution is chosen from a comparison with an 8000-point scan for 8 spacecraft across
// Table 1 (bench/bench_lookup.cpp --resolution; the numbers are in the README): with the
// bisection near jumps, 800 points miss 6 of 621 sign changes (close pairs, where inspected).
inline constexpr std::size_t kScanPoints = 800;

struct SimulatedLookup {
  std::vector<BracketedSolution> solutions;  // sign changes of band - request that are solutions, by fuel
  std::vector<BracketedSolution> jumps;      // sign changes where the band jumps over the request
  std::size_t best = 0;                      // index of the least fuel among converged solutions
  double band_min = 0, band_max = 0;         // the reachable range seen by the scan
  double dr_min = 0, dr_max = 0, dr_step = 0;
  std::size_t scan_points = 0;
  int simulations = 0;  // scan and refinement together
};
SimulatedLookup lookup_by_simulation(const CatalogueSpec& spec, double td, double bbar, double pbar, double band,
                                     const std::vector<double>& seeds, std::size_t points = kScanPoints);

// The scan alone (the catalogue's band range at `points` steps, plus `seeds`), sorted by dr.
std::vector<SimulatedSetting> scan_band_line(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                             const std::vector<double>& seeds, std::size_t points);
// Between two scan points whose burn or slide counts differ a perigee grazes r_th somewhere: the
// band may jump there, and beside a jump it can cross the request and come back within one scan
// step (a sawtooth of jumps). Such intervals with an end within 5 % of the request are bisected,
// only where the counts still differ, down to 1/64 of the step: each jump is isolated and the
// crossings beside it become sign changes of the scan. Returns the scan with the new points.
std::vector<SimulatedSetting> refine_near_jumps(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                                double band, const std::vector<SimulatedSetting>& scan);
// From a scan: every sign change of band - request, each solved by solve_bracket.
SimulatedLookup solve_scan(const CatalogueSpec& spec, double td, double bbar, double pbar, double band,
                           const std::vector<SimulatedSetting>& scan);

}  // namespace orbmaint::leo
