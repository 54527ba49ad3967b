// orbmaint/io/sweep.hpp: the parallel sweep engine shared by the studies, with a crash-safe checkpoint log.
//
// (The catalogue runs in blocks on block_sweep.hpp, which streams its results out instead of
// holding them; it shares the checkpoint log, the signal stop and the progress display from here.)
// A sweep evaluates point i = 0..n-1 of a grid with a pure function compute(i) -> Record (a fixed
// number of doubles). Results land in a pre-sized array indexed by i, so the output never depends
// on the number of threads or on the order points finish. Points run in batches over an OpenMP
// pool with dynamic scheduling; after each batch its records are appended to the checkpoint log
// and made durable, so a crash or kill -9 loses at most the running batch, and a resumed sweep
// recomputes exactly the missing points (a point's result depends only on i). Exceptions never
// leave the parallel region: the first is kept and rethrown after the batch.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace orbmaint::sweep {

// FNV-1a, 64 bit: identifies the configuration a checkpoint belongs to, and checksums its records.
std::uint64_t fingerprint(const std::string& text);
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t h = 1469598103934665603ull);

// Append-only file of checksummed records after a header naming the configuration.
//
// Layout (native byte order, every field 8 bytes): header = magic "ORBMCKP2", fingerprint,
// n_points, width, FNV-1a of those 32 bytes; then records = index, values[width], FNV-1a of the
// index and values. A record is valid only whole and with its checksum, so the log on disk is read
// as its longest valid prefix: whatever follows (a batch torn by a kill or a full disk, garbage) is
// cut off with ftruncate when the log is opened, before anything is appended. Each batch is
// appended with a single write() of bytes built in memory, then fsync'd.
class CheckpointLog {
 public:
  // Opens the log at `path` for appending, creating it if absent. An existing log is checked (one
  // streamed pass) and its invalid tail removed; std::invalid_argument if it belongs to another
  // configuration or grid or is in another format; std::runtime_error if it cannot be read or written.
  CheckpointLog(const std::string& path, std::uint64_t fingerprint, std::uint64_t n_points, std::uint64_t width);
  ~CheckpointLog();
  CheckpointLog(const CheckpointLog&) = delete;
  CheckpointLog& operator=(const CheckpointLog&) = delete;

  // Each valid record of the log as opened, in file order: its index (< n_points) and `width`
  // values, checksum-verified (whether they make sense is for the caller to judge). Streamed from
  // the file through a buffer of at most 4 MiB, however long the log.
  using RecordVisitor = std::function<void(std::uint64_t index, const double* values)>;
  void for_each_record(const RecordVisitor& visit) const;
  // Appends one record per index, `values` holding `width` doubles per index back to back, in one
  // write, and fsyncs. On failure the log is cut back to its last complete batch and runtime_error thrown.
  void append(const std::vector<std::size_t>& indices, const double* values);
  // Bytes cut off the end when the log was opened: a batch torn by a kill, or damage (records
  // after a damaged one are dropped too; their points are computed again).
  std::uint64_t dropped_bytes() const { return dropped_; }

 private:
  int fd_ = -1;
  std::uint64_t width_, n_points_, size_ = 0;  // size_: bytes of header and complete records on disk
  std::uint64_t dropped_ = 0;
  std::string path_;
  std::size_t read_at(char* p, std::size_t n, std::size_t at) const;
  // Reads records from the header up to byte `end`, visiting each if asked; returns where the
  // valid records end.
  std::size_t scan(std::size_t end, const RecordVisitor* visit) const;
};

// Installs `handler` for SIGINT and SIGTERM, each blocking both while it runs (and restarting
// interrupted calls), and puts the handling before into before_int and before_term. A signal the
// process was started ignoring (a background job of a script) stays ignored. StopOnSignal and the
// output files' clean-up (output_file.hpp) install theirs with it.
void catch_int_and_term(void (*handler)(int), struct sigaction& before_int, struct sigaction& before_term);

// While a StopOnSignal lives, SIGINT and SIGTERM do not end the process: the first is recorded
// (and the handling from before put back, so a second one ends the process at once) and sweep::run
// stops after the batch in flight, whose records are then in the checkpoint.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();  // finish(), if not called
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  static int received();  // the signal number, 0 if none (one guard at a time)
  // Puts the handling from before back, then returns the signal recorded until then (0 if none):
  // none is lost, since a later one goes to the handling put back.
  int finish();

 private:
  bool finished_ = false;
};

// A sweep stopped by a signal; what() says how much is saved where, or that nothing is (a run
// without a checkpoint: resumable() false). Exit status 128 + signal.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, std::size_t done, std::size_t total, const std::string& checkpoint);
  Interrupted(int signal, const std::string& what_happened);
  int signal() const { return signal_; }
  bool resumable() const { return resumable_; }

 private:
  int signal_;
  bool resumable_;
};

// Progress on stderr (points done, rate, ETA) unless silenced: on a terminal a bar redrawn at most
// five times a second; otherwise (a log file, mpirun's pipes) a line every 30 s, so a run shorter
// than that prints none.
class Progress {
 public:
  Progress(std::size_t total, std::size_t already_done, bool enabled);
  void update(std::size_t done);
  void finish();
  void note(const std::string& line);  // a line of its own, after the bar if one is drawn

 private:
  std::size_t total_, start_done_;
  bool enabled_, terminal_;
  double t0_, last_ = -1.0;
};

double wall_seconds();

// Runs compute(i) for every i with done[i] == 0, in ascending batches, writing results[i] and
// calling after_batch(indices) once per batch (from the calling thread). on_point(k), with k the
// points finished so far in this call, runs on thread 0 only (for a progress display). Returns
// false if a StopOnSignal recorded a signal (the batch in flight is finished first), true when
// every point is done.
// Record: any value type (a fixed array, or a vector whose width is chosen at run time).
template <class Record, class Compute, class AfterBatch, class OnPoint>
bool run_records(std::vector<Record>& results, std::vector<char>& done, Compute&& compute, int threads,
                 std::size_t batch_size, AfterBatch&& after_batch, OnPoint&& on_point) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < done.size(); ++i)
    if (!done[i]) todo.push_back(i);
  std::atomic<std::size_t> finished_points{0};
  for (std::size_t b = 0; b < todo.size(); b += batch_size) {
    if (StopOnSignal::received()) return false;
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
  return !StopOnSignal::received();
}

template <std::size_t K, class Compute, class AfterBatch, class OnPoint>
bool run(std::vector<std::array<double, K>>& results, std::vector<char>& done, Compute&& compute, int threads,
         std::size_t batch_size, AfterBatch&& after_batch, OnPoint&& on_point) {
  return run_records(results, done, compute, threads, batch_size, after_batch, on_point);
}

template <std::size_t K, class Compute, class AfterBatch>
bool run(std::vector<std::array<double, K>>& results, std::vector<char>& done, Compute&& compute, int threads,
         std::size_t batch_size, AfterBatch&& after_batch) {
  return run<K>(results, done, compute, threads, batch_size, after_batch, [](std::size_t) {});
}

}  // namespace orbmaint::sweep
