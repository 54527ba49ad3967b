// tests/test_mission.cpp: runs longer than the thesis's 50 orbits: the propellant limit, several
// horizons from one trajectory, and the settled band.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "orbmaint/io/leo/cvode_sliding.hpp"
#include "orbmaint/leo/simulate.hpp"

using namespace orbmaint;
using namespace orbmaint::leo;

namespace {

constexpr double kRbKm = 6638.137;

// Appendix D spacecraft (configuration 234) at an ordered band.
Problem sample_at(double band_km, double orbits) {
  Problem p;
  const BandControl c = control_for_band_km(band_km, kRbKm);
  p.dr = c.dr;
  p.eth = c.eth;
  p.orbits = orbits;
  return p;
}

// Configuration 111 of Table 1's grid: T/D 50, B 50 kg/m^2, Isp 100 s, the ordered band 30 km. It
// burns 80 % of its mass in 100 orbits.
Problem config111(double orbits) {
  Problem p = sample_at(30.0, orbits);
  p.sc.td = 50.0;
  p.sc.bbar = 2.403901513e4 * 50.0 / 150.0;
  p.sc.pbar = 0.7902309754 * 1000.0 / 100.0;
  return p;
}

Options with(IntegratorKind k) {
  Options o;
  o.integrator = k;
  return o;
}

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

bool all_finite(const Result& r) {
  for (double v : {r.actband, r.r_min, r.r_max, r.fuel, r.t_end, r.thrust_time})
    if (!std::isfinite(v)) return false;
  for (double v : r.final_state)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

TEST_CASE("without a dry mass the propellant runs out as an event, never through m -> 0", "[mission][propellant]") {
  // Before the limit existed this run integrated towards m = 0 until the step budget ran out.
  const Problem p = config111(300.0);
  double first = 0.0;
  for (IntegratorKind k : {IntegratorKind::taylor, IntegratorKind::dopri5, IntegratorKind::cvode,
                           IntegratorKind::cvode_bdf, IntegratorKind::rk4}) {
    const Result r = run_trajectory(p, with(k));
    const bool fixed = k == IntegratorKind::rk4;  // 5000 steps per orbit, far less accurate near m -> 0
    INFO(to_string(k) << ": status " << to_string(r.status) << ", exhausted at orbit " << r.exhausted_orbit << ", "
                      << r.steps << " steps");
    CHECK(r.status == Status::propellant_exhausted);
    CHECK(all_finite(r));
    CHECK(r.steps < (fixed ? 5000L * 300 : 100000L));  // a normal run's work, not the budget
    // The thruster stopped at the limit: the mass left is kNoDryMassLimit of m0, to the location's accuracy.
    CHECK(std::fabs(r.final_state[kMass] - kNoDryMassLimit * p.m0) <= 1e-12);
    REQUIRE(std::isfinite(r.exhausted_orbit));
    CHECK(r.exhausted_orbit > 100.0);
    CHECK(r.exhausted_orbit < 300.0);
    if (first == 0.0) first = r.exhausted_orbit;
    CHECK(rel(r.exhausted_orbit, first) <= (fixed ? 1e-5 : 1e-6));  // the integrators agree on when
    // No thrust after the event: every arc ends at or before it.
    for (const ThrustArc& a : r.arcs) CHECK(a.t_end <= r.exhausted_orbit * kTwoPi * (1 + 1e-15));
  }
}

TEST_CASE("a dry mass is reached at the orbit where a run without it has burnt that much", "[mission][propellant]") {
  Problem p = config111(300.0);
  p.dry_mass = 0.5;
  const Result r = simulate(p, with(IntegratorKind::taylor));
  REQUIRE(r.status == Status::propellant_exhausted);
  CHECK(std::fabs(r.fuel - 0.5) <= 1e-12);
  CHECK(all_finite(r));
  // Independently of the event: runs without a dry mass that stop just before and just after that
  // orbit have burnt less and more than 0.5 m_b.
  Problem before = config111(r.exhausted_orbit - 1e-3), after = config111(r.exhausted_orbit + 1e-3);
  CHECK(simulate(before, with(IntegratorKind::taylor)).fuel < 0.5);
  CHECK(simulate(after, with(IntegratorKind::taylor)).fuel > 0.5);
  // After it the run coasts on: here it decays to the floor, and the status stays propellant_exhausted.
  CHECK(r.final_state[kR] < 0.985 + 1e-9);
  CHECK(r.t_end > r.exhausted_orbit * kTwoPi);
  // The CVODE loop handles it through the same run object.
  const Result cv = run_trajectory(p, with(IntegratorKind::cvode));
  CHECK(cv.status == Status::propellant_exhausted);
  CHECK(rel(cv.exhausted_orbit, r.exhausted_orbit) <= 1e-6);
  CHECK(std::fabs(cv.fuel - 0.5) <= 1e-9);
}

TEST_CASE("a dry mass never reached changes nothing", "[mission][propellant]") {
  Problem p = sample_at(13.75, 50.0);
  const Result plain = simulate(p, with(IntegratorKind::taylor));
  p.dry_mass = 0.5;  // the run burns about 0.02 m_b
  const Result dry = simulate(p, with(IntegratorKind::taylor));
  CHECK(dry.status == Status::ok);
  CHECK(dry.actband == plain.actband);
  CHECK(dry.fuel == plain.fuel);
  CHECK(std::isnan(dry.exhausted_orbit));
}

TEST_CASE("bad dry masses, horizons and settle windows are refused by name", "[mission][validate]") {
  const Options o;
  for (double dry : {-0.1, std::numeric_limits<double>::quiet_NaN(), 1.0, 1.5}) {
    Problem p;
    p.dry_mass = dry;
    CHECK_THROWS_AS(validate(p, o), InvalidInput);
    try {
      validate(p, o);
    } catch (const InvalidInput& e) {
      CHECK(e.param() == "dry_mass");
    }
  }
  const Problem p;  // 50 orbits
  for (const std::vector<double>& h : {std::vector<double>{100.0, 50.0}, {0.0, 10.0}, {-5.0}, {10.0, 10.0}, {60.0}}) {
    Options bad;
    bad.horizons = h;
    CHECK_THROWS_AS(validate(p, bad), InvalidInput);
  }
  Options bad;
  bad.settle_window = -1.0;
  CHECK_THROWS_AS(validate(p, bad), InvalidInput);
}

TEST_CASE("horizons from one trajectory match separate runs to those lengths", "[mission][horizons]") {
  for (IntegratorKind k : {IntegratorKind::taylor, IntegratorKind::dopri5, IntegratorKind::cvode}) {
    const Problem long_run = sample_at(40.0, 200.0);
    Options o = with(k);
    o.horizons = {50.0, 100.0, 200.0};
    const Result r = run_trajectory(long_run, o);
    REQUIRE(r.horizons.size() == 3);
    double last = 0.0;
    for (const HorizonResult& h : r.horizons) {
      const Result alone = run_trajectory(sample_at(40.0, h.orbits), with(k));
      INFO(to_string(k) << ", horizon " << h.orbits << ": ACTBAND " << h.actband << " alone " << alone.actband);
      // The two runs differ by where their steps end (CVODE: its own error control), at tol 1e-12.
      const double agree = k == IntegratorKind::cvode ? 5e-8 : 1e-8;
      CHECK(rel(h.actband, alone.actband) <= agree);
      CHECK(rel(h.fuel, alone.fuel) <= agree);
      CHECK(h.burns == alone.burns);
      CHECK(h.slides == alone.slides);
      CHECK(h.actband >= last);  // ACTBAND over [0, t] never decreases
      last = h.actband;
    }
    // The 40 km setting keeps 57 km for 50 orbits but not for 100.
    CHECK(r.horizons[0].actband < 0.0087);
    CHECK(r.horizons[1].actband > 0.0140);
    // The last horizon is the run's end.
    CHECK(r.horizons[2].actband == r.actband);
  }
}

TEST_CASE("a horizon after the propellant ran out carries that status", "[mission][horizons]") {
  Problem p = config111(300.0);
  p.dry_mass = 0.5;  // reached near orbit 60
  Options o = with(IntegratorKind::taylor);
  o.horizons = {50.0, 100.0, 300.0};
  const Result r = simulate(p, o);
  REQUIRE(r.horizons.size() == 3);
  CHECK(r.horizons[0].status == Status::ok);
  CHECK(r.horizons[1].status == Status::propellant_exhausted);
  CHECK(r.horizons[2].status == Status::propellant_exhausted);
  CHECK(r.horizons[0].fuel < 0.5);
  CHECK(std::fabs(r.horizons[1].fuel - 0.5) <= 1e-12);
}

TEST_CASE("a band that settles early is found settled, at the band of a much longer run", "[mission][settle]") {
  // Configuration 234 at the 21.9 km ordered band: it keeps about 58 km for good.
  Problem p = sample_at(21.9, 3000.0);
  Options o = with(IntegratorKind::taylor);
  o.settle_window = 300.0;
  o.until_settled = true;
  const Result r = simulate(p, o);
  CHECK(r.settled);
  CHECK(r.settle_orbit < 300.0);
  CHECK(r.t_end / kTwoPi < 700.0);  // stopped once settled, long before the cap
  CHECK(r.t_end / kTwoPi >= r.settle_orbit + 300.0);
  const Result full = simulate(sample_at(21.9, 2000.0), with(IntegratorKind::taylor));
  CHECK(rel(r.settled_actband, full.actband) <= 1e-8);
  CHECK(r.fuel_per_orbit > 0.0);
}

TEST_CASE("a band that grows late is not taken for settled with the default window", "[mission][settle]") {
  // Configuration 234 at the 47.5 km ordered band: flat from about orbit 67 to past orbit 360, then
  // growing until about orbit 660 (to 0.01672 r_b).
  Problem p = sample_at(47.5, 3000.0);
  Options o = with(IntegratorKind::taylor);
  o.until_settled = true;  // the default window, kDefaultSettleWindow
  const Result r = simulate(p, o);
  CHECK(r.settled);
  CHECK(r.settle_orbit > 500.0);
  CHECK(r.settle_orbit < 1000.0);
  const Result full = simulate(sample_at(47.5, 2000.0), with(IntegratorKind::taylor));
  CHECK(rel(r.settled_actband, full.actband) <= 1e-8);
  CHECK(r.settled_actband > 0.0165);
  // A window shorter than the flat stretch is fooled: the criterion is only as good as its window.
  o.settle_window = 200.0;
  const Result fooled = simulate(p, o);
  CHECK(fooled.settled);
  CHECK(fooled.settle_orbit < 100.0);
  CHECK(fooled.settled_actband < 0.0087);
}

TEST_CASE("the propellant lifetime from the settled rate matches the run that spends it", "[mission][settle]") {
  Problem p = sample_at(21.9, 3000.0);
  p.dry_mass = 0.6;
  Options o = with(IntegratorKind::taylor);
  o.settle_window = 300.0;
  o.until_settled = true;
  const Result est = simulate(p, o);
  REQUIRE(est.settled);
  REQUIRE(std::isfinite(est.lifetime_orbits));
  const Result spent = simulate(p, with(IntegratorKind::taylor));  // to 3000 orbits, no settling
  REQUIRE(spent.status == Status::propellant_exhausted);
  INFO("estimated " << est.lifetime_orbits << " orbits, reached at orbit " << spent.exhausted_orbit);
  CHECK(rel(est.lifetime_orbits, spent.exhausted_orbit) <= 0.01);
}
