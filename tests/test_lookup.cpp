// tests/test_lookup.cpp: monotone interpolation and the inverse lookup on synthetic catalogues, and
// the off-grid answer by simulation against a dense scan of its own.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/cvode_sliding.hpp"
#include "orbmaint/io/leo/lookup.hpp"

using namespace orbmaint::leo;

namespace {

// A catalogue with one configuration and a prescribed ACTBAND(dr) curve (no simulation).
Catalogue synthetic(const std::vector<double>& dr, const std::vector<double>& actband, const std::vector<double>& fuel,
                    std::size_t not_ok = static_cast<std::size_t>(-1)) {
  CatalogueSpec spec;
  spec.td = {75};
  spec.bbar = {2.4e4};
  spec.pbar = {0.79};
  spec.label = {"111"};
  spec.n_td = spec.n_b = spec.n_p = 1;
  spec.dr = dr;
  for (double d : dr) {
    spec.eth.push_back(-1.0 / (2.0 * (1.0 + d)));
    spec.band_km.push_back(2.0 * d * spec.rb_km);
  }
  std::vector<PointRecord> points;
  for (std::size_t k = 0; k < dr.size(); ++k) {
    PointRecord q{};
    q[kActband] = actband[k];
    q[kFuel] = fuel[k];
    q[kFktFuel] = 1.0;
    q[kStatus] = k == not_ok ? kIllConditioned : kOk;
    points.push_back(q);
  }
  return Catalogue::from_points(spec, points);
}

}  // namespace

TEST_CASE("PCHIP interpolates the data, is monotone where they are, and flat at extrema", "[lookup]") {
  const std::vector<double> x{0, 1, 2, 3, 4, 5}, y{0, 1, 4, 4.5, 3, 3};
  const Pchip p(x, y);
  for (std::size_t k = 0; k < x.size(); ++k) CHECK(p(x[k]) == Approx(y[k]).margin(1e-15));
  // Monotone on [0, 3] (data rising): no overshoot above 4.5 or dip anywhere on a fine sampling.
  double prev = p(0.0);
  for (double t = 0.001; t <= 3.0; t += 0.001) {
    const double v = p(t);
    CHECK(v >= prev - 1e-15);
    prev = v;
  }
  for (double t = 3.0; t <= 4.0; t += 0.01) CHECK(p(t) <= 4.5 + 1e-15);
  for (double t = 4.0; t <= 5.0; t += 0.01) CHECK(p(t) == Approx(3.0).margin(1e-15));  // flat data stays flat
}

TEST_CASE("lookup returns one solution per straddling interval and never invents one", "[lookup]") {
  // ACTBAND rises, falls and rises again along dr: a band of 5 is met three times, 9 never.
  const std::vector<double> dr{0.0005, 0.001, 0.0015, 0.002, 0.0025, 0.003};
  const std::vector<double> a{2, 6, 8, 4, 3, 7};
  const std::vector<double> fuel{1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  const Catalogue c = synthetic(dr, a, fuel);
  const LookupTable t(c);
  const LookupAnswer ans = t.by_label("111", 5.0);
  REQUIRE(ans.solutions.size() == 3);
  for (const LookupSolution& s : ans.solutions) {
    CHECK(s.actband == Approx(5.0).epsilon(1e-12));
    CHECK(s.dr > s.dr_lo);
    CHECK(s.dr < s.dr_hi);
  }
  CHECK(ans.solutions[0].fuel <= ans.solutions[1].fuel);
  CHECK(ans.solutions[1].fuel <= ans.solutions[2].fuel);
  CHECK(ans.solutions[0].most_fuel_efficient);
  CHECK_FALSE(ans.solutions[1].most_fuel_efficient);
  CHECK(t.by_label("111", 9.0).solutions.empty());  // above every value: nothing, even near the peak of 8
  CHECK(t.by_label("111", 1.0).solutions.empty());
  // A request equal to a grid value gives that grid point once.
  const LookupAnswer hit = t.by_label("111", 6.0);
  int at_grid = 0;
  for (const LookupSolution& s : hit.solutions) at_grid += s.dr == 0.001;
  CHECK(at_grid == 1);
}

TEST_CASE("points that are not ok are left out of the lookup", "[lookup]") {
  const std::vector<double> dr{0.0, 0.001, 0.002};
  const Catalogue c = synthetic(dr, {0.0045, 0.002, 0.006}, {1, 2, 3}, 0);  // dr = 0: its ACTBAND means nothing
  const LookupAnswer ans = LookupTable(c).by_label("111", 0.003);
  CHECK(ans.solutions.size() == 1);
  CHECK(ans.skipped_intervals == 1);
  // A hit at a turn of the curve (a local maximum or minimum exactly on the band) is one answer,
  // not one from each side.
  for (const std::vector<double>& a : {std::vector<double>{9, 5, 9}, std::vector<double>{3, 5, 3}}) {
    const LookupAnswer turn = LookupTable(synthetic(dr, a, {1.0, 2.0, 3.0})).by_label("111", 5.0);
    REQUIRE(turn.solutions.size() == 1);
    CHECK(turn.solutions[0].dr == dr[1]);
  }
}

TEST_CASE("an unknown label is refused with its name", "[lookup]") {
  const Catalogue c = synthetic({0.001, 0.002}, {1, 2}, {1, 2});
  CHECK_THROWS_WITH(LookupTable(c).by_label("234", 1.5), "label: '234' is not a configuration of this catalogue");
}

// ---- Off the grid: the answer by simulation against an independent dense scan -------------------

namespace {

// The small test catalogue (configurations around 234, ordered bands 0 ... 40 km, 20 orbits,
// tol 1e-10), computed in memory without its trust runs.
Catalogue small_catalogue() {
  nlohmann::json j =
      orbmaint::io::read_json_file(std::string(ORBMAINT_SOURCE_DIR) + "/tests/data/small-catalogue.json");
  j["trust"] = {{"error_estimate", false}, {"conditioning", false}};
  const CatalogueSpec spec = read_catalogue_spec(j, "config");
  std::vector<PointRecord> points;
  for (std::size_t i = 0; i < spec.n_config(); ++i)
    for (std::size_t b = 0; b < spec.n_band(); ++b) points.push_back(compute_point(spec, i, b));
  return Catalogue::from_points(spec, points);
}

// ACTBAND on the ordered-band line, written out here from the propagator itself.
double band_at(const CatalogueSpec& s, double td, double bbar, double pbar, double dr) {
  Problem p = s.base;
  p.sc.td = td;
  p.sc.bbar = bbar;
  p.sc.pbar = pbar;
  p.dr = dr;
  p.eth = -1.0 / (2.0 * (1.0 + dr));
  return orbmaint::leo::run_trajectory(p, s.options).actband;
}

}  // namespace

TEST_CASE("off the grid, the lookup finds every setting a dense scan finds, each to 1e-6", "[lookup][offgrid]") {
  const Catalogue c = small_catalogue();
  const LookupTable table(c);
  const double dr_max = *std::max_element(c.spec.dr.begin(), c.spec.dr.end());
  // Spacecraft between the grid's configurations (T/D 75-100, B 150-300 kg/m^2, Isp 500-1000 s)
  // and requested bands over the range their maps cover.
  struct Case {
    double td, b_kg_m2, isp_s, band;
  };
  const std::vector<Case> cases = {{80, 200, 600, 0.004}, {90, 250, 800, 0.006}, {95, 170, 900, 0.0035}};
  const std::size_t dense = 4000;  // 5x the lookup's 800 points
  long total = 0;
  for (const Case& k : cases) {
    const double bbar = kBbarPerB * k.b_kg_m2, pbar = kPbarTimesIsp / k.isp_s;
    std::vector<double> seeds;
    for (const LookupSolution& s : table.by_parameters(k.td, bbar, pbar, k.band).solutions) seeds.push_back(s.dr);
    const SimulatedLookup got = lookup_by_simulation(c.spec, k.td, bbar, pbar, k.band, seeds);
    // The dense scan: sign changes of band - request over the same range.
    long crossings = 0;
    double prev = band_at(c.spec, k.td, bbar, pbar, dr_max / dense) - k.band;
    for (std::size_t i = 2; i <= dense; ++i) {
      const double g = band_at(c.spec, k.td, bbar, pbar, dr_max * static_cast<double>(i) / dense) - k.band;
      crossings += prev * g < 0.0;
      prev = g;
    }
    INFO("T/D " << k.td << " B " << k.b_kg_m2 << " Isp " << k.isp_s << " band " << k.band);
    CHECK(static_cast<long>(got.solutions.size() + got.jumps.size()) == crossings);
    for (const BracketedSolution& s : got.solutions) {
      CHECK(s.converged);
      // Re-simulated here, not taken from the lookup: within 1e-6 (it was solved to 1e-9).
      CHECK(std::fabs(band_at(c.spec, k.td, bbar, pbar, s.at.dr) / k.band - 1.0) <= 1e-6);
      CHECK(s.at.eth == -1.0 / (2.0 * (1.0 + s.at.dr)));
    }
    CHECK(got.band_min <= k.band);
    CHECK(got.band_max >= k.band);
    total += crossings;
  }
  CHECK(total >= 4);  // the cases are multi-valued: the comparison is not empty
}

TEST_CASE("a request outside the reachable range gives no solution and that range", "[lookup][offgrid]") {
  const Catalogue c = small_catalogue();
  const double bbar = kBbarPerB * 200, pbar = kPbarTimesIsp / 600;
  const SimulatedLookup got = lookup_by_simulation(c.spec, 80, bbar, pbar, 0.5, {}, 50);
  CHECK(got.solutions.empty());
  CHECK(got.jumps.empty());
  CHECK(got.band_max < 0.5);
  CHECK(got.band_min > 0.0);
  CHECK(got.scan_points == 50);
}

TEST_CASE("the bracketed solve reports a jump of the band as no solution", "[lookup]") {
  // A jump is where the bracket closes with the band off on both sides: check it on a real one,
  // found by the scan of a spacecraft whose map has them (the bisection near burn-count changes).
  const Catalogue c = small_catalogue();
  const double bbar = kBbarPerB * 200, pbar = kPbarTimesIsp / 600;
  const std::vector<SimulatedSetting> scan = scan_band_line(c.spec, 80, bbar, pbar, {}, 200);
  bool checked = false;
  for (std::size_t k = 0; k + 1 < scan.size() && !checked; ++k) {
    if (scan[k].burns == scan[k + 1].burns) continue;
    const double band = 0.5 * (scan[k].actband + scan[k + 1].actband);
    if (std::fabs(scan[k + 1].actband - scan[k].actband) < 1e-3 * band) continue;
    const BracketedSolution s = solve_bracket(c.spec, 80, bbar, pbar, band, scan[k], scan[k + 1]);
    if (!s.jump) continue;  // this burn-count change was continuous in the band: try the next
    CHECK_FALSE(s.converged);
    CHECK(s.hi - s.lo <= 1e-11 * s.hi);
    CHECK(s.band_below < band);
    CHECK(s.band_above > band);
    checked = true;
  }
  CHECK(checked);
}

TEST_CASE("PCHIP over data with a gap: each finite stretch on its own, the gap's intervals NaN", "[lookup]") {
  const double nan = std::nan("");
  const std::vector<double> x{0, 1, 2, 3, 4, 5, 6};
  const Pchip gapped(x, {0, 1, nan, 4, 4.5, 3, 3});
  const Pchip left({0, 1}, {0, 1}), right({3, 4, 5, 6}, {4, 4.5, 3, 3});
  for (double t = 0.0; t <= 1.0; t += 0.125) CHECK(gapped.eval_in(0, t) == left.eval_in(0, t));
  for (std::size_t k = 3; k < 6; ++k)
    for (double t = x[k]; t <= x[k + 1]; t += 0.125) CHECK(gapped.eval_in(k, t) == right.eval_in(k - 3, t));
  CHECK(std::isnan(gapped.eval_in(1, 1.5)));
  CHECK(std::isnan(gapped.eval_in(2, 2.5)));
}

TEST_CASE("a point that is not ok does not bend the interpolant between the ok points beside it", "[lookup]") {
  // The third point is not ok and holds a wild value (a NaN too, for a band that never settled):
  // the answer between the first two must not depend on it. Before, its secant entered the slope
  // at the second point, and a NaN there made the answer's ACTBAND NaN.
  const std::vector<double> dr{0.0005, 0.001, 0.0015, 0.002};
  const std::vector<double> fuel{1.0, 2.0, 3.0, 4.0};
  const LookupAnswer reference = LookupTable(synthetic({0.0005, 0.001}, {2, 6}, {1.0, 2.0})).by_label("111", 5.0);
  REQUIRE(reference.solutions.size() == 1);
  for (double wild : {100.0, -50.0, std::nan("")}) {
    INFO("value at the point that is not ok: " << wild);
    const LookupAnswer ans = LookupTable(synthetic(dr, {2, 6, wild, 7}, fuel, 2)).by_label("111", 5.0);
    REQUIRE(ans.solutions.size() == 1);
    CHECK(ans.solutions[0].dr == reference.solutions[0].dr);
    CHECK(ans.solutions[0].actband == Approx(5.0).epsilon(1e-12));
    CHECK(ans.solutions[0].fuel == reference.solutions[0].fuel);
  }
}

TEST_CASE("an exact grid hit beside a point that is not ok is still an answer", "[lookup]") {
  // The hit belongs to the interval on its left only where that interval is answered: here the
  // left end is not ok, so the interval on the right gives it.
  const std::vector<double> dr{0.001, 0.002, 0.003};
  const LookupAnswer ans = LookupTable(synthetic(dr, {9, 5, 3}, {1.0, 2.0, 3.0}, 0)).by_label("111", 5.0);
  REQUIRE(ans.solutions.size() == 1);
  CHECK(ans.solutions[0].dr == dr[1]);
  CHECK(ans.skipped_intervals == 1);
}
