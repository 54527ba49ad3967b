// tests/test_cvode.cpp: the CVODE integrator against the Runge-Kutta ones on the same hybrid law.
#include <catch2/catch.hpp>

#include <cmath>

#include "orbmaint/io/leo/cvode_sliding.hpp"
#include "orbmaint/leo/simulate.hpp"

using namespace orbmaint::leo;

namespace {

Problem configuration(double td, double alpha_deg) {
  Problem p;  // B_bar 2.403901513e4 (B 150), p_bar 0.7902309754 (Isp 1000), the sample's DLTRBR/ETHBR
  p.sc.td = td;
  p.sc.alpha_deg = alpha_deg;
  p.orbits = 50.0;
  return p;
}

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

}  // namespace

TEST_CASE("CVODE Adams and BDF agree with RK4-with-events and Dormand-Prince, events included", "[cvode]") {
  // Sample configuration 234 (T/D 75) and a high-thrust one (T/D 500), alpha 70 and 0.
  for (double td : {75.0, 500.0}) {
    for (double alpha : {70.0, 0.0}) {
      const Problem p = configuration(td, alpha);
      Options ref;
      ref.integrator = IntegratorKind::rk4;
      ref.steps_per_orbit = 4000;  // converged to ~1e-11 (tests/test_sliding.cpp, BENCHMARKS.md)
      const Result r = simulate(p, ref);
      Options adaptive;
      adaptive.integrator = IntegratorKind::dopri5;
      adaptive.tol = 1e-13;  // the adaptive Runge-Kutta: within ~1e-9 of the RK4 reference here
      const Result dp = simulate(p, adaptive);
      for (IntegratorKind k : {IntegratorKind::cvode, IntegratorKind::cvode_bdf}) {
        Options o;
        o.integrator = k;
        o.tol = 1e-14;  // BENCHMARKS.md section 1: CVODE needs rtol = atol = 1e-14 to reach 1e-8
        const Result c = run_trajectory(p, o);
        INFO("T/D " << td << ", alpha " << alpha << ", " << to_string(k) << ": ACTBAND " << c.actband << " vs "
                    << r.actband << ", fuel " << c.fuel << " vs " << r.fuel);
        CHECK(c.status == Status::ok);
        // The RK4 reference agrees with dopri5 at tol 1e-14 to ~1e-10. CVODE Adams at 1e-14 reaches
        // 1e-8 (BENCHMARKS.md section 1); BDF, lower order, was measured at 1.6e-8 at alpha 0: allowed 3e-8.
        const double bound = k == IntegratorKind::cvode ? 1e-8 : 3e-8;
        CHECK(rel(c.actband, r.actband) <= bound);
        CHECK(rel(c.fuel, r.fuel) <= bound);
        CHECK(c.burns == r.burns);
        CHECK(c.slides == r.slides);
        // And against the adaptive Runge-Kutta, on the same footing.
        CHECK(rel(c.actband, dp.actband) <= bound + 2e-9);
        CHECK(rel(c.fuel, dp.fuel) <= bound + 2e-9);
        CHECK(c.burns == dp.burns);
        CHECK(c.slides == dp.slides);
        CHECK(c.rhs_evals > c.steps);
      }
    }
  }
}

TEST_CASE("CVODE is selectable wherever an integrator is, and fails loudly on bad tolerances", "[cvode]") {
  Options o;
  REQUIRE(parse_integrator("cvode", o.integrator));
  CHECK(o.integrator == IntegratorKind::cvode);
  REQUIRE(parse_integrator("cvode-bdf", o.integrator));
  CHECK_FALSE(parse_integrator("cvodes", o.integrator));
  o.tol = 0.0;
  CHECK_THROWS_WITH(run_trajectory(configuration(75, 70), o), "tol: must be in [1e-15, 1e-2]");
  // The core's header-only simulate() cannot reach SUNDIALS and says so.
  o.tol = 1e-10;
  CHECK_THROWS_WITH(simulate(configuration(75, 70), o),
                    "simulate: integrator cvode-bdf needs the compiled library (orbmaint::leo::run_trajectory)");
}

TEST_CASE("CVODE writes the same series columns at the same times", "[cvode]") {
  Problem p = configuration(75, 70);
  p.orbits = 5;
  Options o;
  o.integrator = IntegratorKind::cvode;
  o.tol = 1e-12;
  o.print_interval = 0.5;
  const Result c = run_trajectory(p, o);
  o.integrator = IntegratorKind::dopri5;
  const Result d = run_trajectory(p, o);
  REQUIRE(c.series.size() == 10);
  REQUIRE(d.series.size() == 10);
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    CHECK(c.series[i].orbit == d.series[i].orbit);
    // Both at tol 1e-12 carry ~1e-9 of global error in r after a few orbits.
    CHECK(std::fabs(c.series[i].radius - d.series[i].radius) < 1e-8);
    CHECK(std::fabs(c.series[i].fuel - d.series[i].fuel) < 1e-8);
  }
}
