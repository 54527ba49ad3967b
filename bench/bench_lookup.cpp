// bench/bench_lookup.cpp: the lookup's cost and the resolution of its scan.
//
//   orbmaint_bench_lookup CATALOGUE.h5 [N]
//       in-memory catalogue lookups (configurations in turn, bands 0.002 ... 0.012): lookups per
//       second, median of 5 rounds.
//   orbmaint_bench_lookup --offgrid CATALOGUE.h5 [ROUNDS]
//       the whole answer by simulation for off-grid spacecraft across Table 1 (one core, as
//       `orbmaint lookup` runs it): median wall time over ROUNDS (default 5) per spacecraft.
//   orbmaint_bench_lookup --first CATALOGUE.h5 [ROUNDS]
//       the cost of a first answer from a file, as `orbmaint lookup --label` pays it: open the
//       file and read one configuration, build its table, answer one band; and the same with
//       every configuration read (Catalogue::load, what a lookup read before it read slices):
//       median wall time over ROUNDS (default 11), each on the first, middle and last label.
//   orbmaint_bench_lookup --resolution CATALOGUE.h5 [DENSE]
//       how fine the scan must be: for the same spacecraft, a scan of DENSE settings (default
//       8000) is the reference; for 60 bands over each spacecraft's range, the sign changes of
//       band - request seen by coarser scans (subsets of the dense one, with and without the
//       bisection near jumps) are compared with the dense scan's.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "orbmaint/io/leo/catalogue_file.hpp"
#include "orbmaint/io/leo/lookup.hpp"
#include "orbmaint/io/leo/table1.hpp"

namespace {

using namespace orbmaint::leo;

void usage(const char* argv0) {
  std::printf(
      "usage: %s CATALOGUE.h5 [N]                  in-memory lookups per second (N per round, default 1e6)\n"
      "       %s --offgrid CATALOGUE.h5 [ROUNDS]    off-grid answer by simulation: median wall time per spacecraft\n"
      "       %s --first CATALOGUE.h5 [ROUNDS]      first answer from a file: one configuration read, and all\n"
      "       %s --resolution CATALOGUE.h5 [DENSE]  sign changes seen by coarse scans against a DENSE-point scan\n"
      "       %s --help\n",
      argv0, argv0, argv0, argv0, argv0);
}

struct Craft {
  double td, b_kg_m2, isp_s;
  double bbar() const { return kBbarPerB * b_kg_m2; }
  double pbar() const { return kPbarTimesIsp / isp_s; }
};

// Between Table 1's values (near the geometric means of neighbours), spread over its corners.
const std::vector<Craft> kCrafts = {{60, 60, 160},   {90, 110, 700}, {160, 210, 350}, {350, 390, 1700},
                                    {60, 390, 1700}, {350, 60, 160}, {90, 390, 160},  {160, 110, 1700}};

// CPU time of this thread: on a shared machine the wall time also counts other processes' turns.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int rate(const char* path, long n) {
  const auto t_load0 = std::chrono::steady_clock::now();
  const Catalogue cat = Catalogue::load(path);
  const LookupTable table(cat);
  const double load_ms = 1e3 * seconds_since(t_load0);
  const auto& labels = cat.spec.label;
  std::vector<double> rates;
  long found = 0;
  for (int round = 0; round < 5; ++round) {
    found = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < n; ++i) {
      const double band = 0.002 + 0.01 * static_cast<double>(i % 1000) / 1000.0;
      found +=
          static_cast<long>(table.by_label(labels[static_cast<std::size_t>(i) % labels.size()], band).solutions.size());
    }
    rates.push_back(static_cast<double>(n) / seconds_since(t0));
  }
  std::sort(rates.begin(), rates.end());
  std::printf("catalogue %s: %zu configurations x %zu bands, load + table %.1f ms\n", path, cat.spec.n_config(),
              cat.spec.n_band(), load_ms);
  std::printf("%ld lookups per round, median %.3g lookups/s (min %.3g, max %.3g), %.2f solutions per lookup\n", n,
              rates[2], rates.front(), rates.back(), static_cast<double>(found) / static_cast<double>(n));
  return 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int first(const char* path, int rounds) {
  const Catalogue spec_only = Catalogue::open(path);
  const CatalogueSpec& s = spec_only.spec;
  const std::vector<std::size_t> configs = {0, s.n_config() / 2, s.n_config() - 1};
  std::printf("catalogue %s: %zu configurations x %zu bands = %zu points; median of %d rounds\n", path, s.n_config(),
              s.n_band(), s.n_config() * s.n_band(), rounds);
  std::printf("%8s  %14s  %14s  %7s\n", "label", "one_config_ms", "all_configs_ms", "ratio");
  for (std::size_t config : configs) {
    std::vector<double> one, all;
    std::size_t found_one = 0, found_all = 0;
    for (int r = 0; r < rounds; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      {
        Catalogue cat = Catalogue::open(path);
        cat.read({config});
        const LookupTable table(cat);
        found_one = table.by_config(config, 0.004).solutions.size();
      }
      one.push_back(1e3 * seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      {
        const Catalogue cat = Catalogue::load(path);
        const LookupTable table(cat);
        found_all = table.by_config(config, 0.004).solutions.size();
      }
      all.push_back(1e3 * seconds_since(t0));
    }
    if (found_one != found_all) throw std::runtime_error("the two reads answer differently");
    std::printf("%8s  %14.3f  %14.3f  %7.1f\n", s.label[config].c_str(), median(one), median(all),
                median(all) / median(one));
  }
  return 0;
}

int offgrid(const char* path, int rounds) {
  Catalogue cat = Catalogue::open(path);
  for (const Craft& c : kCrafts) cat.read(grid_cell(cat.spec, c.td, c.bbar(), c.pbar()).configs);
  const LookupTable table(cat);
  std::printf("off-grid lookup by simulation, %zu scan points, %g orbits, band 0.0086 r_b; median of %d rounds\n",
              kScanPoints, cat.spec.base.orbits, rounds);
  std::printf("%8s %8s %8s  %9s %9s %9s %9s  %5s %5s %5s\n", "T/D", "B", "Isp", "cpu_med_s", "wall_med_s", "wall_min_s",
              "wall_max_s", "sims", "sols", "jumps");
  std::vector<double> medians, cpu_medians;
  for (const Craft& c : kCrafts) {
    std::vector<double> t, cpu;
    SimulatedLookup last;
    for (int r = 0; r < rounds; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_seconds();
      std::vector<double> seeds;
      for (const LookupSolution& s : table.by_parameters(c.td, c.bbar(), c.pbar(), 0.0086).solutions)
        seeds.push_back(s.dr);
      last = lookup_by_simulation(cat.spec, c.td, c.bbar(), c.pbar(), 0.0086, seeds);
      cpu.push_back(thread_cpu_seconds() - c0);
      t.push_back(seconds_since(t0));
    }
    std::sort(t.begin(), t.end());
    std::sort(cpu.begin(), cpu.end());
    medians.push_back(t[t.size() / 2]);
    cpu_medians.push_back(cpu[cpu.size() / 2]);
    std::printf("%8g %8g %8g  %9.3f %9.3f %9.3f %9.3f  %5d %5zu %5zu\n", c.td, c.b_kg_m2, c.isp_s, cpu[cpu.size() / 2],
                t[t.size() / 2], t.front(), t.back(), last.simulations, last.solutions.size(), last.jumps.size());
  }
  std::sort(medians.begin(), medians.end());
  std::sort(cpu_medians.begin(), cpu_medians.end());
  std::printf("median over spacecraft: %.3f s CPU, %.3f s wall\n", cpu_medians[cpu_medians.size() / 2],
              medians[medians.size() / 2]);
  return 0;
}

long sign_changes(const std::vector<SimulatedSetting>& s, double band) {
  long n = 0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) n += (s[k].actband - band) * (s[k + 1].actband - band) < 0.0;
  return n;
}

int resolution(const char* path, std::size_t dense) {
  const Catalogue cat = Catalogue::open(path);
  const std::vector<std::size_t> coarse = {100, 200, 400, 800, 1600};
  std::vector<long> missed(coarse.size(), 0), missed_refined(coarse.size(), 0), extra_sims(coarse.size(), 0);
  long total = 0;
  std::printf("reference: %zu settings per spacecraft; 60 bands between the 1st and 99th percentile of its band\n",
              dense);
  for (const Craft& c : kCrafts) {
    const std::vector<SimulatedSetting> ref = scan_band_line(cat.spec, c.td, c.bbar(), c.pbar(), {}, dense);
    std::vector<double> a;
    for (const SimulatedSetting& s : ref) a.push_back(s.actband);
    std::sort(a.begin(), a.end());
    const double lo = a[a.size() / 100], hi = a[a.size() * 99 / 100];
    long craft_total = 0;
    std::vector<long> craft_missed(coarse.size(), 0), craft_missed_refined(coarse.size(), 0);
    for (int i = 0; i < 60; ++i) {
      const double band = lo + (hi - lo) * (i + 0.5) / 60.0;
      const long want = sign_changes(ref, band);
      craft_total += want;
      for (std::size_t j = 0; j < coarse.size(); ++j) {
        const std::size_t stride = dense / coarse[j];
        std::vector<SimulatedSetting> sub;
        for (std::size_t k = stride - 1; k < ref.size(); k += stride) sub.push_back(ref[k]);
        craft_missed[j] += std::max(0L, want - sign_changes(sub, band));
        const std::vector<SimulatedSetting> fine = refine_near_jumps(cat.spec, c.td, c.bbar(), c.pbar(), band, sub);
        extra_sims[j] += static_cast<long>(fine.size() - sub.size());
        craft_missed_refined[j] += std::max(0L, want - sign_changes(fine, band));
      }
    }
    std::printf("T/D %g B %g Isp %g: %ld sign changes;", c.td, c.b_kg_m2, c.isp_s, craft_total);
    for (std::size_t j = 0; j < coarse.size(); ++j)
      std::printf("  N=%zu missed %ld (%ld with bisection)", coarse[j], craft_missed[j], craft_missed_refined[j]);
    std::printf("\n");
    total += craft_total;
    for (std::size_t j = 0; j < coarse.size(); ++j) {
      missed[j] += craft_missed[j];
      missed_refined[j] += craft_missed_refined[j];
    }
  }
  std::printf("all: %ld sign changes of the %zu-point scan\n", total, dense);
  for (std::size_t j = 0; j < coarse.size(); ++j)
    std::printf("  N=%5zu: plain scan missed %ld, with bisection near jumps missed %ld (%.1f extra runs per band)\n",
                coarse[j], missed[j], missed_refined[j],
                static_cast<double>(extra_sims[j]) / (60.0 * static_cast<double>(kCrafts.size())));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
      usage(argv[0]);
      return argc < 2 ? 2 : 0;
    }
    if (!std::strcmp(argv[1], "--offgrid") || !std::strcmp(argv[1], "--resolution") ||
        !std::strcmp(argv[1], "--first")) {
      if (argc < 3) {
        usage(argv[0]);
        return 2;
      }
      const long n = argc > 3 ? std::atol(argv[3]) : 0;
      if (!std::strcmp(argv[1], "--offgrid")) return offgrid(argv[2], n > 0 ? static_cast<int>(n) : 5);
      if (!std::strcmp(argv[1], "--first")) return first(argv[2], n > 0 ? static_cast<int>(n) : 11);
      return resolution(argv[2], n > 0 ? static_cast<std::size_t>(n) : 8000);
    }
    if (argv[1][0] == '-') {
      std::fprintf(stderr, "orbmaint_bench_lookup: unknown option '%s' (try --help)\n", argv[1]);
      return 2;
    }
    const long n = argc > 2 ? std::atol(argv[2]) : 1000000;
    if (n <= 0) {
      std::fprintf(stderr, "orbmaint_bench_lookup: N must be a positive integer\n");
      return 2;
    }
    return rate(argv[1], n);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orbmaint_bench_lookup: %s\n", e.what());
    return 1;
  }
}
