// bench/bench_integrators.cpp: work versus precision of every integrator on the catalogue's problem.
//
// Methods: RK4 with event location at fixed steps per orbit, adaptive Dormand-Prince 5(4) and
// the adaptive Taylor-series integrator at several tolerances, CVODE Adams (fixed point) and BDF (dense Newton) at several tolerances,
// and the 1994 algorithm (legacy law) at its 5000 steps per orbit.
// Problems: five configurations spread over Table 1 (low and high T/D and B) at three ordered
// bands (5, 25 and 50 km), alpha 70 and 0 deg, 50 orbits: 30 trajectories.
// For each method, setting and problem: wall time per trajectory (median of --repeats runs after
// one warm-up), steps, right-hand-side evaluations (CVODE: nfe + root-function evaluations) and
// the relative ACTBAND and fuel errors against a reference shown to be converged: RK4 with events
// at 8000 steps/orbit, whose distance to Dormand-Prince at tol 1e-14 (an independent method) is
// printed for every problem. --catalogue also times the whole thesis catalogue (2625 points,
// OpenMP on all cores) for the methods fast enough, against a Taylor tol 1e-15 reference that is
// checked against Dormand-Prince at tol 1e-14.
//
// It ends with the thread scaling (1 thread against all) of the fastest setting within 1e-8.
//
//   orbmaint_bench_integrators [--quick] [--repeats N] [--csv FILE] [--catalogue CONFIG.json] [--methods A,B]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/catalogue.hpp"
#include "orbmaint/io/leo/cvode_sliding.hpp"

using namespace orbmaint;
using namespace orbmaint::leo;

namespace {

struct Method {
  std::string name, setting;
  Options opt;
};

struct ProblemCase {
  std::string config;
  double band_km, alpha_deg;
  Problem p;
};

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double median_us(const Problem& p, const Options& o, int repeats, Result& out) {
  out = run_trajectory(p, o);  // warm-up
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const double t0 = now();
    out = run_trajectory(p, o);
    t.push_back((now() - t0) * 1e6);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

std::vector<Method> methods(bool quick) {
  std::vector<Method> m;
  auto tol_setting = [](double tol) {
    char s[32];
    std::snprintf(s, sizeof s, "tol %.0e", tol);
    return std::string(s);
  };
  for (double n : quick ? std::vector<double>{250, 1000} : std::vector<double>{200, 500, 1000, 2000, 5000}) {
    Options o;
    o.integrator = IntegratorKind::rk4;
    o.steps_per_orbit = n;
    m.push_back({"rk4+events", std::to_string(static_cast<int>(n)) + " steps/orbit", o});
  }
  for (double tol :
       quick ? std::vector<double>{1e-10, 1e-12} : std::vector<double>{1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13}) {
    Options o;
    o.integrator = IntegratorKind::dopri5;
    o.tol = tol;
    m.push_back({"dopri5", tol_setting(tol), o});
  }
  for (double tol :
       quick ? std::vector<double>{1e-10} : std::vector<double>{1e-8, 1e-9, 1e-10, 1e-11, 3e-12, 1e-12, 1e-14}) {
    Options o;
    o.integrator = IntegratorKind::taylor;
    o.tol = tol;
    m.push_back({"taylor", tol_setting(tol), o});
  }
  for (IntegratorKind k : {IntegratorKind::cvode, IntegratorKind::cvode_bdf})
    for (double tol :
         quick ? std::vector<double>{1e-10, 1e-14} : std::vector<double>{1e-8, 1e-10, 1e-12, 1e-13, 1e-14}) {
      Options o;
      o.integrator = k;
      o.tol = tol;
      m.push_back({k == IntegratorKind::cvode ? "cvode-adams" : "cvode-bdf", tol_setting(tol), o});
    }
  Options lg;
  lg.law = Law::legacy;
  m.push_back({"legacy-1994", "5000 steps/orbit", lg});
  return m;
}

std::vector<ProblemCase> problems(bool quick) {
  // Table 1 corners and centre: label = T/D, B, Isp indices.
  struct C {
    const char* label;
    double td, b, isp;
  };
  const std::vector<C> configs = quick ? std::vector<C>{{"234", 75, 150, 1000}}
                                       : std::vector<C>{{"111", 50, 50, 100},
                                                        {"234", 75, 150, 1000},
                                                        {"155", 50, 500, 3000},
                                                        {"513", 500, 50, 500},
                                                        {"554", 500, 500, 1000}};
  std::vector<ProblemCase> out;
  for (const C& c : configs)
    for (double band : quick ? std::vector<double>{25.0} : std::vector<double>{5.0, 25.0, 50.0})
      for (double alpha : {70.0, 0.0}) {
        Problem p;
        p.sc.td = c.td;
        p.sc.bbar = kBbarPerB * c.b;
        p.sc.pbar = kPbarTimesIsp / c.isp;
        p.sc.alpha_deg = alpha;
        p.orbits = 50.0;
        const BandControl bc = control_for_band_km(band, 6638.137);
        p.dr = bc.dr;
        p.eth = bc.eth;
        out.push_back({c.label, band, alpha, p});
      }
  return out;
}

// Whole-catalogue timing on all cores: wall seconds and the errors against `ref`.
struct CatalogueRun {
  double seconds = 0, max_err = 0, median_err = 0;
  std::vector<double> actband;
};
CatalogueRun run_catalogue(const CatalogueSpec& spec, const Options& o, const std::vector<double>* ref) {
  const std::size_t n = spec.n_config() * spec.n_band();
  CatalogueRun r;
  r.actband.assign(n, 0.0);
  const double t0 = now();
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t i = 0; i < n; ++i)
    r.actband[i] = run_trajectory(spec.problem(i / spec.n_band(), i % spec.n_band()), o).actband;
  r.seconds = now() - t0;
  if (ref) {
    std::vector<double> e;
    for (std::size_t i = 0; i < n; ++i)
      if (spec.dr[i % spec.n_band()] > 0.0) e.push_back(rel(r.actband[i], (*ref)[i]));  // dr = 0 is ill-conditioned
    std::sort(e.begin(), e.end());
    r.max_err = e.back();
    r.median_err = e[e.size() / 2];
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int repeats = 3;
  std::string csv = "work_precision.csv", catalogue, only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--catalogue") && i + 1 < argc) catalogue = argv[++i];
    else if (!std::strcmp(argv[i], "--methods") && i + 1 < argc) only = std::string(",") + argv[++i] + ",";
    else {
      std::fprintf(stderr,
                   "usage: %s [--quick] [--repeats N] [--csv FILE] [--catalogue CONFIG.json] [--methods NAME,...]\n"
                   "  methods: rk4+events, dopri5, taylor, cvode-adams, cvode-bdf, legacy-1994 (default: all)\n",
                   argv[0]);
      return 2;
    }
  }
  if (quick) repeats = 1;
  std::vector<Method> ms = methods(quick);
  if (!only.empty()) {
    std::erase_if(ms, [&](const Method& m) { return only.find("," + m.name + ",") == std::string::npos; });
    if (ms.empty()) {
      std::fprintf(stderr, "error: --methods: no known method named in %s\n", only.c_str());
      return 2;
    }
  }
  const std::vector<ProblemCase> ps = problems(quick);
  std::ofstream out(csv);
  out << "method,setting,config,band_km,alpha_deg,steps,rhs_evals,us_per_traj,actband_rel_err,fuel_rel_err\n";
  out.precision(6);
  // Per method and setting: the per-problem time, error (for the summary).
  std::map<std::pair<std::string, std::string>, std::vector<std::pair<double, double>>> rows;
  std::map<std::size_t, std::map<std::string, double>> best_at_1e8;  // problem -> method -> cheapest us at <= 1e-8
  for (std::size_t pi = 0; pi < ps.size(); ++pi) {
    const ProblemCase& pc = ps[pi];
    Options ro;
    ro.integrator = IntegratorKind::rk4;
    ro.steps_per_orbit = quick ? 4000 : 8000;
    const Result ref = run_trajectory(pc.p, ro);
    Options dpo;
    dpo.integrator = IntegratorKind::dopri5;
    dpo.tol = 1e-14;
    const Result dp = run_trajectory(pc.p, dpo);
    std::fprintf(stderr,
                 "config %s band %4.1f km alpha %2.0f: reference ACTBAND %.12f (dopri5 tol 1e-14 differs by %.1e)\n",
                 pc.config.c_str(), pc.band_km, pc.alpha_deg, ref.actband, rel(dp.actband, ref.actband));
    for (const Method& m : ms) {
      Result r;
      const int reps = m.name == "legacy-1994" ? 1 : repeats;
      const double us = median_us(pc.p, m.opt, reps, r);
      const double ea = rel(r.actband, ref.actband), ef = rel(r.fuel, ref.fuel);
      out << m.name << "," << m.setting << "," << pc.config << "," << pc.band_km << "," << pc.alpha_deg << ","
          << r.steps << "," << r.rhs_evals << "," << us << "," << ea << "," << ef << "\n";
      rows[{m.name, m.setting}].push_back({us, ea});
      if (ea <= 1e-8) {
        auto& best = best_at_1e8[pi][m.name];
        best = best == 0.0 ? us : std::min(best, us);
      }
    }
  }
  out.close();

  // Markdown summary: medians over the problems.
  std::printf(
      "| method | setting | median us/traj | median ACTBAND rel err | max ACTBAND rel err |\n|---|---|---|---|---|\n");
  for (const Method& m : ms) {
    auto v = rows[{m.name, m.setting}];
    std::vector<double> t, e;
    for (auto [a, b] : v) {
      t.push_back(a);
      e.push_back(b);
    }
    std::sort(t.begin(), t.end());
    std::sort(e.begin(), e.end());
    std::printf("| %s | %s | %.0f | %.1e | %.1e |\n", m.name.c_str(), m.setting.c_str(), t[t.size() / 2],
                e[e.size() / 2], e.back());
  }
  // Headline: per problem, the cheapest method and setting reaching 1e-8, against CVODE and 1994.
  std::vector<double> vs_cvode, vs_legacy, best_us, cvode_us;
  std::map<std::string, int> winners;
  for (std::size_t pi = 0; pi < ps.size(); ++pi) {
    const auto& b = best_at_1e8[pi];
    std::string win;
    double w = 0;
    for (const auto& [name, us] : b)
      if (w == 0 || us < w) {
        w = us;
        win = name;
      }
    if (w == 0) continue;
    ++winners[win];
    best_us.push_back(w);
    if (b.count("cvode-adams")) {
      vs_cvode.push_back(b.at("cvode-adams") / w);
      cvode_us.push_back(b.at("cvode-adams"));
    }
    if (const auto lg = rows.find({"legacy-1994", "5000 steps/orbit"}); lg != rows.end())
      vs_legacy.push_back(lg->second[pi].first / w);
  }
  auto med = [](std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("\nAt <= 1e-8 relative ACTBAND error (%zu of %zu problems reached by some method):\n", best_us.size(),
              ps.size());
  for (const auto& [name, n] : winners) std::printf("  cheapest method: %s on %d problems\n", name.c_str(), n);
  std::printf("  median best time %.0f us/trajectory; CVODE Adams at 1e-8 %.0f us (%zu problems)\n", med(best_us),
              med(cvode_us), cvode_us.size());
  std::printf(
      "  median speed-up over CVODE Adams %.2fx; over the 1994 algorithm (5000 steps/orbit, which never reaches 1e-8) "
      "%.1fx\n",
      med(vs_cvode), med(vs_legacy));

  if (!catalogue.empty()) {
    const CatalogueSpec spec = read_catalogue_spec(io::read_json_file(catalogue), "catalogue");
    // Reference: the Taylor integrator at its tightest tolerance, shown converged by tol 1e-14
    // (self-convergence) and checked against Dormand-Prince at tol 1e-14 (an independent method,
    // whose own error on this catalogue is larger: it is the looser of the two).
    auto with = [&](IntegratorKind k, double tol) {
      Options o = spec.options;
      o.integrator = k;
      o.tol = tol;
      return o;
    };
    // The catalogue's grid and settings, run with a method's law, integrator, tolerance and steps.
    auto with_method = [&](const Options& m) {
      Options o = spec.options;
      o.law = m.law;
      o.integrator = m.integrator;
      o.tol = m.tol;
      o.steps_per_orbit = m.steps_per_orbit;
      return o;
    };
    const CatalogueRun ref = run_catalogue(spec, with(IntegratorKind::taylor, 1e-15), nullptr);
    const CatalogueRun self = run_catalogue(spec, with(IntegratorKind::taylor, 1e-14), &ref.actband);
    const CatalogueRun indep = run_catalogue(spec, with(IntegratorKind::dopri5, 1e-14), &ref.actband);
    std::printf(
        "\nWhole catalogue (%zu points, %d threads). Reference: taylor tol 1e-15 (%.2f s); taylor tol 1e-14 "
        "differs from it by median %.1e, max %.1e; dopri5 tol 1e-14 (independent) by median %.1e, max %.1e.\n\n",
        spec.n_config() * spec.n_band(), omp_get_max_threads(), ref.seconds, self.median_err, self.max_err,
        indep.median_err, indep.max_err);
    std::printf("| method | setting | wall s | median rel err | max rel err (dr > 0) |\n|---|---|---|---|---|\n");
    const int threads = omp_get_max_threads();
    const Method* fastest_ok = nullptr;
    double fastest_ok_s = 0.0;
    for (const Method& m : ms) {
      if (m.name == "legacy-1994" || (m.name == "rk4+events" && m.opt.steps_per_orbit > 500) ||
          (m.name.rfind("cvode", 0) == 0 && m.opt.tol < 1e-13) || (m.name == "dopri5" && m.opt.tol < 1e-12) ||
          (m.name == "taylor" && m.opt.tol < 1e-12))
        continue;  // slow settings: per-trajectory numbers above are enough
      const CatalogueRun r = run_catalogue(spec, with_method(m.opt), &ref.actband);
      std::printf("| %s | %s | %.2f | %.1e | %.1e |\n", m.name.c_str(), m.setting.c_str(), r.seconds, r.median_err,
                  r.max_err);
      std::fflush(stdout);
      if (r.max_err <= 1e-8 && (!fastest_ok || r.seconds < fastest_ok_s)) {
        fastest_ok = &m;
        fastest_ok_s = r.seconds;
      }
    }
    // Thread scaling of the fastest setting that met 1e-8 everywhere: 1 thread against all,
    // alternating, median of 5 each.
    if (fastest_ok && threads > 1) {
      const Options o = with_method(fastest_ok->opt);
      std::vector<double> t1, tn;
      for (int k = 0; k < 5; ++k) {
        omp_set_num_threads(1);
        t1.push_back(run_catalogue(spec, o, nullptr).seconds);
        omp_set_num_threads(threads);
        tn.push_back(run_catalogue(spec, o, nullptr).seconds);
      }
      std::sort(t1.begin(), t1.end());
      std::sort(tn.begin(), tn.end());
      std::printf(
          "\nFastest setting within 1e-8 everywhere: %s %s. Median of 5 (alternating): 1 thread %.3f s, "
          "%d threads %.3f s, speed-up %.2fx\n",
          fastest_ok->name.c_str(), fastest_ok->setting.c_str(), t1[2], threads, tn[2], t1[2] / tn[2]);
    }
  }
  return 0;
}
