// src/leo/lookup.hpp: the inverse question: which (dr, E_th) give a requested band?
//
// For one spacecraft configuration the catalogue holds ACTBAND at the grid's control settings
// dr_j (E_th on the ordered-band line, E_th = -1/(2(1+dr))). Along dr the map is interpolated by
// a monotone piecewise cubic (Fritsch-Carlson PCHIP), which is monotone wherever the data are, so
// each grid interval whose end values straddle the request holds exactly one solution and none
// is invented between grid points. The map is not one-to-one (thesis section V.D, Figure 13):
// every solution is returned, sorted by fuel. A configuration between grid nodes is interpolated
// multilinearly in (log T/D, log B_bar, log p_bar) from the 8 surrounding configurations.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "leo/catalogue.hpp"

namespace orbmaint::leo {

struct LookupSolution {
  double dr = 0, eth = 0, band_km = 0;
  double actband = 0;            // the interpolated (predicted) ACTBAND: the request
  double fuel = 0, fkt_fuel = 0;  // interpolated at dr
  double dr_lo = 0, dr_hi = 0;   // the grid interval that holds it
  bool most_fuel_efficient = false;
};

struct LookupAnswer {
  std::vector<LookupSolution> solutions;  // sorted by fuel
  std::vector<std::string> cells;         // labels of the configurations used (1 on the grid, up to 8 off it)
  std::vector<double> weights;            // their interpolation weights
  std::size_t skipped_intervals = 0;      // intervals left out because a point there is not "ok"
};

// Loads nothing itself: built once from a Catalogue, then answers queries from memory.
// Piecewise cubic Hermite interpolation with Fritsch-Carlson slopes (monotone where the data are).
class Pchip {
 public:
  Pchip(const std::vector<double>& x, const std::vector<double>& y);
  double operator()(double x) const;
  double eval_in(std::size_t k, double x) const;  // on interval [x_k, x_k+1]
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

 private:
  std::vector<double> x_, y_, d_;
};

class LookupTable {
 public:
  explicit LookupTable(const Catalogue& c);
  // By configuration label ("234"); throws InvalidInput for an unknown label.
  LookupAnswer by_label(const std::string& label, double band) const;
  // By configuration index (label order of the catalogue).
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
  std::vector<Row> rows_;                  // every grid configuration, built once
  std::vector<Interpolants> interpolants_;
  std::unordered_map<std::string, std::size_t> index_;  // label -> configuration
  const Catalogue& c_;
  std::vector<double> dr_sorted_;
  std::vector<std::size_t> band_order_;  // band index of dr_sorted_[k]
  std::vector<double> axis_td_, axis_b_, axis_p_;
};

// ACTBAND simulated with the catalogue's settings for a configuration at control dr, E_th on the
// ordered-band line (the --verify of a lookup).
double simulated_band(const CatalogueSpec& spec, double td, double bbar, double pbar, double dr);

// The --refine of a lookup: Illinois regula falsi on simulated ACTBAND(dr) - band over the
// solution's grid interval, from the catalogue's estimate, to 1e-9 relative (at most 100 runs).
struct Refinement {
  bool bracketed = false;  // the simulated band changes sign over the interval
  bool converged = false;
  std::string status;
  double dr = 0, eth = 0, band_km = 0, actband = 0, rel_error = 0;
  int simulations = 0;
};
Refinement refine_by_simulation(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                const LookupSolution& estimate, double band);

}  // namespace orbmaint::leo
