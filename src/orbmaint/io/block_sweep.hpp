// orbmaint/io/block_sweep.hpp: a sweep over a grid in blocks, on one process or a team of them.
//
// A block is a run of points that is made durable and written as a unit (a catalogue's block is
// one configuration's bands, one chunk of its file). Blocks are computed in batches: the points of
// a batch run over an OpenMP pool with dynamic scheduling, and the batch's values go to on_done on
// the calling thread of rank 0, which logs and writes them. Memory holds the batches in flight,
// never the grid. On a team (MPI ranks) rank 0 coordinates: it hands out batches of not-yet-done
// blocks in ascending order to whichever rank asks, its own computing thread included (batches
// shrink towards the end, so ranks finish together although points differ in cost by 10x and
// more), and receives their values. A point's values depend only on (block, point), so the results never depend on the
// number of threads or ranks, nor on the order in which blocks finish.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "orbmaint/io/team.hpp"

namespace orbmaint::sweep {

// A point of a block grid: the block and its index in the block.
struct PointRef {
  std::size_t block, index;
};

struct BlockGrid {
  std::size_t blocks = 0;
  std::size_t width = 0;                              // doubles per point
  std::function<std::size_t(std::size_t)> points_in;  // points of block k
  // The values of points (block, index in block), each into its width doubles of out, back to
  // back. Pure (a point's values depend only on its block and index, never on the points it is
  // computed with); runs on the pool's threads, on any rank.
  std::function<void(const std::vector<PointRef>& points, double* out)> compute;
  // Points per compute call at most (a compute that makes several runs side by side wants many);
  // a batch is cut into calls across blocks by call_starts().
  std::size_t group = 1;
};

// Where the calls of a batch of `total` points on `threads` threads begin, and `total` last: each
// takes at most `group` points and a quarter of a thread's share of what is left, so calls shrink
// towards the end of the batch, where the threads meet and a thread computing the last call is
// alone; but at least min(16, group) points, and a shorter rest joins the call before it.
std::vector<std::size_t> call_starts(std::size_t total, int threads, std::size_t group);

// Finished blocks, ascending, with their values back to back (points_in(k) * width doubles each).
using BlocksDone = std::function<void(const std::vector<std::size_t>& blocks, const std::vector<double>& values)>;

struct BlockRun {
  int threads = 1;
  std::size_t batch_points = 1000;                      // points per batch at most (a batch has at least one block)
  Team* team = nullptr;                                 // nullptr: this process alone
  BlocksDone on_done;                                   // rank 0 only
  std::function<void(std::size_t points)> on_progress;  // rank 0: points finished so far in this call
};

// Computes every block k with done[k] == 0 (done: rank 0's; other ranks pass anything). Returns
// false if a StopOnSignal recorded a signal before the last batch was handed out (the batches in
// flight are finished and handed to on_done first), true when every block is done. An exception from compute (any rank) or on_done stops the
// handing out; once every rank is back it is rethrown on rank 0 as std::runtime_error (the other
// ranks return).
bool run_blocks(const BlockGrid& grid, const std::vector<char>& done, const BlockRun& run);

}  // namespace orbmaint::sweep
