// tests/test_sliding.cpp: the continuous-time law, integrated two independent ways, and its limits.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "orbmaint/leo/simulate.hpp"

using namespace orbmaint;
using namespace orbmaint::leo;

namespace {

// The Appendix D sample (configuration 234, DLTRBR and ETHBR of docs/legacy-1994.md section 4), 50 orbits.
Problem sample(double alpha_deg) {
  Problem p;
  p.sc.alpha_deg = alpha_deg;
  p.orbits = 50.0;
  return p;
}

Result run(const Problem& p, IntegratorKind k, double tol_or_steps) {
  Options o;
  o.integrator = k;
  if (k == IntegratorKind::dopri5) o.tol = tol_or_steps;
  else o.steps_per_orbit = tol_or_steps;
  return simulate(p, o);
}

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// x with only the components C kept, the others NaN (a read of one shows in the result).
State only(const State& x, orbmaint::leo::detail::Components c) {
  State y;
  for (std::size_t i = 0; i < kStateSize; ++i) y[i] = (c >> i) & 1u ? x[i] : std::numeric_limits<double>::quiet_NaN();
  return y;
}

// The dense_components<C>(t) entries of C against dense(t), bit for bit.
template <orbmaint::leo::detail::Components C>
void check_components(const TaylorLeo& t, double at) {
  const State part = t.dense_components<C>(at), whole = t.dense(at);
  for (std::size_t i = 0; i < kStateSize; ++i)
    if ((C >> i) & 1u) {
      INFO("components " << C << ", component " << i << ", t " << at);
      CHECK(bits(part[i]) == bits(whole[i]));
    }
}

}  // namespace

TEST_CASE("RK4 with events and adaptive Dormand-Prince agree on ACTBAND and fuel to 1e-9", "[sliding]") {
  for (double alpha : {70.0, 0.0}) {
    const Problem p = sample(alpha);
    const Result rk = run(p, IntegratorKind::rk4, 4000);  // RK4 error at 4000 steps/orbit ~1e-13 here
    const Result dp = run(p, IntegratorKind::dopri5, 1e-14);
    INFO("alpha " << alpha << ": ACTBAND rk4 " << rk.actband << " dopri5 " << dp.actband << ", fuel rk4 " << rk.fuel
                  << " dopri5 " << dp.fuel);
    CHECK(rk.status == Status::ok);
    CHECK(dp.status == Status::ok);
    CHECK(rel(dp.actband, rk.actband) <= 1e-9);
    CHECK(rel(dp.fuel, rk.fuel) <= 1e-9);
    // Same switch sequence: no missed and no spurious events.
    CHECK(dp.burns == rk.burns);
    CHECK(dp.slides == rk.slides);
    CHECK(rel(dp.thrust_time, rk.thrust_time) <= 1e-7);
  }
}

TEST_CASE("the Taylor-series integrator agrees with RK4-with-events to 1e-9, events included", "[sliding][taylor]") {
  for (double alpha : {70.0, 0.0}) {
    const Problem p = sample(alpha);
    const Result rk = run(p, IntegratorKind::rk4, 4000);
    for (double tol : {1e-12, 1e-14}) {
      Options o;
      o.integrator = IntegratorKind::taylor;
      o.tol = tol;
      const Result ty = simulate(p, o);
      INFO("alpha " << alpha << ", tol " << tol << ": ACTBAND taylor " << ty.actband << " rk4 " << rk.actband);
      CHECK(ty.status == Status::ok);
      CHECK(rel(ty.actband, rk.actband) <= 1e-9);
      CHECK(rel(ty.fuel, rk.fuel) <= 1e-9);
      CHECK(ty.burns == rk.burns);
      CHECK(ty.slides == rk.slides);
    }
  }
}

TEST_CASE("Taylor coefficients reproduce the equations of motion", "[sliding][taylor]") {
  // The first-order coefficients are the right-hand side; the polynomial at 0 is the state.
  for (Mode mode : {Mode::coast, Mode::burn, Mode::slide}) {
    const Problem p = sample(70.0);
    const Options o;
    const orbmaint::leo::detail::HybridLeo sys(p, o);
    TaylorLeo t(1e-12);
    t.bind(sys);
    t.set_mode(mode);
    const State x0{1.0005, 2e-4, 0.3, 0.9991, 0.98};
    auto f = [&](const State& x) { return sys.rhs(mode, x); };
    t.start(f, 0.0, x0);
    t.step(f, 1e-3);
    const State d = sys.rhs(mode, x0);
    const double h = t.t1();
    // x(h) against the RK4 solution of the same mode over the same (tiny) interval.
    Rk4 rk(h / 16);
    rk.start(f, 0.0, x0);
    while (rk.t1() < h) rk.step(f, h);
    for (std::size_t i = 0; i < kStateSize; ++i) {
      CHECK(t.dense(0.0)[i] == x0[i]);
      CHECK(std::fabs(t.x1()[i] - rk.x1()[i]) <= 1e-14 * (1 + std::fabs(x0[i])));
      // The slope of the polynomial at 0, by a centred difference, is the right-hand side.
      const double eps = 1e-6 * h;
      CHECK(std::fabs((t.dense(eps)[i] - t.dense(-eps)[i]) / (2 * eps) - d[i]) <= 1e-7 * (1 + std::fabs(d[i])));
    }
  }
}

TEST_CASE("a full Taylor step matches a fine RK4 solution in every mode, so every order is right",
          "[sliding][taylor]") {
  // At h of a quarter orbit the high-order terms matter (c_j h^j ~ 1e-12 at j ~ 15); an error in
  // any recurrence would show far above the 1e-11 allowed here. RK4 at 2^14 steps over the same
  // interval is accurate to ~1e-14 (16x per halving, test_physics).
  for (Mode mode : {Mode::coast, Mode::burn, Mode::slide}) {
    for (double alpha : {70.0, 0.0}) {
      const Problem p = sample(alpha);
      const Options o;
      const orbmaint::leo::detail::HybridLeo sys(p, o);
      TaylorLeo t(1e-14, kTwoPi / 4.0);
      t.bind(sys);
      t.set_mode(mode);
      const State x0{1.0021, 1.5e-3, 0.3, 0.9957, 0.97};
      auto f = [&](const State& x) { return sys.rhs(mode, x); };
      t.start(f, 0.0, x0);
      t.step(f, 10.0);
      const double h = t.t1();
      INFO(to_string(mode) << ", alpha " << alpha << ", h " << h);
      REQUIRE(h > 0.05);
      Rk4 rk(h / 16384);
      rk.start(f, 0.0, x0);
      while (rk.t1() < 0.5 * h) rk.step(f, 0.5 * h);
      const State mid = rk.x1();
      while (rk.t1() < h) rk.step(f, h);
      for (std::size_t i = 0; i < kStateSize; ++i) {
        INFO("component " << i);
        CHECK(std::fabs(t.x1()[i] - rk.x1()[i]) <= 1e-11 * (1 + std::fabs(x0[i])));
        CHECK(std::fabs(t.dense(0.5 * h)[i] - mid[i]) <= 1e-11 * (1 + std::fabs(x0[i])));
      }
    }
  }
}

TEST_CASE("a step hint lowers the Taylor order, not the accuracy", "[sliding][taylor]") {
  const Problem p = sample(70.0);
  const Options o;
  const orbmaint::leo::detail::HybridLeo sys(p, o);
  const State x0{1.0021, 1.5e-3, 0.3, 0.9957, 0.97};
  for (Mode mode : {Mode::coast, Mode::burn, Mode::slide}) {
    auto f = [&](const State& x) { return sys.rhs(mode, x); };
    TaylorLeo full(1e-12, kTwoPi / 4.0), hinted(1e-12, kTwoPi / 4.0);
    for (TaylorLeo* t : {&full, &hinted}) {
      t->bind(sys);
      t->set_mode(mode);
      t->start(f, 0.0, x0);
    }
    hinted.set_step_hint(0.02 * kTwoPi);
    full.step(f, 10.0);
    hinted.step(f, 10.0);
    INFO(to_string(mode) << ": hinted step " << hinted.t1() << ", " << hinted.rhs_evals() << " evaluations");
    CHECK(hinted.rhs_evals() < full.rhs_evals());  // a lower order
    CHECK(hinted.t1() >= 0.9 * 0.02 * kTwoPi);     // still covers (0.9 of) the hinted length
    CHECK(hinted.t1() < full.t1());
    // Against fine RK4 over the hinted step: the tolerance holds.
    Rk4 rk(hinted.t1() / 4096);
    rk.start(f, 0.0, x0);
    while (rk.t1() < hinted.t1()) rk.step(f, hinted.t1());
    for (std::size_t i = 0; i < kStateSize; ++i)
      CHECK(std::fabs(hinted.x1()[i] - rk.x1()[i]) <= 1e-12 * (1 + std::fabs(x0[i])));
    // The next step has no hint: the full order again.
    const long before = hinted.rhs_evals();
    hinted.step(f, 10.0);
    CHECK(hinted.rhs_evals() - before == full.rhs_evals());
  }
}

TEST_CASE("switch counts do not depend on the step size or the tolerance", "[sliding][events]") {
  const Problem p = sample(70.0);
  const Result ref = run(p, IntegratorKind::rk4, 2000);
  REQUIRE(ref.burns > 10);
  for (double n : {500.0, 1000.0, 8000.0}) {
    const Result r = run(p, IntegratorKind::rk4, n);
    CHECK(r.burns == ref.burns);
    CHECK(r.slides == ref.slides);
  }
  for (double tol : {1e-9, 1e-11, 1e-13}) {
    const Result r = run(p, IntegratorKind::dopri5, tol);
    INFO("tol " << tol);
    CHECK(r.burns == ref.burns);
    CHECK(r.slides == ref.slides);
  }
}

TEST_CASE("thrusting arcs are ordered, disjoint and add up to the thrust time", "[sliding]") {
  const Result r = run(sample(70.0), IntegratorKind::dopri5, 1e-12);
  REQUIRE(!r.arcs.empty());
  double total = 0.0, slide = 0.0, last_end = 0.0;
  long burns = 0;
  for (const ThrustArc& a : r.arcs) {
    CHECK(a.t_begin >= last_end);
    CHECK(a.t_end >= a.t_begin);
    total += a.t_end - a.t_begin;
    if (a.slide) slide += a.t_end - a.t_begin;
    else ++burns;
    last_end = a.t_end;
  }
  CHECK(std::fabs(total - r.thrust_time) <= 1e-12 * r.t_end);
  CHECK(std::fabs(slide - r.slide_time) <= 1e-12 * r.t_end);
  CHECK(burns >= r.burns);
}

TEST_CASE("the 1994 step-wise law approaches the sliding law at first order as STEP shrinks", "[sliding][legacy]") {
  // docs/control-law.md section 2: the fixed-step rule converges to the sliding limit only at first order, and
  // not smoothly: the chattering's phase makes the error oscillate inside an O(h) envelope. Measured
  // here (alpha 0 and 70): |relative ACTBAND error| * steps_per_orbit stays between 0.01 and 1.3
  // from 500 to 100 000 steps per orbit. The test checks that envelope, and that the error does
  // shrink: 100 000 steps per orbit are at least 30x closer than 500.
  for (double alpha : {0.0, 70.0}) {
    const Problem p = sample(alpha);
    const Result exact = run(p, IntegratorKind::rk4, 4000);
    double err_coarse = 0.0;
    for (double n : {500.0, 5000.0, 20000.0, 100000.0}) {
      Options o;
      o.law = Law::legacy;
      o.steps_per_orbit = n;
      const Result lg = simulate(p, o);
      const double err = rel(lg.actband, exact.actband);
      INFO("alpha " << alpha << ", " << n << " steps/orbit: legacy ACTBAND " << lg.actband << " relative error "
                    << err);
      CHECK(err * n <= 2.0);
      if (n == 500.0) err_coarse = err;
      if (n == 100000.0) CHECK(err < err_coarse / 30.0);
    }
  }
}

TEST_CASE("degenerate control settings end with a status instead of hanging", "[sliding][budget]") {
  SECTION("TD below 1: the thrust cannot beat drag and the orbit decays") {
    Problem p = sample(70.0);
    p.sc.td = 0.5;
    const Result r = run(p, IntegratorKind::dopri5, 1e-10);
    CHECK(r.status == Status::decayed);
    CHECK(r.t_end < kTwoPi * p.orbits);
    CHECK(r.r_min <= Options{}.decay_floor);
  }
  SECTION("dr = 0 with a small event budget") {
    Problem p = sample(70.0);
    p.dr = 0.0;
    p.eth = -0.5;
    Options o;
    o.max_events = 50;
    const Result r = simulate(p, o);
    CHECK(r.status == Status::budget_exhausted);
    CHECK(r.events >= 50);
  }
  SECTION("a step budget stops the legacy law too") {
    Options o;
    o.law = Law::legacy;
    o.max_steps = 1000;
    const Result r = simulate(sample(70.0), o);
    CHECK(r.status == Status::budget_exhausted);
    CHECK(r.steps == 1000);
  }
}

TEST_CASE("a first threshold crossing inside the very first step is found", "[sliding][events]") {
  // dr so small that r reaches r_th within the first RK4 step (drag decay ~1e-4 per orbit).
  Problem p = sample(70.0);
  p.dr = 1e-12;
  p.eth = -1.0 / (2.0 * (1.0 + p.dr));
  p.orbits = 2.0;
  const Result rk = run(p, IntegratorKind::rk4, 1000);
  const Result dp = run(p, IntegratorKind::dopri5, 1e-13);
  CHECK(rk.burns >= 1);
  CHECK(dp.burns == rk.burns);
  CHECK(dp.slides == rk.slides);
  REQUIRE(!rk.arcs.empty());
  REQUIRE(!dp.arcs.empty());
  // Both find the crossing inside the first RK4 step. Its time is ill-conditioned (rdot ~ 0 at the
  // start: a 1e-16 change in r moves it by ~1e-7), and dr ~ 0 is ill-conditioned (docs/control-law.md
  // section 3), so the two agree on the switch sequence and on the first time only to 1e-6.
  CHECK(rk.arcs.front().t_begin < kTwoPi / 1000.0);
  CHECK(dp.arcs.front().t_begin < kTwoPi / 1000.0);
  CHECK(std::fabs(dp.arcs.front().t_begin - rk.arcs.front().t_begin) <= 1e-6);
}

TEST_CASE("each switch reads only the components it lists, with the bits of switches()", "[sliding][events]") {
  namespace d = orbmaint::leo::detail;
  const Problem p = sample(70.0);
  const Options o;
  const d::HybridLeo sys(p, o);
  // About the start, near r_th and E_th, and with the propellant partly spent.
  for (const State& x : {State{1.0, 0.0, 0.0, 1.0, 1.0}, State{1.0021, 1.5e-3, 0.3, 0.9957, 0.97},
                         State{0.99897, -2e-4, 2.0, 1.0016, 0.61}}) {
    const d::Values g = sys.switches(x), g_no_sat = sys.switches(x, false);
    for (int sw = 0; sw < d::kSwCount; ++sw) {
      INFO("switch " << sw);
      CHECK(bits(sys.switch_value(sw, only(x, d::kSwitchReads[sw]))) == bits(g[sw]));
      if (sw != d::kSwSaturation) CHECK(bits(g_no_sat[sw]) == bits(g[sw]));
      CHECK((d::kSwitchReads[sw] & d::kAnySwitchReads) == d::kSwitchReads[sw]);
    }
    CHECK(g_no_sat[d::kSwSaturation] == 0.0);
  }
}

TEST_CASE("Taylor dense output evaluated for some components has the bits of the whole", "[sliding][taylor]") {
  namespace d = orbmaint::leo::detail;
  const Problem p = sample(70.0);
  const Options o;
  const d::HybridLeo sys(p, o);
  const State x0{1.0021, 1.5e-3, 0.3, 0.9957, 0.97};
  for (Mode mode : {Mode::coast, Mode::burn, Mode::slide}) {
    for (double hint : {0.0, 0.05}) {  // the full order, and a lower one
      auto f = [&](const State& x) { return sys.rhs(mode, x); };
      TaylorLeo t(1e-12, kTwoPi / 4.0);
      t.bind(sys);
      t.set_mode(mode);
      t.start(f, 0.0, x0);
      t.set_step_hint(hint);
      t.step(f, 10.0);
      INFO(to_string(mode) << ", hint " << hint << ", step " << t.t1());
      for (double s : {0.0, 0.1, 0.25, 1.0 / 3.0, 0.5, 0.75, 0.999, 1.0}) {
        const double at = t.t0() + s * (t.t1() - t.t0());
        check_components<d::component(kR)>(t, at);
        check_components<d::component(kRdot)>(t, at);
        check_components<d::component(kMass)>(t, at);
        check_components<d::kSwitchReads[d::kSwEnergy]>(t, at);
        check_components<d::kAnySwitchReads>(t, at);
        check_components<d::kAllComponents>(t, at);
      }
    }
  }
}
