// tests/test_physics.cpp: the model and the integrators on problems with known answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "orbmaint/dopri5.hpp"
#include "orbmaint/leo/model.hpp"
#include "orbmaint/rk4.hpp"
#include "orbmaint/root.hpp"

using namespace orbmaint;
using namespace orbmaint::leo;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Drag-free, thrust-free model: pure two-body motion in the model's own equations.
struct Kepler {
  Spacecraft sc;
  ThrustAxis axis{0.0};
  Kepler() { sc.bbar = HUGE_VAL; }  // rho*v^2/(2*inf) = 0: no drag
  State operator()(const State& x) const { return derivatives(sc, axis, x, drag_at(sc, x), 0.0); }
};

double angular_momentum(const State& x) { return x[kR] * x[kR] * x[kThetadot]; }

// An eccentric start (e ~ 0.1) so the truncation error is not zero by symmetry.
State eccentric_start() { return {1.0, 0.0, 0.0, 1.05, 1.0}; }

template <class Integrator>
State integrate_fixed(Integrator& integ, const State& x0, double t_end) {
  Kepler f;
  integ.start(f, 0.0, x0);
  while (integ.t1() < t_end) integ.step(f, t_end);
  return integ.x1();
}

// Reference end state by RK4 at a step so small that its error is far below what is compared.
State reference(double t_end) {
  Rk4 fine(kTwoPi / 20000.0);
  return integrate_fixed(fine, eccentric_start(), t_end);
}

}  // namespace

TEST_CASE("a circle without drag or thrust keeps r, v, E and h (the thesis's validation)", "[physics]") {
  // Circular start r = 1, thetadot = 1, exactly as the 1994 program starts.
  Kepler f;
  Rk4 rk(kTwoPi / 5000.0);
  const State x0{1.0, 0.0, 0.0, 1.0, 1.0};
  rk.start(f, 0.0, x0);
  const double t_end = 10.0 * kTwoPi;
  double worst_r = 0, worst_e = 0, worst_h = 0;
  while (rk.t1() < t_end) {
    rk.step(f, t_end);
    const State& x = rk.x1();
    worst_r = std::max(worst_r, std::fabs(x[kR] - 1.0));
    worst_e = std::max(worst_e, std::fabs(specific_energy(x) + 0.5));
    worst_h = std::max(worst_h, std::fabs(angular_momentum(x) - 1.0));
  }
  // On the exact circle rdot stays 0 and every RK4 stage sees the same r and thetadot, so the
  // invariants hold to round-off: a few hundred eps after 50 000 steps.
  CHECK(worst_r <= 1000 * kEps);
  CHECK(worst_e <= 1000 * kEps);
  CHECK(worst_h <= 1000 * kEps);
  // Back at the start after whole periods: theta = 10 * 2*pi.
  CHECK(std::fabs(rk.x1()[kTheta] - t_end) <= 1e-9);
}

TEST_CASE("energy and angular momentum are conserved on an eccentric orbit to the method's order", "[physics]") {
  Dopri5 dp(1e-13);
  const State x0 = eccentric_start();
  const State x = integrate_fixed(dp, x0, 20.0 * kTwoPi);
  // Tolerance 1e-13 per step over ~2000 steps: the drift stays well below 1e-10.
  CHECK(std::fabs(specific_energy(x) - specific_energy(x0)) <= 1e-10);
  CHECK(std::fabs(angular_momentum(x) - angular_momentum(x0)) <= 1e-10);
}

TEST_CASE("RK4 global error falls ~16x per halving of the step", "[physics][rk4]") {
  const double t_end = 2.0 * kTwoPi;
  const State ref = reference(t_end);
  double prev = 0.0;
  for (int n : {100, 200, 400, 800}) {
    Rk4 rk(kTwoPi / n);
    const State x = integrate_fixed(rk, eccentric_start(), t_end);
    const double err = std::fabs(x[kR] - ref[kR]) + std::fabs(x[kTheta] - ref[kTheta]);
    if (prev > 0.0) {
      INFO("steps/orbit " << n << ": error ratio " << prev / err);
      CHECK(prev / err > 13.0);
      CHECK(prev / err < 19.0);
    }
    prev = err;
  }
}

TEST_CASE("Dormand-Prince 5(4) tableau is consistent and 5th order", "[physics][dopri5]") {
  using namespace orbmaint::detail::dp5;
  // Row sums equal the nodes, weights sum to one (first-order conditions).
  CHECK(std::fabs(a21 - c2) < 4 * kEps);
  CHECK(std::fabs(a31 + a32 - c3) < 4 * kEps);
  CHECK(std::fabs(a41 + a42 + a43 - c4) < 4 * kEps);
  CHECK(std::fabs(a51 + a52 + a53 + a54 - c5) < 16 * kEps);
  CHECK(std::fabs(a61 + a62 + a63 + a64 + a65 - 1.0) < 16 * kEps);
  CHECK(std::fabs(b1 + b3 + b4 + b5 + b6 - 1.0) < 4 * kEps);
  CHECK(std::fabs(bh1 + bh3 + bh4 + bh5 + bh6 + bh7 - 1.0) < 4 * kEps);
  // Dense-output weights at s = 1 must reproduce the step: their sum is zero.
  CHECK(std::fabs(d1 + d3 + d4 + d5 + d6 + d7) < 16 * kEps);
  // Quadrature conditions sum b_i c_i^(k-1) = 1/k, k = 1..5: order 5 on y' = t^(k-1).
  const double c[7] = {0, c2, c3, c4, c5, 1, 1};
  const double b[7] = {b1, 0, b3, b4, b5, b6, 0};
  for (int k = 1; k <= 5; ++k) {
    double s = 0;
    for (int i = 0; i < 7; ++i) s += b[i] * std::pow(c[i], k - 1);
    CHECK(std::fabs(s - 1.0 / k) < 16 * kEps);
  }
}

TEST_CASE("Dopri5 dense output is 4th order inside a step and exact at its ends", "[physics][dopri5]") {
  // One step of fixed size h from an eccentric state; compare the interpolant at s = 0.37 with a
  // fine reference. The local interpolation error is O(h^5): about 32x per halving.
  Kepler f;
  double prev = 0.0;
  for (double h : {0.4, 0.2, 0.1, 0.05}) {
    Dopri5 dp(1.0, h, h);  // loose tol, first step h: accepted at exactly h
    dp.start(f, 0.0, eccentric_start());
    dp.step(f, 10.0);
    REQUIRE(dp.t1() == h);
    const double tm = 0.37 * h;
    const State xm = dp.dense(tm);
    Rk4 fine(tm / 2000.0);
    const State ref = integrate_fixed(fine, eccentric_start(), tm);
    const double err = std::fabs(xm[kR] - ref[kR]) + std::fabs(xm[kRdot] - ref[kRdot]);
    if (prev > 0.0) {
      INFO("h " << h << ": dense error ratio " << prev / err);
      CHECK(prev / err > 24.0);
    }
    prev = err;
    const State end = dp.dense(h);
    CHECK(std::fabs(end[kR] - dp.x1()[kR]) <= 4 * kEps);
  }
}

TEST_CASE("Dopri5 global error falls with the tolerance", "[physics][dopri5]") {
  const double t_end = 2.0 * kTwoPi;
  const State ref = reference(t_end);
  double prev = HUGE_VAL;
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    Dopri5 dp(tol);
    const State x = integrate_fixed(dp, eccentric_start(), t_end);
    const double err = std::fabs(x[kR] - ref[kR]) + std::fabs(x[kTheta] - ref[kTheta]);
    INFO("tol " << tol << ": error " << err);
    CHECK(err < prev / 10.0);
    CHECK(err < 1000.0 * tol);
    prev = err;
  }
}

TEST_CASE("root location lands on known roots, post side, including the bracket ends", "[events]") {
  auto is_up = [](double g) { return g >= 0.0; };
  auto is_up_strict = [](double g) { return g > 0.0; };
  auto g = [](double t) { return std::sin(t); };
  SECTION("interior roots: sin falls through pi and rises through 2 pi") {
    const Bracket down = locate_root(
        g, [](double v) { return v <= 0.0; }, 2.5, g(2.5), 3.5, g(3.5));
    CHECK(std::fabs(down.post - kPi) <= 8 * kEps * kPi);
    CHECK(g(down.post) <= 0.0);
    CHECK(g(down.pre) > 0.0);
    const Bracket up = locate_root(g, is_up, 5.5, g(5.5), 7.0, g(7.0));
    CHECK(std::fabs(up.post - 2 * kPi) <= 8 * kEps * kPi);
    CHECK(g(up.post) >= 0.0);
  }
  SECTION("root exactly at the end of the bracket (a step boundary)") {
    auto lin = [](double t) { return t - 1.0; };
    const Bracket b = locate_root(lin, is_up, 0.0, -1.0, 1.0, 0.0);
    CHECK(b.post <= 1.0);
    CHECK(lin(b.post) >= 0.0);
    CHECK(b.post == 1.0);
  }
  SECTION("few iterations, also where g is exactly zero beyond the root or only round-off near it") {
    // g = 0 on the whole post side: the secant always lands on the end, so the search falls back
    // to bisection, at most two trials per halving of the bracket (3 down to 8 ulps: 51 halvings).
    auto plateau = [](double t) { return t < 1.0 ? 1.0 - t : 0.0; };
    const Bracket p = locate_root(
        plateau, [](double v) { return v <= 0.0; }, 0.0, 1.0, 3.0, 0.0);
    CHECK(p.post >= 1.0);
    CHECK(p.post - 1.0 <= 8 * kEps);
    CHECK(p.iterations <= 2 * 51 + 2);
    // A root of a function quantised to 1e-16 steps (as E - E_th is near its root): zero on a
    // stretch 1e-11 wide, whose end is wanted to 8 ulps.
    auto noisy = [](double t) { return std::round((2.0 - t) * 1e-5 / 1e-16) * 1e-16; };
    const Bracket n = locate_root(
        noisy, [](double v) { return v <= 0.0; }, 1.5, noisy(1.5), 2.5, noisy(2.5));
    CHECK(noisy(n.post) <= 0.0);
    CHECK(noisy(n.pre) > 0.0);
    CHECK(n.post - n.pre <= 8 * kEps * 2.0);
    CHECK(n.iterations <= 2 * 51 + 2);
    const Bracket s = locate_root(
        g, [](double v) { return v <= 0.0; }, 2.5, g(2.5), 3.5, g(3.5));
    CHECK(s.iterations <= 6);  // a smooth root: the secant converges, one probe closes the bracket
    // A width tolerance ends the search early.
    const Bracket w = locate_root(
        g, [](double v) { return v <= 0.0; }, 2.5, g(2.5), 3.5, g(3.5), 1e-9);
    CHECK(w.post - w.pre <= 1e-9);
    CHECK(std::fabs(w.post - kPi) <= 1e-9);
    CHECK(w.iterations <= s.iterations);
  }
  SECTION("strict crossing never lands on zero") {
    auto lin = [](double t) { return t - 0.5; };
    const Bracket b = locate_root(lin, is_up_strict, 0.0, -0.5, 1.0, 0.5);
    CHECK(lin(b.post) > 0.0);
    CHECK(b.post - 0.5 <= 4 * kEps);
  }
  SECTION("dense output and root location on a harmonic oscillator find rdot = 0 at pi/2") {
    // x'' = -x in components (r, rdot): rdot = cos(t) vanishes at pi/2.
    auto osc = [](const State& x) { return State{x[1], -x[0], 0.0, 0.0, 0.0}; };
    for (int which = 0; which < 2; ++which) {
      double t_root = 0.0;
      auto find = [&](auto& integ) {
        integ.start(osc, 0.0, State{0.0, 1.0, 0.0, 0.0, 0.0});
        while (true) {
          integ.step(osc, 10.0);
          const double ga = integ.dense(integ.t0())[1], gb = integ.x1()[1];
          if (ga > 0.0 && gb <= 0.0) {
            auto rd = [&](double t) { return integ.dense(t)[1]; };
            t_root = locate_root(
                         rd, [](double v) { return v <= 0.0; }, integ.t0(), ga, integ.t1(), gb)
                         .post;
            return;
          }
        }
      };
      if (which == 0) {
        Rk4 rk(0.01);
        find(rk);
        CHECK(std::fabs(t_root - kPi / 2) <= 1e-9);  // Hermite cubic: O(h^4) = 1e-8 * const
      } else {
        Dopri5 dp(1e-12);
        find(dp);
        CHECK(std::fabs(t_root - kPi / 2) <= 1e-10);
      }
    }
  }
}
