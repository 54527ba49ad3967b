// tests/test_lookup.cpp: monotone interpolation and the inverse lookup on synthetic catalogues.
#include <catch2/catch.hpp>

#include <cmath>

#include "leo/lookup.hpp"

using namespace orbmaint::leo;

namespace {

// A catalogue with one configuration and a prescribed ACTBAND(dr) curve (no simulation).
Catalogue synthetic(const std::vector<double>& dr, const std::vector<double>& actband,
                    const std::vector<double>& fuel) {
  Catalogue c;
  c.spec.td = {75};
  c.spec.bbar = {2.4e4};
  c.spec.pbar = {0.79};
  c.spec.label = {"111"};
  c.spec.n_td = c.spec.n_b = c.spec.n_p = 1;
  c.spec.dr = dr;
  for (double d : dr) {
    c.spec.eth.push_back(-1.0 / (2.0 * (1.0 + d)));
    c.spec.band_km.push_back(2.0 * d * c.spec.rb_km);
  }
  for (std::size_t k = 0; k < dr.size(); ++k) {
    PointRecord q{};
    q[kActband] = actband[k];
    q[kFuel] = fuel[k];
    q[kFktFuel] = 1.0;
    q[kStatus] = kOk;
    c.points.push_back(q);
  }
  return c;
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
  Catalogue c = synthetic(dr, {0.0045, 0.002, 0.006}, {1, 2, 3});
  c.points[0][kStatus] = kIllConditioned;  // dr = 0: its ACTBAND means nothing
  const LookupAnswer ans = LookupTable(c).by_label("111", 0.003);
  CHECK(ans.solutions.size() == 1);
  CHECK(ans.skipped_intervals == 1);
}

TEST_CASE("an unknown label is refused with its name", "[lookup]") {
  const Catalogue c = synthetic({0.001, 0.002}, {1, 2}, {1, 2});
  CHECK_THROWS_WITH(LookupTable(c).by_label("234", 1.5), "label: '234' is not a configuration of this catalogue");
}
