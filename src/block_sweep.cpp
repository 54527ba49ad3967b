// src/block_sweep.cpp: see block_sweep.hpp.
#include "orbmaint/io/block_sweep.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "orbmaint/io/sweep.hpp"

namespace orbmaint::sweep {

std::vector<std::size_t> call_starts(std::size_t total, int threads, std::size_t group) {
  const std::size_t threads_n = static_cast<std::size_t>(std::max(threads, 1));
  const std::size_t most = std::max<std::size_t>(group, 1), least = std::min<std::size_t>(most, 16);
  std::vector<std::size_t> starts;
  for (std::size_t at = 0; at < total;) {
    starts.push_back(at);
    const std::size_t left = total - at;
    std::size_t take = std::min(left, std::clamp((left + 4 * threads_n - 1) / (4 * threads_n), least, most));
    if (left - take < least) take = left;  // (no call shorter than least after this one)
    at += take;
  }
  starts.push_back(total);
  return starts;
}

namespace {

// Message tags between rank 0 and the others.
enum Tag : int {
  kReport = 1,  // to rank 0: the last batch's blocks and values (empty at first), and a request for more
  kFailed = 2,  // to rank 0: the last batch failed; the text is the reason
  kWork = 3,    // from rank 0: the blocks of the next batch (none: stop)
};

// The values of a batch, computed on this process's pool.
std::vector<double> compute_batch(const BlockGrid& grid, const std::vector<std::size_t>& blocks, int threads,
                                  const std::function<void(std::size_t)>& on_point) {
  // The batch's points in order, cut into calls by call_starts().
  std::vector<PointRef> points;
  for (std::size_t k : blocks)
    for (std::size_t j = 0; j < grid.points_in(k); ++j) points.push_back({k, j});
  const std::size_t total = points.size();
  const std::vector<std::size_t> starts = call_starts(total, threads, grid.group);
  std::vector<double> values(total * grid.width);
  std::exception_ptr error;
  std::atomic<std::size_t> finished{0};
  const long n = static_cast<long>(starts.size() - 1);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long c = 0; c < n; ++c) {
    const std::size_t first = starts[static_cast<std::size_t>(c)], last = starts[static_cast<std::size_t>(c) + 1];
    try {
      grid.compute(
          std::vector<PointRef>(points.begin() + static_cast<long>(first), points.begin() + static_cast<long>(last)),
          values.data() + first * grid.width);
    } catch (...) {
#pragma omp critical(orbmaint_block_sweep_error)
      if (!error) error = std::current_exception();
    }
    const std::size_t k = finished += last - first;
    if (on_point && omp_get_thread_num() == 0) on_point(k);
  }
  if (error) std::rethrow_exception(error);
  return values;
}

std::string what_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown error";
  }
}

// [count][block ids][values], native byte order (every rank runs the same build).
std::string encode_report(const std::vector<std::size_t>& blocks, const std::vector<double>& values) {
  const std::uint64_t count = blocks.size();
  std::string out(8 * (1 + blocks.size()) + 8 * values.size(), '\0');
  std::memcpy(out.data(), &count, 8);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const std::uint64_t k = blocks[i];
    std::memcpy(out.data() + 8 * (1 + i), &k, 8);
  }
  if (!values.empty()) std::memcpy(out.data() + 8 * (1 + blocks.size()), values.data(), 8 * values.size());
  return out;
}

void decode_report(const BlockGrid& grid, const std::string& bytes, std::vector<std::size_t>& blocks,
                   std::vector<double>& values) {
  std::uint64_t count = 0;
  if (bytes.size() < 8) throw std::runtime_error("a rank sent a malformed report");
  std::memcpy(&count, bytes.data(), 8);
  if (bytes.size() < 8 * (1 + count)) throw std::runtime_error("a rank sent a malformed report");
  blocks.resize(count);
  std::size_t points = 0;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint64_t k = 0;
    std::memcpy(&k, bytes.data() + 8 * (1 + i), 8);
    if (k >= grid.blocks) throw std::runtime_error("a rank reported a block that does not exist");
    blocks[i] = k;
    points += grid.points_in(k);
  }
  if (bytes.size() != 8 * (1 + count) + 8 * points * grid.width)
    throw std::runtime_error("a rank sent a report of the wrong size");
  values.resize(points * grid.width);
  if (!values.empty()) std::memcpy(values.data(), bytes.data() + 8 * (1 + count), 8 * values.size());
}

std::string encode_ids(const std::vector<std::size_t>& blocks) {
  std::string out(8 * blocks.size(), '\0');
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const std::uint64_t k = blocks[i];
    std::memcpy(out.data() + 8 * i, &k, 8);
  }
  return out;
}

std::vector<std::size_t> decode_ids(const std::string& bytes) {
  std::vector<std::size_t> blocks(bytes.size() / 8);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    std::uint64_t k = 0;
    std::memcpy(&k, bytes.data() + 8 * i, 8);
    blocks[i] = k;
  }
  return blocks;
}

// The next batch from `pending` (ascending): blocks until `target` points, at least one.
std::vector<std::size_t> take_batch(const BlockGrid& grid, const std::vector<std::size_t>& pending, std::size_t& next,
                                    std::size_t target) {
  std::vector<std::size_t> batch;
  std::size_t points = 0;
  while (next < pending.size() && (batch.empty() || points + grid.points_in(pending[next]) <= target)) {
    points += grid.points_in(pending[next]);
    batch.push_back(pending[next++]);
  }
  return batch;
}

bool run_alone(const BlockGrid& grid, const std::vector<std::size_t>& pending, const BlockRun& run) {
  std::size_t next = 0, finished = 0;
  while (next < pending.size()) {
    if (StopOnSignal::received()) return false;
    const std::vector<std::size_t> batch = take_batch(grid, pending, next, run.batch_points);
    const std::vector<double> values = compute_batch(grid, batch, run.threads, [&](std::size_t k) {
      if (run.on_progress) run.on_progress(finished + k);
    });
    finished += values.size() / std::max<std::size_t>(grid.width, 1);
    run.on_done(batch, values);
    if (run.on_progress) run.on_progress(finished);
  }
  return true;  // every block done (a signal after the last batch does not stop the file)
}

// Rank 0's own share of the work: a thread that computes the batches handed to it, as another rank
// would, so that rank 0's cores compute too while its main thread coordinates (only the main thread
// calls MPI).
class LocalWorker {
 public:
  LocalWorker(const BlockGrid& grid, int threads) : grid_(grid), threads_(threads), thread_([this] { loop(); }) {}
  ~LocalWorker() {
    give({});
    thread_.join();
  }
  // The next batch (empty: stop).
  void give(std::vector<std::size_t> batch) {
    std::lock_guard<std::mutex> lock(m_);
    if (stopped_) return;
    stopped_ = batch.empty();
    inbox_ = std::move(batch);
    has_work_ = true;
    cv_.notify_all();
  }
  // Its report, if it has one (waiting up to `pause` for it).
  bool take(int& tag, std::string& report, std::chrono::microseconds pause) {
    std::unique_lock<std::mutex> lock(m_);
    if (!cv_.wait_for(lock, pause, [this] { return has_report_; })) return false;
    tag = tag_;
    report = std::move(report_);
    has_report_ = false;
    return true;
  }

 private:
  void loop() {
    std::string report = encode_report({}, {});  // the first "report" asks for work, as a rank's does
    int tag = kReport;
    for (;;) {
      std::vector<std::size_t> batch;
      {
        std::unique_lock<std::mutex> lock(m_);
        report_ = std::move(report);
        tag_ = tag;
        has_report_ = true;
        cv_.notify_all();
        cv_.wait(lock, [this] { return has_work_; });
        has_work_ = false;
        batch = std::move(inbox_);
      }
      if (batch.empty()) return;
      try {
        report = encode_report(batch, compute_batch(grid_, batch, threads_, nullptr));
        tag = kReport;
      } catch (...) {
        report = what_of(std::current_exception());
        tag = kFailed;
      }
    }
  }
  const BlockGrid& grid_;
  int threads_;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::size_t> inbox_;
  std::string report_;
  int tag_ = kReport;
  bool has_work_ = false, has_report_ = false, stopped_ = false;
  std::thread thread_;  // last: started once everything above exists
};

bool coordinate(const BlockGrid& grid, const std::vector<std::size_t>& pending, const BlockRun& run) {
  Team& team = *run.team;
  constexpr int kLocal = -1;                                          // the sender id of rank 0's own worker thread
  const std::size_t workers = static_cast<std::size_t>(team.size());  // the other ranks and rank 0's thread
  std::size_t unassigned = 0;                                         // points of the blocks not handed out yet
  for (std::size_t k : pending) unassigned += grid.points_in(k);
  std::size_t next = 0, finished = 0, active = workers;
  std::string error;
  std::vector<std::size_t> blocks;
  std::vector<double> values;
  LocalWorker local(grid, run.threads);
  while (active > 0) {
    // The next report, from rank 0's thread or any rank, waiting without spinning.
    int from = kLocal, tag = 0;
    std::string msg;
    for (auto pause = std::chrono::microseconds(20); !local.take(tag, msg, pause);) {
      if (team.poll(-1, from, tag, msg)) break;
      pause = std::min(pause * 2, std::chrono::microseconds(2000));
    }
    if (tag == kFailed && error.empty()) error = msg.empty() ? "a rank failed" : msg;
    if (tag == kReport && error.empty()) {
      try {
        decode_report(grid, msg, blocks, values);
        if (!blocks.empty()) {
          run.on_done(blocks, values);
          finished += values.size() / std::max<std::size_t>(grid.width, 1);
          if (run.on_progress) run.on_progress(finished);
        }
      } catch (...) {
        error = what_of(std::current_exception());
      }
    }
    // Guided: a quarter of each worker's share of what is left, so the last batches are small.
    std::vector<std::size_t> batch;
    if (error.empty() && !StopOnSignal::received() && next < pending.size()) {
      batch = take_batch(grid, pending, next, std::clamp<std::size_t>(unassigned / (4 * workers), 1, run.batch_points));
      for (std::size_t k : batch) unassigned -= grid.points_in(k);
    }
    if (batch.empty()) --active;
    if (from == kLocal) local.give(std::move(batch));
    else team.send(from, kWork, encode_ids(batch));
  }
  if (!error.empty()) throw std::runtime_error(error);
  return next == pending.size();  // every block handed out came back: all done
}

void work(const BlockGrid& grid, const BlockRun& run) {
  Team& team = *run.team;
  std::string report = encode_report({}, {});
  int tag = kReport;
  for (;;) {
    team.send(0, tag, report);
    int from = 0, reply = 0;
    const std::vector<std::size_t> batch = decode_ids(team.receive(0, from, reply));
    if (batch.empty()) return;
    try {
      report = encode_report(batch, compute_batch(grid, batch, run.threads, nullptr));
      tag = kReport;
    } catch (...) {
      report = what_of(std::current_exception());
      tag = kFailed;
    }
  }
}

}  // namespace

bool run_blocks(const BlockGrid& grid, const std::vector<char>& done, const BlockRun& run) {
  if (run.team && run.team->size() > 1 && run.team->rank() != 0) {
    work(grid, run);
    return true;
  }
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < grid.blocks; ++k)
    if (!done[k]) pending.push_back(k);
  if (run.team && run.team->size() > 1) return coordinate(grid, pending, run);
  return run_alone(grid, pending, run);
}

}  // namespace orbmaint::sweep
