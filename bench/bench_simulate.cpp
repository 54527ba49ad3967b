// bench/bench_simulate.cpp: cost and accuracy of each integrator on the sample trajectory.
//
// Work versus precision on the Appendix D sample (configuration 234, DLTRBR 0.001035681,
// ETHBR -0.499492695), 50 orbits, alpha 70 and 0 deg: for every method and setting the median
// wall time per trajectory over N runs after one warm-up, the steps and right-hand-side
// evaluations, and the relative ACTBAND and fuel errors against a reference. The reference is
// RK4 with events at 8000 steps/orbit; its convergence is shown by printing its distance to
// Dormand-Prince at tol 1e-14 (an independent method) and to RK4 at 4000 steps/orbit.
//
//   orbmaint_bench_simulate [--repeats N] [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "orbmaint/leo/simulate.hpp"

using namespace orbmaint::leo;

namespace {

struct Method {
  std::string name, setting;
  Options opt;
};

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

double median_us(const Problem& p, const Options& o, int repeats, Result& out) {
  out = simulate(p, o);  // warm-up
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    out = simulate(p, o);
    t.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 7;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: %s [--repeats N] [--quick]\n", argv[0]);
      return 2;
    }
  }
  if (quick) repeats = 1;

  std::vector<Method> methods;
  // Adaptive methods at a list of tolerances.
  auto add_tolerances = [&](const char* name, IntegratorKind k, const std::vector<double>& tols) {
    for (double tol : tols) {
      Options o;
      o.integrator = k;
      o.tol = tol;
      char s[32];
      std::snprintf(s, sizeof s, "tol %.0e", tol);
      methods.push_back({name, s, o});
    }
  };
  add_tolerances("dopri5", IntegratorKind::dopri5,
                 quick ? std::vector<double>{1e-10} : std::vector<double>{1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13});
  add_tolerances("taylor", IntegratorKind::taylor,
                 quick ? std::vector<double>{1e-10} : std::vector<double>{1e-8, 1e-9, 1e-10, 1e-12, 1e-14});
  for (double n : quick ? std::vector<double>{500} : std::vector<double>{250, 500, 1000, 2000, 5000}) {
    Options o;
    o.integrator = IntegratorKind::rk4;
    o.steps_per_orbit = n;
    methods.push_back({"rk4+events", std::to_string(static_cast<int>(n)) + " steps/orbit", o});
  }
  {
    Options o;
    o.law = Law::legacy;
    methods.push_back({"legacy 1994", "5000 steps/orbit", o});
  }

  std::printf(
      "| alpha | method | setting | steps | rhs evals | us/traj (median of %d) | ACTBAND rel err | fuel rel err |\n",
      repeats);
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (double alpha : {70.0, 0.0}) {
    Problem p;
    p.sc.alpha_deg = alpha;
    p.orbits = 50.0;
    Options ro;
    ro.integrator = IntegratorKind::rk4;
    ro.steps_per_orbit = quick ? 2000 : 8000;
    const Result ref = simulate(p, ro);
    Options co = ro;
    co.steps_per_orbit /= 2;
    Options dpo;
    dpo.integrator = IntegratorKind::dopri5;
    dpo.tol = 1e-14;
    const Result half = simulate(p, co), dp = simulate(p, dpo);
    std::fprintf(stderr,
                 "alpha %g: reference ACTBAND %.15f; RK4 at half the steps differs by %.1e, dopri5 tol 1e-14 by %.1e "
                 "(relative)\n",
                 alpha, ref.actband, rel(half.actband, ref.actband), rel(dp.actband, ref.actband));
    for (const Method& m : methods) {
      Result r;
      const double us = median_us(p, m.opt, m.name == "legacy 1994" ? std::min(repeats, 3) : repeats, r);
      std::printf("| %g | %s | %s | %ld | %ld | %.0f | %.2e | %.2e |\n", alpha, m.name.c_str(), m.setting.c_str(),
                  r.steps, r.rhs_evals, us, rel(r.actband, ref.actband), rel(r.fuel, ref.fuel));
      std::fflush(stdout);
    }
  }
  return 0;
}
