// bench/bench_trust.cpp: the data that validates the catalogue's trust figures (BENCHMARKS.md section 7).
//
// For every point of a catalogue run file (and every horizon), one CSV row with: the point's
// ACTBAND and status from the run the catalogue makes; the ACTBAND of a reference run at
// --reference-tol (the converged reference of sections 1 and 6); the ACTBAND of companion runs at
// each tolerance of --companions (the candidates for err_est); the decision margin of the run
// (decision_margin.hpp); and the full conditioning test, the run with its start moved by 1e-12,
// as the catalogue made it before screening: changed = 1 where ACTBAND moved by more than 1e-6
// relative or the status changed. bench/check_trust.py then checks that the screen never misses a
// changed point, and how err_est (from a catalogue file) and the companions compare with the true error.
//
//   orbmaint_bench_trust CONFIG.json OUT.csv [--companions 1e-10,1e-8] [--reference-tol 1e-15] [--stride K]
//
// --stride K takes every K-th point only. OpenMP over the points; rows are written in point order.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/catalogue.hpp"
#include "orbmaint/io/leo/cvode_sliding.hpp"

using namespace orbmaint;
using namespace orbmaint::leo;

namespace {

std::vector<double> list_of(const char* text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::strtod(item.c_str(), nullptr));
  return out;
}

double rel(double a, double b) { return std::fabs(a - b) / std::fmax(std::fabs(b), 1e-300); }

// ACTBAND, status and margin of the whole run (h = 0) and each horizon (h = 1..nh).
struct Seen {
  double actband, margin;
  Status status;
};
std::vector<Seen> seen(const Result& r) {
  std::vector<Seen> s{{r.actband, r.decision_margin, r.status}};
  for (const HorizonResult& h : r.horizons) s.push_back({h.actband, h.decision_margin, h.status});
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CONFIG.json OUT.csv [--companions T,...] [--reference-tol T] [--stride K]\n",
                 argv[0]);
    return 2;
  }
  std::vector<double> companions = {1e-10};
  double ref_tol = 1e-15;
  std::size_t stride = 1;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--companions")) companions = list_of(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--reference-tol")) ref_tol = std::strtod(argv[i + 1], nullptr);
    else if (!std::strcmp(argv[i], "--stride")) stride = std::strtoul(argv[i + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  const CatalogueSpec spec = read_catalogue_spec(io::read_json_file(argv[1]), "catalogue");
  const std::size_t n = spec.n_config() * spec.n_band();
  std::vector<std::size_t> points;
  for (std::size_t i = 0; i < n; i += stride) points.push_back(i);
  std::vector<std::string> rows(points.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::size_t i = points[k];
    const Problem p = spec.problem(i / spec.n_band(), i % spec.n_band());
    const std::vector<Seen> base = seen(run_trajectory(p, spec.options));
    Options ro = spec.options;
    ro.tol = ref_tol;
    ro.max_steps = 1'000'000'000;
    const std::vector<Seen> ref = seen(run_trajectory(p, ro));
    std::vector<std::vector<Seen>> comp;
    for (double t : companions) {
      Options co = spec.options;
      co.tol = t;
      comp.push_back(seen(run_trajectory(p, co)));
    }
    Problem pert = p;
    pert.r_perturbation = 1e-12;
    const std::vector<Seen> c = seen(run_trajectory(pert, spec.options));
    std::string out;
    for (std::size_t h = 0; h < base.size(); ++h) {
      const bool changed = rel(c[h].actband, base[h].actband) > 1e-6 || c[h].status != base[h].status;
      char buf[256];
      std::snprintf(buf, sizeof buf, "%zu,%zu,%s,%.17g,%.17g,%.17g,%d", i, h, to_string(base[h].status),
                    base[h].actband, ref[h].actband, base[h].margin, changed ? 1 : 0);
      out += buf;
      for (const auto& s : comp) {
        std::snprintf(buf, sizeof buf, ",%.17g", s[h].actband);
        out += buf;
      }
      out += "\n";
    }
    rows[k] = out;
  }
  std::FILE* f = std::fopen(argv[2], "w");
  if (!f) return 1;
  std::fprintf(f, "point,horizon,status,actband,ref_actband,margin,changed");
  for (double t : companions) std::fprintf(f, ",actband_tol_%g", t);
  std::fprintf(f, "\n");
  for (const std::string& r : rows) std::fputs(r.c_str(), f);
  std::fclose(f);
  return 0;
}
