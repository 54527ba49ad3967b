// tests/test_lanes.cpp: runs made side by side in SIMD lanes (src/leo/taylor_lanes.hpp) give, for
// every lane width this CPU has, exactly the results of the same runs made alone, bit for bit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "leo/taylor_lanes.hpp"
#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/catalogue.hpp"
#include "orbmaint/io/leo/cvode_sliding.hpp"
#include "orbmaint/leo/simulate.hpp"

using namespace orbmaint;
using namespace orbmaint::leo;

namespace {

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }  // NaN = NaN, -0 != 0

// Every number a Result holds, compared as bits.
std::string difference(const Result& a, const Result& b) {
  const auto num = [](const char* name, double x, double y) { return same(x, y) ? "" : std::string(name) + " "; };
  std::string d = num("actband", a.actband, b.actband) + num("r_min", a.r_min, b.r_min) +
                  num("r_max", a.r_max, b.r_max) + num("fuel", a.fuel, b.fuel) +
                  num("thrust_time", a.thrust_time, b.thrust_time) + num("slide_time", a.slide_time, b.slide_time) +
                  num("t_end", a.t_end, b.t_end) + num("exhausted_orbit", a.exhausted_orbit, b.exhausted_orbit) +
                  num("settle_orbit", a.settle_orbit, b.settle_orbit) +
                  num("settled_actband", a.settled_actband, b.settled_actband) +
                  num("fuel_per_orbit", a.fuel_per_orbit, b.fuel_per_orbit) +
                  num("decision_margin", a.decision_margin, b.decision_margin);
  for (std::size_t i = 0; i < kStateSize; ++i) d += num("final_state", a.final_state[i], b.final_state[i]);
  if (a.burns != b.burns || a.slides != b.slides || a.steps != b.steps || a.rhs_evals != b.rhs_evals ||
      a.events != b.events || a.status != b.status || a.settled != b.settled)
    d += "counts/status ";
  if (a.arcs.size() != b.arcs.size()) d += "arcs ";
  for (std::size_t i = 0; i < a.arcs.size() && i < b.arcs.size(); ++i)
    if (!same(a.arcs[i].t_begin, b.arcs[i].t_begin) || !same(a.arcs[i].t_end, b.arcs[i].t_end)) d += "arc ";
  if (a.horizons.size() != b.horizons.size()) d += "horizons ";
  for (std::size_t i = 0; i < a.horizons.size() && i < b.horizons.size(); ++i) {
    const HorizonResult &x = a.horizons[i], &y = b.horizons[i];
    if (!same(x.actband, y.actband) || !same(x.r_min, y.r_min) || !same(x.r_max, y.r_max) || !same(x.fuel, y.fuel) ||
        x.burns != y.burns || x.slides != y.slides || x.status != y.status ||
        !same(x.decision_margin, y.decision_margin))
      d += "horizon " + std::to_string(i) + " ";
  }
  return d;
}

CatalogueSpec spec_of(const std::string& relative_path) {
  return read_catalogue_spec(io::read_json_file(std::string(ORBMAINT_SOURCE_DIR) + "/" + relative_path), "config");
}

// Runs in every mode and way of ending: the thesis grid's corners and middle at bands that start on
// the threshold (dr = 0: burn or slide at once), burn and slide often or once; tighter tolerances
// (higher orders) and perturbed starts as the trust figures make them; horizons and settling; a dry
// mass reached (the spent mode); and runs that do not go in lanes (dopri5, rk4) among them.
std::vector<RunJob> mixed_jobs() {
  const CatalogueSpec spec = spec_of("configs/thesis-1994.json");
  std::vector<RunJob> jobs;
  for (std::size_t c : {0, 31, 62, 93, 124})  // configurations 111, 232, 353, 424, 555
    for (std::size_t b : {0, 4, 8, 13, 20}) {
      RunJob j{spec.problem(c, b), spec.options};
      j.problem.orbits = 20.0;
      jobs.push_back(j);
      if (b == 8) {
        RunJob tight = j;
        tight.options.tol = 1e-14;
        jobs.push_back(tight);
        RunJob pert = j;
        pert.problem.r_perturbation = 1e-12;
        jobs.push_back(pert);
      }
    }
  RunJob mission{spec.problem(0, 8), spec.options};  // configuration 111: its propellant runs out
  mission.problem.orbits = 120.0;
  mission.problem.dry_mass = 0.6;
  mission.options.horizons = {10.0, 60.0, 120.0};
  mission.options.settle_window = 30.0;
  jobs.push_back(mission);
  RunJob dopri{spec.problem(31, 8), spec.options};
  dopri.problem.orbits = 3.0;
  dopri.options.integrator = IntegratorKind::dopri5;
  dopri.options.tol = 1e-9;
  jobs.insert(jobs.begin() + 3, dopri);
  RunJob rk4 = dopri;
  rk4.options.integrator = IntegratorKind::rk4;
  rk4.options.steps_per_orbit = 500;
  jobs.insert(jobs.begin() + 11, rk4);
  return jobs;
}

}  // namespace

TEST_CASE("the lanes' jet equals the scalar jet coefficient by coefficient, modes mixed in one pass", "[lanes]") {
  const CatalogueSpec spec = spec_of("configs/thesis-1994.json");
  // Eight jets for one pass: each mode, with and without a step hint, two tolerances (orders).
  struct Case {
    std::size_t config;
    Mode mode;
    double hint, tol, du, mass;
  };
  const std::vector<Case> cases = {
      {0, Mode::coast, 0.0, 1e-12, 1e-4, 1.0},   {31, Mode::burn, 0.0, 1e-12, -2e-4, 0.9},
      {62, Mode::slide, 0.0, 1e-12, 3e-4, 0.8},  {93, Mode::coast, 0.2, 1e-14, -1e-4, 0.95},
      {124, Mode::burn, 0.05, 1e-12, 5e-5, 0.7}, {17, Mode::slide, 0.02, 1e-14, -3e-5, 0.99},
      {48, Mode::spent, 0.0, 1e-10, 2e-4, 0.5},  {99, Mode::coast, 0.0, 1e-14, 0.0, 1.0}};
  std::vector<LaneJet> lanes(cases.size());
  std::vector<std::vector<double>> scalar(cases.size() * kStateSize), side(cases.size() * kStateSize);
  std::vector<int> scalar_used(cases.size());
  std::vector<orbmaint::leo::detail::HybridLeo> systems;
  systems.reserve(cases.size());
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Case& k = cases[c];
    const Problem p = spec.problem(k.config, 8);
    systems.emplace_back(p, spec.options);
    State x = initial_state(p);
    x[kRdot] += k.du;
    x[kMass] = k.mass;
    TaylorLeo integ(k.tol, kTaylorMaxStep);
    integ.bind(systems.back());
    integ.set_mode(k.mode);
    int f = 0;
    integ.start(f, 0.0, x);
    integ.set_step_hint(k.hint);
    integ.begin_step();
    LaneJet& j = lanes[c];
    to_lane(integ, j);  // the request, then the scalar jet of the same step
    integ.step(f, 1.0);
    scalar_used[c] = static_cast<int>(integ.rhs_evals()) - 1;
    for (std::size_t i = 0; i < kStateSize; ++i) {
      scalar[c * kStateSize + i].assign(integ.coefficients(i), integ.coefficients(i) + scalar_used[c] + 1);
      side[c * kStateSize + i].assign(TaylorLeo::kMaxOrder + 1, 0.0);
      j.out[i] = side[c * kStateSize + i].data();
    }
  }
  // Hinted jets stop early, and the cases reach different orders: the pass covers both.
  REQUIRE(*std::min_element(scalar_used.begin(), scalar_used.end()) < 12);
  REQUIRE(*std::max_element(scalar_used.begin(), scalar_used.end()) > 15);
  for (int w : {2, 4, 8}) {
    if (w > widest_lanes()) continue;
    const JetKernel kernel = jet_kernel(w);
    for (std::size_t at = 0; at < lanes.size(); at += static_cast<std::size_t>(w)) {
      std::vector<LaneJet*> pass;
      for (std::size_t c = at; c < lanes.size() && c < at + static_cast<std::size_t>(w); ++c) pass.push_back(&lanes[c]);
      kernel(pass.data(), static_cast<int>(pass.size()));
    }
    for (std::size_t c = 0; c < cases.size(); ++c) {
      INFO("width " << w << ", case " << c);
      REQUIRE(lanes[c].used == scalar_used[c]);
      for (std::size_t i = 0; i < kStateSize; ++i)
        CHECK(std::memcmp(scalar[c * kStateSize + i].data(), side[c * kStateSize + i].data(),
                          (scalar_used[c] + 1) * sizeof(double)) == 0);
    }
  }
}

TEST_CASE("an integrator restarted for another run gives that run's bits, whatever ran on it before", "[lanes]") {
  // run_side_by_side() hands a finished run's integrator to the next run (TaylorLeo::restart()):
  // a tighter run (order 18) leaves higher orders behind, a dr = 0 run starts thrusting at once,
  // and a very short run takes one short step.
  const CatalogueSpec spec = spec_of("configs/thesis-1994.json");
  RunJob tight{spec.problem(31, 4), spec.options};
  tight.problem.orbits = 5.0;
  tight.options.tol = 1e-14;
  RunJob at_threshold{spec.problem(62, 20), spec.options};  // dr = 0
  at_threshold.problem.orbits = 5.0;
  RunJob empty{spec.problem(93, 8), spec.options};
  empty.problem.orbits = 1e-6;
  RunJob plain{spec.problem(124, 8), spec.options};
  plain.problem.orbits = 5.0;
  const auto fresh = [](const RunJob& j) {
    TaylorLeo integ(j.options.tol, kTaylorMaxStep);
    return propagate_sliding(j.problem, j.options, integ, kTaylorSamplesPerStep);
  };
  TaylorLeo reused(1e-10, kTaylorMaxStep);
  for (const RunJob* j : {&tight, &at_threshold, &empty, &plain, &tight, &plain}) {
    reused.restart(j->options.tol, kTaylorMaxStep);
    const Result r = propagate_sliding(j->problem, j->options, reused, kTaylorSamplesPerStep);
    INFO("orbits " << j->problem.orbits << ", tol " << j->options.tol);
    CHECK(difference(r, fresh(*j)).empty());
    CHECK(reused.order() == TaylorLeo(j->options.tol).order());
  }
}

TEST_CASE("runs side by side equal the runs made alone, bit for bit, at every lane width", "[lanes]") {
  const std::vector<RunJob> jobs = mixed_jobs();
  std::vector<Result> alone;
  for (const RunJob& j : jobs) alone.push_back(run_trajectory(j.problem, j.options));
  // The set covers what it claims: thrust in both modes, the propellant running out, horizons.
  long burns = 0, slides = 0;
  int exhausted = 0;
  for (const Result& r : alone) {
    burns += r.burns;
    slides += r.slides;
    exhausted += r.status == Status::propellant_exhausted;
  }
  REQUIRE(burns > 100);
  REQUIRE(slides > 100);
  REQUIRE(exhausted == 1);
  INFO("this CPU runs up to " << widest_lanes() << " lanes");
  for (int w : {1, 2, 4, 8}) {
    if (w > widest_lanes()) continue;
    const std::vector<Result> side = run_side_by_side(jobs, w);
    REQUIRE(side.size() == jobs.size());
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      INFO("width " << w << ", job " << i);
      CHECK(difference(side[i], alone[i]).empty());
    }
  }
}

TEST_CASE("catalogue points computed together equal the points computed one by one", "[lanes]") {
  const CatalogueSpec spec = spec_of("tests/data/mission-catalogue.json");
  std::vector<PointIndex> points;  // every point, across configurations, in one call
  for (std::size_t c = 0; c < spec.n_config(); ++c)
    for (std::size_t b = 0; b < spec.n_band(); ++b) points.push_back({c, b});
  const std::vector<PointValues> together = compute_points(spec, points);
  REQUIRE(together.size() == points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointValues one = compute_values(spec, points[i].config, points[i].band);
    INFO("point " << i);
    REQUIRE(one.size() == together[i].size());
    CHECK(std::memcmp(one.data(), together[i].data(), one.size() * sizeof(double)) == 0);
  }
}

TEST_CASE("skipping the inner samples of quiet coast steps changes no result bit", "[lanes]") {
  std::vector<RunJob> jobs = mixed_jobs();
  // Loose tolerances too, where the dense output strays furthest from the solution: every
  // configuration at two bands (at tol 1e-3 a fixed 1e-9 margin changed event counts here, e.g.
  // configuration 551 at 40 km).
  const CatalogueSpec spec = spec_of("configs/thesis-1994.json");
  for (double tol : {1e-3, 1e-2})
    for (std::size_t c = 0; c < spec.n_config(); ++c)
      for (std::size_t b : {4, 12}) {
        RunJob loose{spec.problem(c, b), spec.options};
        loose.options.tol = tol;
        jobs.push_back(loose);
      }
  for (const RunJob& j : jobs) {
    if (j.options.integrator != IntegratorKind::taylor) continue;
    TaylorLeo a(j.options.tol, kTaylorMaxStep), b(j.options.tol, kTaylorMaxStep);
    orbmaint::leo::detail::SlidingLoop<TaylorLeo> quick(j.problem, j.options, a, kTaylorSamplesPerStep),
        full(j.problem, j.options, b, kTaylorSamplesPerStep);
    full.scan_every_step();
    CHECK(difference(quick.run(), full.run()).empty());
  }
}

TEST_CASE("a lane width the CPU cannot run is refused", "[lanes]") {
  CHECK_THROWS_AS(run_side_by_side({}, 3), std::invalid_argument);
  CHECK_THROWS_AS(run_side_by_side({}, 16), std::invalid_argument);
  if (widest_lanes() < 8) CHECK_THROWS_AS(run_side_by_side({}, 8), std::invalid_argument);
}
