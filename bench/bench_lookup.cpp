// bench/bench_lookup.cpp: in-memory lookup rate of the library API (LookupTable).
//
//   orbmaint_bench_lookup CATALOGUE.h5 [N]
// Loads the catalogue once, then answers N queries (configurations in turn, bands spread over
// 0.002 ... 0.012) and prints lookups per second (median of 5 rounds) and the solutions found.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "leo/lookup.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CATALOGUE.h5 [N]\n", argv[0]);
    return 2;
  }
  const long n = argc > 2 ? std::atol(argv[2]) : 1000000;
  const auto t_load0 = std::chrono::steady_clock::now();
  const orbmaint::leo::Catalogue cat = orbmaint::leo::Catalogue::load(argv[1]);
  const orbmaint::leo::LookupTable table(cat);
  const double load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_load0).count();
  const auto& labels = cat.spec.label;
  std::vector<double> rates;
  long found = 0;
  for (int round = 0; round < 5; ++round) {
    found = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < n; ++i) {
      const double band = 0.002 + 0.01 * static_cast<double>(i % 1000) / 1000.0;
      found += static_cast<long>(table.by_label(labels[static_cast<std::size_t>(i) % labels.size()], band).solutions.size());
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(static_cast<double>(n) / s);
  }
  std::sort(rates.begin(), rates.end());
  std::printf("catalogue %s: %zu configurations x %zu bands, load + table %.1f ms\n", argv[1], cat.spec.n_config(),
              cat.spec.n_band(), load_ms);
  std::printf("%ld lookups per round, median %.3g lookups/s (min %.3g, max %.3g), %.2f solutions per lookup\n", n,
              rates[2], rates.front(), rates.back(), static_cast<double>(found) / static_cast<double>(n));
  return 0;
}
