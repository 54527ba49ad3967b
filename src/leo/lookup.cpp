// src/leo/lookup.cpp: see lookup.hpp.
#include "orbmaint/io/leo/lookup.hpp"

#include "orbmaint/io/leo/catalogue_file.hpp"
#include "orbmaint/io/leo/cvode_sliding.hpp"
#include "orbmaint/root.hpp"
#include "taylor_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace orbmaint::leo {

Pchip::Pchip(const std::vector<double>& x, const std::vector<double>& y) : x_(x), y_(y), d_(x.size(), 0.0) {
  // Each stretch of finite values gets its own slopes, so a missing value (NaN: a point whose
  // value is not to be trusted, or absent) shapes no interval but its own two.
  const std::size_t n = x.size();
  for (std::size_t a = 0; a < n;) {
    if (!std::isfinite(y[a])) {
      d_[a] = std::nan("");
      ++a;
      continue;
    }
    std::size_t b = a;
    while (b + 1 < n && std::isfinite(y[b + 1])) ++b;
    set_slopes(a, b);
    a = b + 1;
  }
}

void Pchip::set_slopes(std::size_t first, std::size_t last) {
  const std::size_t m = last - first + 1;
  if (m == 1) return;  // a lone value: slope 0
  std::vector<double> h(m - 1), delta(m - 1);
  for (std::size_t k = 0; k + 1 < m; ++k) {
    h[k] = x_[first + k + 1] - x_[first + k];
    delta[k] = (y_[first + k + 1] - y_[first + k]) / h[k];
  }
  double* d = d_.data() + first;
  if (m == 2) {
    d[0] = d[1] = delta[0];
    return;
  }
  // Interior slopes: weighted harmonic mean where the secants agree in sign, else zero (Fritsch-Carlson).
  for (std::size_t k = 1; k + 1 < m; ++k) {
    if (delta[k - 1] * delta[k] <= 0.0) {
      d[k] = 0.0;
    } else {
      const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
      d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
    }
  }
  // End slopes: one-sided three-point formula, limited to keep monotonicity.
  auto end_slope = [](double h0, double h1, double d0, double d1) {
    double e = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (e * d0 <= 0.0) e = 0.0;
    else if (d0 * d1 <= 0.0 && std::fabs(e) > 3.0 * std::fabs(d0)) e = 3.0 * d0;
    return e;
  };
  d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
  d[m - 1] = end_slope(h[m - 2], h[m - 3], delta[m - 2], delta[m - 3]);
}

double Pchip::eval_in(std::size_t k, double x) const {
  const double h = x_[k + 1] - x_[k];
  const double t = (x - x_[k]) / h;
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
  const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
  return h00 * y_[k] + h10 * h * d_[k] + h01 * y_[k + 1] + h11 * h * d_[k + 1];
}

double Pchip::operator()(double x) const {
  if (x_.size() == 1) return y_[0];
  std::size_t k = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
  k = std::clamp<std::size_t>(k == 0 ? 0 : k - 1, 0, x_.size() - 2);
  return eval_in(k, x);
}

struct LookupTable::Interpolants {
  Pchip actband, fuel, fkt;
};

LookupTable::~LookupTable() = default;

LookupTable::LookupTable(const Catalogue& c) : c_(c) {
  const CatalogueSpec& s = c.spec;
  band_order_.resize(s.n_band());
  std::iota(band_order_.begin(), band_order_.end(), 0);
  std::sort(band_order_.begin(), band_order_.end(), [&](std::size_t a, std::size_t b) { return s.dr[a] < s.dr[b]; });
  for (std::size_t k : band_order_) dr_sorted_.push_back(s.dr[k]);
  for (std::size_t config = 0; config < s.n_config(); ++config) index_.emplace(s.label[config], config);
  update();
}

void LookupTable::update() {
  for (std::size_t config : c_.configs) {
    if (rows_.count(config)) continue;
    const Row& r = rows_.emplace(config, row_of(config)).first->second;
    interpolants_.emplace(config, interpolants_of(r));
  }
}

// The interpolants of a row through its ok points only: the value of a point that is not ok (an
// ill-conditioned dr = 0, a run that ran out of budget, a band that never settled: NaN) must not
// bend the curve between the ok points beside it, where answers are read.
LookupTable::Interpolants LookupTable::interpolants_of(const Row& r) const {
  auto ok_only = [&](const std::vector<double>& v) {
    std::vector<double> out(v);
    for (std::size_t k = 0; k < out.size(); ++k)
      if (!r.ok[k]) out[k] = std::nan("");
    return Pchip(dr_sorted_, out);
  };
  return {ok_only(r.actband), ok_only(r.fuel), ok_only(r.fkt)};
}

LookupTable::Row LookupTable::row_of(std::size_t config) const {
  Row r;
  for (std::size_t k : band_order_) {
    const PointRecord& q = c_.at(config, k);
    r.actband.push_back(q[kActband]);
    r.fuel.push_back(q[kFuel]);
    r.fkt.push_back(q[kFktFuel]);
    r.ok.push_back(status_of(q) == kOk);
  }
  return r;
}

LookupAnswer LookupTable::solve(const Row& row, const Interpolants& f, double band) const {
  LookupAnswer ans;
  const std::size_t n = dr_sorted_.size();
  if (n < 2) return ans;
  const Pchip &a = f.actband, &fuel = f.fuel, &fkt = f.fkt;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double g0 = row.actband[k] - band, g1 = row.actband[k + 1] - band;
    if (g0 * g1 > 0.0) continue;
    // An exact grid hit belongs to the interval on its left, which gave it where that interval was
    // answered (its ends ok and not both on the band), whether the curve crosses there or turns.
    if (g0 == 0.0 && k > 0 && row.ok[k - 1] && row.ok[k] && row.actband[k - 1] - band != 0.0) continue;
    if (!row.ok[k] || !row.ok[k + 1]) {
      ++ans.skipped_intervals;
      continue;
    }
    // The interpolant is monotone on this interval: it crosses the request once. Illinois regula
    // falsi on the cubic converges in a handful of evaluations.
    double dr = g0 == 0.0 ? dr_sorted_[k] : dr_sorted_[k + 1];
    if (g0 != 0.0 && g1 != 0.0) {
      const double lo = dr_sorted_[k], hi = dr_sorted_[k + 1];
      dr = illinois_solve([&](double x) { return a.eval_in(k, x) - band; }, lo, g0, hi, g1,
                          hi - g1 * (hi - lo) / (g1 - g0), 1e-15 * std::fabs(band), 100)
               .x;
    }
    LookupSolution s;
    s.dr = dr;
    s.eth = eth_for_dr(dr);
    s.band_km = 2.0 * dr * c_.spec.rb_km;
    s.actband = a.eval_in(k, dr);
    s.fuel = fuel.eval_in(k, dr);
    s.fkt_fuel = fkt.eval_in(k, dr);
    s.dr_lo = dr_sorted_[k];
    s.dr_hi = dr_sorted_[k + 1];
    ans.solutions.push_back(s);
  }
  std::sort(ans.solutions.begin(), ans.solutions.end(),
            [](const LookupSolution& x, const LookupSolution& y) { return x.fuel < y.fuel; });
  if (!ans.solutions.empty()) ans.solutions.front().most_fuel_efficient = true;
  return ans;
}

LookupAnswer LookupTable::by_label(const std::string& label, double band) const {
  const auto it = index_.find(label);
  if (it == index_.end()) throw InvalidInput("label", "'" + label + "' is not a configuration of this catalogue");
  return by_config(it->second, band);
}

LookupAnswer LookupTable::by_config(std::size_t config, double band) const {
  const auto row = rows_.find(config);
  if (row == rows_.end()) throw std::out_of_range("lookup: configuration " + std::to_string(config) + " was not read");
  LookupAnswer ans = solve(row->second, interpolants_.at(config), band);
  ans.cells = {c_.spec.label[config]};
  ans.weights = {1.0};
  return ans;
}

GridCell grid_cell(const CatalogueSpec& s, double td, double bbar, double pbar) {
  // Bracket each value on its axis (log scale); an axis of one value must match it exactly.
  struct Side {
    std::size_t lo, hi;
    double w_hi;
  };
  auto bracket = [](const std::vector<double>& axis, double v, const char* name) {
    std::vector<std::size_t> idx(axis.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return axis[a] < axis[b]; });
    const double lo = axis[idx.front()], hi = axis[idx.back()];
    if (!(v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)))
      throw InvalidInput(name, "outside the catalogue's grid [" + number_text(lo) + ", " + number_text(hi) + "]");
    for (std::size_t k : idx)
      if (std::fabs(axis[k] - v) <= 1e-12 * std::fabs(v)) return Side{k, k, 0.0};
    for (std::size_t m = 0; m + 1 < idx.size(); ++m) {
      const double a = axis[idx[m]], b = axis[idx[m + 1]];
      if (v > a && v < b) {
        if (!(a > 0.0)) throw InvalidInput(name, "cannot be interpolated in log scale next to a grid value <= 0");
        return Side{idx[m], idx[m + 1], std::log(v / a) / std::log(b / a)};
      }
    }
    throw InvalidInput(name, "outside the catalogue's grid");
  };
  const Side st = bracket(grid_axis(s, 't'), td, "td"), sb = bracket(grid_axis(s, 'b'), bbar, "bbar"),
             sp = bracket(grid_axis(s, 'p'), pbar, "pbar");
  GridCell cell;
  for (int corner = 0; corner < 8; ++corner) {
    const double wt = (corner & 1) ? st.w_hi : 1 - st.w_hi, wb = (corner & 2) ? sb.w_hi : 1 - sb.w_hi,
                 wp = (corner & 4) ? sp.w_hi : 1 - sp.w_hi;
    const double w = wt * wb * wp;
    if (w == 0.0) continue;
    const std::size_t a = (corner & 1) ? st.hi : st.lo, b = (corner & 2) ? sb.hi : sb.lo,
                      p = (corner & 4) ? sp.hi : sp.lo;
    cell.configs.push_back((a * s.n_b + b) * s.n_p + p);
    cell.weights.push_back(w);
  }
  return cell;
}

LookupAnswer LookupTable::by_parameters(double td, double bbar, double pbar, double band) const {
  const CatalogueSpec& s = c_.spec;
  const GridCell cell = grid_cell(s, td, bbar, pbar);
  Row row;
  const std::size_t nb = dr_sorted_.size();
  row.actband.assign(nb, 0.0);
  row.fuel.assign(nb, 0.0);
  row.fkt.assign(nb, 0.0);
  row.ok.assign(nb, 1);
  LookupAnswer cells;
  for (std::size_t i = 0; i < cell.configs.size(); ++i) {
    const std::size_t config = cell.configs[i];
    const double w = cell.weights[i];
    const auto found = rows_.find(config);
    if (found == rows_.end())
      throw std::out_of_range("lookup: configuration " + std::to_string(config) + " was not read");
    const Row& r = found->second;
    for (std::size_t k = 0; k < nb; ++k) {
      row.actband[k] += w * r.actband[k];
      row.fuel[k] += w * r.fuel[k];
      row.fkt[k] += w * r.fkt[k];
      row.ok[k] = row.ok[k] && r.ok[k];
    }
    cells.cells.push_back(s.label[config]);
    cells.weights.push_back(w);
  }
  LookupAnswer ans = solve(row, interpolants_of(row), band);
  ans.cells = cells.cells;
  ans.weights = cells.weights;
  return ans;
}

std::vector<SimulatedSetting> simulate_settings(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                                const std::vector<double>& drs) {
  std::vector<RunJob> jobs;
  for (double dr : drs) {
    Problem p = spec.base;
    p.sc.td = td;
    p.sc.bbar = bbar;
    p.sc.pbar = pbar;
    p.dr = dr;
    p.eth = eth_for_dr(dr);
    jobs.push_back({p, spec.options});
  }
  // Side by side (taylor_lanes.hpp): the same results as one run after another, sooner.
  const std::vector<Result> runs = run_side_by_side(jobs);
  std::vector<SimulatedSetting> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Result& r = runs[i];
    SimulatedSetting s;
    s.dr = jobs[i].problem.dr;
    s.eth = jobs[i].problem.eth;
    s.actband = r.actband;
    s.r_min = r.r_min;
    s.r_max = r.r_max;
    s.fuel = r.fuel;
    s.fkt_fuel = r.fkt_fuel;
    s.thrust_time = r.thrust_time;
    s.burns = r.burns;
    s.slides = r.slides;
    s.status = r.status;
    out.push_back(s);
  }
  return out;
}

SimulatedSetting simulate_setting(const CatalogueSpec& spec, double td, double bbar, double pbar, double dr) {
  return simulate_settings(spec, td, bbar, pbar, {dr}).front();
}

double simulated_band(const CatalogueSpec& spec, double td, double bbar, double pbar, double dr) {
  return simulate_setting(spec, td, bbar, pbar, dr).actband;
}

BracketedSolution solve_bracket(const CatalogueSpec& spec, double td, double bbar, double pbar, double band,
                                const SimulatedSetting& lo, const SimulatedSetting& hi) {
  // Illinois regula falsi written out here rather than root.hpp's illinois_solve, because it must
  // also stop when the bracket closes on a jump and must keep both ends' simulations.
  BracketedSolution out;
  const double tol = kRefineRelTol * band;
  SimulatedSetting a = lo, b = hi;
  double ga = a.actband - band, gb = b.actband - band;
  auto finish = [&](const SimulatedSetting& at, bool converged) {
    out.at = at;
    out.converged = converged;
    out.rel_error = (at.actband - band) / band;
    out.lo = a.dr;
    out.hi = b.dr;
    return out;
  };
  if (std::fabs(ga) <= tol) return finish(a, true);
  if (std::fabs(gb) <= tol) return finish(b, true);
  int side = 0;
  while (out.simulations < kMaxRefineSimulations) {
    if (b.dr - a.dr <= 1e-11 * b.dr) {
      out.jump = true;
      out.band_below = std::min(a.actband, b.actband);
      out.band_above = std::max(a.actband, b.actband);
      return finish(std::fabs(ga) < std::fabs(gb) ? a : b, false);
    }
    double x = b.dr - gb * (b.dr - a.dr) / (gb - ga);
    // Keep the trial strictly inside (a secant that lands on an end would repeat it).
    const double margin = 0.01 * (b.dr - a.dr);
    if (!(x > a.dr + margin && x < b.dr - margin)) x = 0.5 * (a.dr + b.dr);
    const SimulatedSetting t = simulate_setting(spec, td, bbar, pbar, x);
    ++out.simulations;
    const double gt = t.actband - band;
    if (std::fabs(gt) <= tol) return finish(t, true);
    if ((gt < 0) == (ga < 0)) {
      a = t;
      ga = gt;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      b = t;
      gb = gt;
      if (side == +1) ga *= 0.5;
      side = +1;
    }
  }
  return finish(std::fabs(ga) < std::fabs(gb) ? a : b, false);
}

std::vector<SimulatedSetting> scan_band_line(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                             const std::vector<double>& seeds, std::size_t points) {
  const double dr_max = *std::max_element(spec.dr.begin(), spec.dr.end());
  std::vector<double> drs;
  for (std::size_t k = 1; k <= points; ++k)
    drs.push_back(dr_max * static_cast<double>(k) / static_cast<double>(points));
  for (double d : seeds)
    if (d > 0.0 && d <= dr_max) drs.push_back(d);
  std::sort(drs.begin(), drs.end());
  drs.erase(std::unique(drs.begin(), drs.end()), drs.end());
  return simulate_settings(spec, td, bbar, pbar, drs);
}

std::vector<SimulatedSetting> refine_near_jumps(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                                double band, const std::vector<SimulatedSetting>& scan) {
  std::vector<SimulatedSetting> out;
  auto differ = [](const SimulatedSetting& a, const SimulatedSetting& b) {
    return a.burns != b.burns || a.slides != b.slides;
  };
  auto near = [&](const SimulatedSetting& a) { return std::fabs(a.actband - band) <= 0.05 * band; };
  // Appends the points strictly inside (a, b), in dr order.
  auto split = [&](auto&& self, const SimulatedSetting& a, const SimulatedSetting& b, int depth) -> void {
    if (depth == 0 || !differ(a, b)) return;
    const SimulatedSetting m = simulate_setting(spec, td, bbar, pbar, 0.5 * (a.dr + b.dr));
    self(self, a, m, depth - 1);
    out.push_back(m);
    self(self, m, b, depth - 1);
  };
  for (std::size_t k = 0; k < scan.size(); ++k) {
    out.push_back(scan[k]);
    if (k + 1 == scan.size()) break;
    const SimulatedSetting &a = scan[k], &b = scan[k + 1];
    const bool straddles = (a.actband - band) * (b.actband - band) <= 0.0;
    if (straddles || near(a) || near(b)) split(split, a, b, 6);
  }
  return out;
}

SimulatedLookup solve_scan(const CatalogueSpec& spec, double td, double bbar, double pbar, double band,
                           const std::vector<SimulatedSetting>& scan) {
  SimulatedLookup out;
  out.scan_points = scan.size();
  out.simulations = static_cast<int>(scan.size());
  if (scan.empty()) return out;
  out.dr_min = scan.front().dr;
  out.dr_max = scan.back().dr;
  out.band_min = out.band_max = scan.front().actband;
  for (const SimulatedSetting& s : scan) {
    out.band_min = std::min(out.band_min, s.actband);
    out.band_max = std::max(out.band_max, s.actband);
  }
  for (std::size_t k = 0; k + 1 < scan.size(); ++k) {
    out.dr_step = std::max(out.dr_step, scan[k + 1].dr - scan[k].dr);
    const double g0 = scan[k].actband - band, g1 = scan[k + 1].actband - band;
    // A sign change; a scan point exactly on the request belongs to the interval on its right.
    if (!(g0 * g1 < 0.0 || (g0 == 0.0 && g1 != 0.0) || (k + 2 == scan.size() && g1 == 0.0))) continue;
    if (scan[k].status != Status::ok || scan[k + 1].status != Status::ok) continue;
    BracketedSolution s = solve_bracket(spec, td, bbar, pbar, band, scan[k], scan[k + 1]);
    out.simulations += s.simulations;
    (s.jump ? out.jumps : out.solutions).push_back(s);
  }
  std::sort(out.solutions.begin(), out.solutions.end(),
            [](const BracketedSolution& x, const BracketedSolution& y) { return x.at.fuel < y.at.fuel; });
  out.best = out.solutions.size();
  for (std::size_t i = 0; i < out.solutions.size() && out.best == out.solutions.size(); ++i)
    if (out.solutions[i].converged) out.best = i;
  return out;
}

SimulatedLookup lookup_by_simulation(const CatalogueSpec& spec, double td, double bbar, double pbar, double band,
                                     const std::vector<double>& seeds, std::size_t points) {
  const std::vector<SimulatedSetting> scan = scan_band_line(spec, td, bbar, pbar, seeds, points);
  const std::vector<SimulatedSetting> fine = refine_near_jumps(spec, td, bbar, pbar, band, scan);
  SimulatedLookup out = solve_scan(spec, td, bbar, pbar, band, fine);
  out.scan_points = scan.size();  // the regular scan; the points added near jumps count as simulations
  return out;
}

Refinement refine_by_simulation(const CatalogueSpec& spec, double td, double bbar, double pbar,
                                const LookupSolution& estimate, double band) {
  Refinement out;
  auto take = [&](const BracketedSolution& s) {
    out.bracketed = true;
    out.converged = s.converged;
    out.dr = s.at.dr;
    out.eth = s.at.eth;
    out.band_km = 2.0 * s.at.dr * spec.rb_km;
    out.actband = s.at.actband;
    out.rel_error = s.rel_error;
    out.at = s.at;
  };
  const SimulatedSetting a = simulate_setting(spec, td, bbar, pbar, estimate.dr_lo);
  const SimulatedSetting b = simulate_setting(spec, td, bbar, pbar, estimate.dr_hi);
  out.simulations = 2;
  if ((a.actband - band) * (b.actband - band) <= 0.0) {
    const BracketedSolution s = solve_bracket(spec, td, bbar, pbar, band, a, b);
    out.simulations += s.simulations;
    take(s);
    if (s.converged) {
      out.status = "converged";
      return out;
    }
  }
  // No sign change over the interpolated interval, or the band jumps over the request there:
  // scan this grid interval and its two neighbours by simulation (16 steps per interval) and
  // keep the solution nearest the estimate.
  std::vector<double> grid = spec.dr;
  std::sort(grid.begin(), grid.end());
  const std::size_t k =
      static_cast<std::size_t>(std::lower_bound(grid.begin(), grid.end(), estimate.dr_lo) - grid.begin());
  const double lo = grid[k == 0 ? 0 : k - 1], hi = grid[std::min(grid.size() - 1, k + 2)];
  std::vector<double> drs;
  const int steps = 16 * static_cast<int>(std::min(grid.size() - 1, k + 2) - (k == 0 ? 0 : k - 1));
  for (int i = 0; i <= steps; ++i) {
    const double d = lo + (hi - lo) * i / steps;
    if (d > 0.0) drs.push_back(d);
  }
  const std::vector<SimulatedSetting> scan = simulate_settings(spec, td, bbar, pbar, drs);
  const SimulatedLookup found = solve_scan(spec, td, bbar, pbar, band, scan);
  out.simulations += found.simulations;
  const BracketedSolution* best = nullptr;
  for (const BracketedSolution& s : found.solutions)
    if (s.converged && (!best || std::fabs(s.at.dr - estimate.dr) < std::fabs(best->at.dr - estimate.dr))) best = &s;
  if (best) {
    take(*best);
    out.status = "converged (searched the neighbouring grid intervals)";
  } else if (out.bracketed) {
    out.status =
        "not converged: the band jumps over the request in the grid interval and no neighbouring "
        "interval holds a solution";
  } else {
    out.status = "no solution by simulation in the grid interval or its neighbours";
  }
  return out;
}

}  // namespace orbmaint::leo
