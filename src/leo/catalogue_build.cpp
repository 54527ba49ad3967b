// src/leo/catalogue_build.cpp: a catalogue computed block by block into its file (see catalogue.hpp).
#include <unistd.h>

#include <omp.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

#include "orbmaint/io/block_sweep.hpp"
#include "orbmaint/io/leo/catalogue.hpp"
#include "orbmaint/io/leo/catalogue_file.hpp"
#include "orbmaint/io/output_file.hpp"
#include "orbmaint/io/sweep.hpp"
#include "orbmaint/version.hpp"

namespace orbmaint::leo {

namespace {

// Points per compute call: enough runs to keep the lanes of run_side_by_side busy to the end of a
// call (runs differ in length), few enough to share a batch among the threads.
constexpr std::size_t kPointsPerCall = 64;

// The per-block bookkeeping of rank 0: written, counted, done.
struct Tally {
  const CatalogueSpec& spec;
  CatalogueWriter& writer;
  std::vector<char> done;
  CatalogueSummary summary;
  std::size_t points_done = 0;

  void record(std::size_t k, const double* values) {
    const Block b = block_of(spec, k);
    writer.write_block(k, values);
    const std::size_t w = spec.layout().width();
    for (std::size_t j = 0; j < b.bands; ++j) {
      const double* q = values + j * w;
      const int status = static_cast<int>(q[kStatus]);
      if (status < 0 || status > 4) throw std::logic_error("catalogue point with an impossible status");
      ++summary.status_counts[static_cast<std::size_t>(status)];
      if (status == kOk && q[kErrEst] > summary.max_err_est_ok) summary.max_err_est_ok = q[kErrEst];
    }
    done[k] = 1;
    points_done += b.bands;
  }
};

// Gathers the checkpoint's records, in file order, into whole blocks. The records of a block were
// appended together, in band order; a block cut short (a torn last batch) or holding a record that
// cannot be a computed point is left to be recomputed.
class BlockReplay {
 public:
  explicit BlockReplay(Tally& t) : t_(t), layout_(t.spec.layout()) {}
  void add(std::uint64_t index, const double* values) {
    const std::size_t nb = t_.spec.n_band(), per = blocks_per_config(t_.spec);
    const std::size_t config = index / nb, band = index % nb;
    const std::size_t k = config * per + band / kBlockBands, j = band % kBlockBands;
    if (k != block_ || j != next_) {
      block_ = j == 0 ? k : kNone;
      next_ = 0;
      values_.clear();
      plausible_ = true;
      if (block_ == kNone) return;
    }
    const std::size_t w = layout_.width();
    plausible_ = plausible_ && plausible_values(layout_, PointValues(values, values + w));
    values_.insert(values_.end(), values, values + w);
    if (++next_ == block_of(t_.spec, k).bands) {
      if (plausible_ && !t_.done[k]) t_.record(k, values_.data());
      block_ = kNone;
    }
  }

 private:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  Tally& t_;
  RecordLayout layout_;
  std::size_t block_ = kNone, next_ = 0;
  bool plausible_ = true;
  std::vector<double> values_;
};

sweep::BlockGrid grid_of(const CatalogueSpec& spec) {
  sweep::BlockGrid g;
  g.blocks = block_count(spec);
  g.width = spec.layout().width();
  g.points_in = [&spec](std::size_t k) { return block_of(spec, k).bands; };
  g.compute = [&spec](const std::vector<sweep::PointRef>& refs, double* out) {
    std::vector<PointIndex> points;
    for (const sweep::PointRef& r : refs) {
      const Block b = block_of(spec, r.block);
      points.push_back({b.config, b.first_band + r.index});
    }
    for (const PointValues& v : compute_points(spec, points)) out = std::copy(v.begin(), v.end(), out);
  };
  g.group = kPointsPerCall;
  return g;
}

// Rank 0, or the process alone: checks, the checkpoint, the sweep, the file.
CatalogueSummary build_here(const CatalogueSpec& spec, const BuildOptions& opt, sweep::Team* team,
                            const std::function<void()>& started) {
  const std::string checkpoint = opt.out + ".checkpoint";
  // Checked and locked before any work; the checkpoint is ours to keep or remove only under the lock.
  io::OutputFiles outputs({{"out", opt.out, {checkpoint}}}, opt.inputs);
  // Over the outputs' handler, not under it: the first SIGINT or SIGTERM only stops the sweep after
  // the batch in flight (the temporary file stays, to be completed or removed as the build ends);
  // a second one finds the outputs' handler back, which removes the temporary and ends the process.
  sweep::StopOnSignal stop_on_signal;
  const bool have_checkpoint = ::access(checkpoint.c_str(), F_OK) == 0;
  if (outputs.exists(0) && !opt.force && !(opt.resume && have_checkpoint))
    throw InvalidInput("out", "'" + opt.out + "' exists" +
                                  (opt.resume ? " and there is no checkpoint '" + checkpoint + "' to resume" : "") +
                                  ": use --force to replace it");
  if (have_checkpoint && !opt.resume && !opt.force)
    throw InvalidInput("out", "a checkpoint '" + checkpoint + "' exists: use --resume to continue it or --force");
  if (have_checkpoint && opt.force && !opt.resume) {
    if (std::remove(checkpoint.c_str()) != 0) throw std::runtime_error("cannot remove '" + checkpoint + "'");
  }

  const std::size_t n = spec.n_config() * spec.n_band();
  // The checkpoint belongs to what the points depend on: the run file without its name and
  // description, which only label the file (editing them does not stop a resume).
  nlohmann::json computed = spec.resolved;
  computed.erase("name");
  computed.erase("description");
  const std::uint64_t fp = sweep::fingerprint(computed.dump() + "|" + kVersion);
  const RecordLayout layout = spec.layout();
  // The checkpoint first (it holds the work; on a full disk it must get the space), then the file.
  std::unique_ptr<sweep::CheckpointLog> log;
  try {
    log = std::make_unique<sweep::CheckpointLog>(checkpoint, fp, n, layout.width());
  } catch (const std::invalid_argument& e) {
    throw InvalidInput("resume", e.what());
  }
  CatalogueWriter writer(outputs.begin_in_place(0), spec);
  Tally tally{spec, writer, std::vector<char>(block_count(spec), 0), {}, 0};
  tally.summary.points = n;
  // The checkpoint's whole blocks go straight into the file; only the rest is computed.
  {
    BlockReplay replay(tally);
    log->for_each_record([&](std::uint64_t i, const double* v) { replay.add(i, v); });
  }
  io::sync_directory(io::directory_of(checkpoint));
  started();

  sweep::Progress progress(n, tally.points_done, !opt.quiet);
  if (log->dropped_bytes() > 0 && !opt.quiet)
    progress.note("orbmaint: checkpoint '" + checkpoint + "': its last " + std::to_string(log->dropped_bytes()) +
                  " bytes were incomplete or damaged (a run stopped while writing leaves an incomplete batch) and "
                  "are dropped; their points are computed again");
  const std::size_t resumed = tally.points_done;
  tally.summary.resumed = resumed;
  sweep::BlockRun run;
  run.threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  run.batch_points = opt.batch;
  run.team = team;
  run.on_done = [&](const std::vector<std::size_t>& blocks, const std::vector<double>& values) {
    std::vector<std::size_t> points;
    for (std::size_t k : blocks) {
      const Block b = block_of(spec, k);
      for (std::size_t j = 0; j < b.bands; ++j) points.push_back(b.config * spec.n_band() + b.first_band + j);
    }
    log->append(points, values.data());  // durable first, then into the file
    const double* v = values.data();
    for (std::size_t k : blocks) {
      tally.record(k, v);
      v += block_of(spec, k).bands * layout.width();
    }
  };
  bool told = false;  // a signal's notice, once: the batch in flight may take a while
  run.on_progress = [&](std::size_t k) {
    progress.update(resumed + k);
    if (const int sig = sweep::StopOnSignal::received(); sig != 0 && !told && !opt.quiet) {
      told = true;
      progress.note(std::string("orbmaint: ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") +
                    ": finishing the points in flight and saving them (a second signal ends the run at once)");
    }
  };
  const bool complete = sweep::run_blocks(grid_of(spec), tally.done, run);
  progress.update(tally.points_done);
  progress.finish();
  if (!complete) throw sweep::Interrupted(sweep::StopOnSignal::received(), tally.points_done, n, checkpoint);
  writer.close();
  outputs.sync_in_place(0);
  outputs.commit();
  log.reset();
  std::remove(checkpoint.c_str());
  io::sync_directory(io::directory_of(checkpoint));
  return tally.summary;
}

}  // namespace

CatalogueSummary build_catalogue(const CatalogueSpec& spec, const BuildOptions& opt) {
  sweep::Team* team = opt.team && opt.team->size() > 1 ? opt.team : nullptr;
  if (!team) return build_here(spec, opt, nullptr, [] {});
  if (team->rank() != 0) {
    sweep::StopOnSignal stop_on_signal;  // a signal stops the sweep, not the process (rank 0's: build_here)
    // Rank 0 checks the outputs and reads the checkpoint; the others start only if it could. They
    // end quietly with status 0: rank 0 reports, and its status is the job's (mpirun returns the
    // first non-zero one, and a non-zero one from here could end the job before rank 0 said why).
    if (team->broadcast(0) != 0) throw sweep::QuietExit{};
    sweep::run_blocks(
        grid_of(spec), {},
        sweep::BlockRun{opt.threads > 0 ? opt.threads : omp_get_max_threads(), opt.batch, team, nullptr, nullptr});
    team->broadcast(0);  // the end, with rank 0's
    throw sweep::QuietExit{};
  }
  try {
    CatalogueSummary s = build_here(spec, opt, team, [&] { team->broadcast(0); });
    team->broadcast(0);
    return s;
  } catch (...) {
    // Before the sweep the others wait for the start, after it (every rank is back) for the end.
    team->broadcast(1);
    throw;
  }
}

}  // namespace orbmaint::leo
