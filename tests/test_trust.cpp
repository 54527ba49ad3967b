// tests/test_trust.cpp: the catalogue's conditioning flag from the screened test (the perturbed run
// only where the decision margin is small, decision_margin.hpp) is the flag of the perturbed run
// made at every point, bit for bit, record by record.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>

#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/catalogue.hpp"
#include "orbmaint/io/leo/cvode_sliding.hpp"

using namespace orbmaint;
using namespace orbmaint::leo;

namespace {

CatalogueSpec spec_of(const std::string& relative_path) {
  return read_catalogue_spec(io::read_json_file(std::string(ORBMAINT_SOURCE_DIR) + "/" + relative_path), "config");
}

// Bitwise equality, NaN included (err_est and the mission values hold NaN where there is nothing).
bool same_bits(const PointValues& a, const PointValues& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

struct Tally {
  int points = 0, flagged = 0, screened_out = 0;
};

// Every stride-th point of `spec`, screened against the perturbed run at every point.
Tally compare_screening(CatalogueSpec spec, std::size_t stride) {
  CatalogueSpec full = spec;
  full.screen_conditioning = false;
  spec.screen_conditioning = true;
  Tally t;
  const std::size_t n = spec.n_config() * spec.n_band();
  const RecordLayout layout = spec.layout();
  for (std::size_t i = 0; i < n; i += stride) {
    const std::size_t c = i / spec.n_band(), b = i % spec.n_band();
    const PointValues screened = compute_values(spec, c, b);
    const PointValues everywhere = compute_values(full, c, b);
    INFO("configuration " << spec.label[c] << ", band " << b);
    CHECK(same_bits(screened, everywhere));
    ++t.points;
    for (std::size_t h = 0; h <= layout.horizons; ++h) {
      const std::size_t at = (h == 0 ? 0 : layout.horizon_offset(h - 1)) + kStatus;
      if (everywhere[at] == static_cast<double>(kIllConditioned)) ++t.flagged;
    }
    const Result r = run_trajectory(spec.problem(c, b), spec.options);
    bool wide = r.decision_margin >= 1e-6;
    for (const HorizonResult& hr : r.horizons) wide = wide && hr.decision_margin >= 1e-6;
    if (wide) ++t.screened_out;
  }
  return t;
}

}  // namespace

TEST_CASE("screened conditioning flags equal the perturbed run's on the thesis grid", "[trust]") {
  // Every 22nd point of Table 1's 2625: the 21 bands cycle, so the dr = 0 column is in (every
  // configuration's band 20 would be; here 5 of them).
  const Tally t = compare_screening(spec_of("configs/thesis-1994.json"), 22);
  CHECK(t.points == 120);
  CHECK(t.flagged == 5);                   // exactly the dr = 0 points, flagged by the perturbed run
  CHECK(t.screened_out >= t.points - 10);  // and almost every other point needs no perturbed run
}

TEST_CASE("screened conditioning flags equal the perturbed run's at every horizon of a mission catalogue", "[trust]") {
  const Tally t = compare_screening(spec_of("tests/data/mission-catalogue.json"), 1);
  CHECK(t.points == 12);
  CHECK(t.screened_out >= 1);
}

TEST_CASE("a loop that does not track the decision margin always gets the perturbed run", "[trust]") {
  CatalogueSpec spec = spec_of("tests/data/small-catalogue.json");
  spec.options.integrator = IntegratorKind::cvode;
  const Result r = run_trajectory(spec.problem(0, 0), spec.options);
  CHECK(std::isnan(r.decision_margin));
  CatalogueSpec full = spec;
  full.screen_conditioning = false;
  // With CVODE the perturbed run is made (and its flag taken) at a well-conditioned point too.
  CHECK(same_bits(compute_values(spec, 0, 0), compute_values(full, 0, 0)));
}

TEST_CASE("err_est is twice the difference from the tighter run, at least 1000 tol for adaptive integrators",
          "[trust]") {
  const CatalogueSpec spec = spec_of("tests/data/mission-catalogue.json");  // tol 1e-10, horizons
  const RecordLayout layout = spec.layout();
  bool floor_seen = false;
  for (std::size_t c = 0; c < spec.n_config(); ++c)
    for (std::size_t b = 0; b < spec.n_band(); ++b) {
      const Problem p = spec.problem(c, b);
      const Result r = run_trajectory(p, spec.options);
      Options tight = spec.options;
      tight.tol = spec.options.tol / 100.0;
      tight.max_steps *= 4;
      const Result t = run_trajectory(p, tight);
      const PointValues v = compute_values(spec, c, b);
      for (std::size_t h = 0; h <= layout.horizons; ++h) {
        const double a = h == 0 ? r.actband : r.horizons[h - 1].actband;
        const double at = h == 0 ? t.actband : t.horizons[h - 1].actband;
        const double d = std::fabs(a - at) / std::fabs(at);
        const double expected = std::fmax(2.0 * d, 1000.0 * 1e-10);
        const double got = v[h == 0 ? kErrEst : layout.horizon_offset(h - 1) + kErrEst];
        INFO("configuration " << c << ", band " << b << ", horizon " << h);
        CHECK(got == expected);
        floor_seen = floor_seen || 2.0 * d < 1e-7;
      }
    }
  CHECK(floor_seen);  // the floor decides somewhere on this grid
  // Fixed steps: no tolerance, no floor; the difference decides.
  Options rk4 = spec.options;
  rk4.integrator = IntegratorKind::rk4;
  const double x = 1.0 + 1e-12;
  CHECK(error_bound(rk4, 1.0, x) == 2.0 * (std::fabs(1.0 - x) / x));
  CHECK(error_bound(spec.options, 1.0, x) == 1000.0 * 1e-10);
  CHECK(error_bound(spec.options, 1.0, 1.1) == 2.0 * (std::fabs(1.0 - 1.1) / 1.1));
}

TEST_CASE("the perturbed run cut at the last ok horizon gives the flags of the full-length one", "[trust]") {
  // tests/data/mission-catalogue.json: dry mass 0.5, so some points run dry before their last
  // horizon; their perturbed run stops at the last horizon that is ok.
  const CatalogueSpec spec = spec_of("tests/data/mission-catalogue.json");
  const RecordLayout layout = spec.layout();
  int cut = 0;
  for (std::size_t c = 0; c < spec.n_config(); ++c)
    for (std::size_t b = 0; b < spec.n_band(); ++b) {
      const Problem p = spec.problem(c, b);
      const Result r = run_trajectory(p, spec.options);
      Problem pert = p;
      pert.r_perturbation = 1e-12;
      const Result full = run_trajectory(pert, spec.options);  // to the end, every horizon
      const PointValues v = compute_values(spec, c, b);
      cut += r.status != Status::ok && r.horizons.front().status == Status::ok;
      for (std::size_t h = 0; h < layout.horizons; ++h) {
        const HorizonResult &x = r.horizons[h], &y = full.horizons[h];
        if (x.status != Status::ok) continue;
        const bool flagged = std::fabs(y.actband - x.actband) / x.actband > 1e-6 || y.status != x.status;
        INFO("configuration " << c << ", band " << b << ", horizon " << h);
        CHECK(v[layout.horizon_offset(h) + kStatus] == static_cast<double>(flagged ? kIllConditioned : kOk));
      }
    }
  CHECK(cut > 0);  // the cut happens on this grid
}
