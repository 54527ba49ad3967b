// src/sweep.hpp: the parallel sweep engine shared by the studies, with a crash-safe checkpoint log.
//
// A sweep evaluates point i = 0..n-1 of a grid with a pure function compute(i) -> Record (a fixed
// number of doubles). Results land in a pre-sized array indexed by i, so the output never depends
// on the number of threads or on the order points finish. Points run in batches over an OpenMP
// pool with dynamic scheduling; after each batch its records are appended to the checkpoint log
// and flushed to disk, so a crash or kill -9 loses at most the running batch, and a resumed sweep
// recomputes exactly the missing points (a point's result depends only on i). Exceptions never
// leave the parallel region: the first is kept and rethrown after the batch.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace orbmaint::sweep {

// FNV-1a, 64 bit: identifies the configuration a checkpoint belongs to.
std::uint64_t fingerprint(const std::string& text);

// Append-only file of (index, values[k]) records after a header naming the configuration.
class CheckpointLog {
 public:
  // Opens (or creates) the log for appending; existing records are returned by `load` first.
  CheckpointLog(const std::string& path, std::uint64_t fingerprint, std::uint64_t n_points, std::uint64_t width);
  ~CheckpointLog();
  CheckpointLog(const CheckpointLog&) = delete;
  CheckpointLog& operator=(const CheckpointLog&) = delete;

  // Reads the complete records of an existing log (a torn last record is dropped). Throws
  // std::invalid_argument if the log belongs to another configuration or grid.
  static std::vector<std::pair<std::uint64_t, std::vector<double>>> load(const std::string& path,
                                                                          std::uint64_t fingerprint,
                                                                          std::uint64_t n_points, std::uint64_t width);
  void append(std::uint64_t index, const double* values);
  void sync();  // fflush + fsync: the batch is on disk

 private:
  std::FILE* f_ = nullptr;
  std::uint64_t width_;
  std::string path_;
};

// Progress on stderr (bar, rate, ETA) when it is a terminal and not silenced; redrawn at most
// five times a second.
class Progress {
 public:
  Progress(std::size_t total, std::size_t already_done, bool enabled);
  void update(std::size_t done);
  void finish();

 private:
  std::size_t total_, start_done_;
  bool enabled_;
  double t0_, last_ = -1.0;
};

double wall_seconds();

// Runs compute(i) for every i with done[i] == 0, in ascending batches, writing results[i] and
// calling after_batch(indices) once per batch (from the calling thread). on_point(k), with k the
// points finished so far in this call, runs on thread 0 only (for a progress display).
template <std::size_t K, class Compute, class AfterBatch, class OnPoint>
void run(std::vector<std::array<double, K>>& results, std::vector<char>& done, Compute&& compute, int threads,
         std::size_t batch_size, AfterBatch&& after_batch, OnPoint&& on_point) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < done.size(); ++i)
    if (!done[i]) todo.push_back(i);
  std::atomic<std::size_t> finished_points{0};
  for (std::size_t b = 0; b < todo.size(); b += batch_size) {
    const std::size_t e = std::min(todo.size(), b + batch_size);
    std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::size_t j = b; j < e; ++j) {
      try {
        results[todo[j]] = compute(todo[j]);
      } catch (...) {
#pragma omp critical(orbmaint_sweep_error)
        if (!error) error = std::current_exception();
      }
      const std::size_t k = ++finished_points;
      if (omp_get_thread_num() == 0) on_point(k);
    }
    if (error) std::rethrow_exception(error);
    std::vector<std::size_t> finished(todo.begin() + static_cast<long>(b), todo.begin() + static_cast<long>(e));
    for (std::size_t i : finished) done[i] = 1;
    after_batch(finished);
  }
}

template <std::size_t K, class Compute, class AfterBatch>
void run(std::vector<std::array<double, K>>& results, std::vector<char>& done, Compute&& compute, int threads,
         std::size_t batch_size, AfterBatch&& after_batch) {
  run<K>(results, done, compute, threads, batch_size, after_batch, [](std::size_t) {});
}

}  // namespace orbmaint::sweep
