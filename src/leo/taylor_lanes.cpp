// src/leo/taylor_lanes.cpp: see taylor_lanes.hpp.
#include "taylor_lanes.hpp"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "orbmaint/io/leo/cvode_sliding.hpp"
#include "orbmaint/io/leo/lanes_setting.hpp"
#include "orbmaint/leo/simulate.hpp"

namespace orbmaint::leo {

namespace {

int lanes_from_cpu() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return 8;
  if (__builtin_cpu_supports("avx2")) return 4;
#endif
  return 2;  // SSE2 on x86-64; elsewhere the compiler's generic vectors
}

// The widths ORBMAINT_LANES may ask for (1: one run after another, without the kernel).
constexpr int kLaneSettings[] = {1, 2, 4, 8};

// ORBMAINT_LANES as a width, 0 when unset or empty, -1 when it is none of kLaneSettings.
int lanes_setting() {
  const char* env = std::getenv("ORBMAINT_LANES");
  if (!env || !*env) return 0;
  for (int w : kLaneSettings)
    if (std::string(env) == std::to_string(w)) return w;
  return -1;
}

// ORBMAINT_LANES, if set to a width this CPU can run; otherwise the CPU's widest.
int choose_lanes() {
  const int widest = widest_lanes(), asked = lanes_setting();
  return asked > 0 && asked <= widest ? asked : widest;
}

using Loop = detail::SlidingLoop<TaylorLeo>;

// Runs in flight per lane (see run_side_by_side).
constexpr int kRunsPerLane = 2;

// One lane: a run in progress, with its own integrator and loop.
struct Lane {
  std::size_t job;
  std::unique_ptr<TaylorLeo> integ;
  std::unique_ptr<Loop> loop;
  LaneJet jet{};
};

int lane_mode(Mode m) { return m == Mode::burn ? kLaneBurn : (m == Mode::slide ? kLaneSlide : kLaneCoast); }

bool goes_in_lanes(const RunJob& j) {
  return j.options.law == Law::sliding && j.options.integrator == IntegratorKind::taylor;
}

}  // namespace

void to_lane(TaylorLeo& integ, LaneJet& j) {
  const TaylorLeo::JetTask t = integ.jet_task();
  for (std::size_t i = 0; i < kStateSize; ++i) {
    j.x0[i] = t.x0[i];
    j.out[i] = integ.coefficients(i);
  }
  j.abs_tol = t.abs_tol;
  j.hint = t.hint;
  j.order = t.order;
  j.mode = lane_mode(t.mode);
  j.sin_alpha = t.sin_alpha;
  j.cos_alpha = t.cos_alpha;
  j.c_drag = t.c_drag;
  j.beta = t.beta;
  j.pbar = t.pbar;
  j.thrust_cap = t.thrust_cap;
}

JetKernel jet_kernel(int width) { return width == 8 ? jet_lanes_8 : (width == 4 ? jet_lanes_4 : jet_lanes_2); }

int widest_lanes() {
  static const int w = lanes_from_cpu();
  return w;
}

void check_lanes_setting() {
  if (lanes_setting() >= 0) return;
  throw InvalidInput("ORBMAINT_LANES", "must be 1, 2, 4 or 8 (SIMD lanes per thread; a width this CPU lacks falls back "
                                       "to its widest), not '" + std::string(std::getenv("ORBMAINT_LANES")) + "'");
}

int lane_width() {
  static const int w = choose_lanes();
  return w;
}

std::vector<Result> run_side_by_side(const std::vector<RunJob>& jobs, int width) {
  if (!(width == 1 || width == 2 || width == 4 || width == 8) || width > widest_lanes())
    throw std::invalid_argument("run_side_by_side: width must be 1, 2, 4 or 8 and at most " +
                                std::to_string(widest_lanes()) + " on this CPU");
  std::vector<Result> results(jobs.size());
  if (width == 1) {
    for (std::size_t i = 0; i < jobs.size(); ++i) results[i] = run_trajectory(jobs[i].problem, jobs[i].options);
    return results;
  }
  const JetKernel kernel = jet_kernel(width);

  // Up to kRunsPerLane * width runs are in flight. Each round takes one step of every one of them:
  // their jets are sorted by what the kernel has to compute (the mode's formulas, whether a step
  // hint may stop the jet early, the order) and handed over width at a time, so that a pass rarely
  // mixes modes or leaves lanes idle.
  const std::size_t in_flight = static_cast<std::size_t>(kRunsPerLane * width);
  std::vector<std::unique_ptr<Lane>> lanes;
  std::vector<std::unique_ptr<TaylorLeo>> spare;  // integrators of finished runs, for the next ones
  std::size_t next = 0;
  // A run that ends: its result, and its integrator to the spares (its loop, which refers to the
  // integrator, goes first).
  const auto finish = [&](Lane& lane) {
    results[lane.job] = lane.loop->finish();
    lane.loop.reset();
    spare.push_back(std::move(lane.integ));
  };
  // Fill free places with the next runs; runs that cannot go in a lane, or end before their first
  // step, are made at once.
  const auto refill = [&] {
    while (next < jobs.size() && lanes.size() < in_flight) {
      const std::size_t i = next++;
      const RunJob& j = jobs[i];
      if (!goes_in_lanes(j)) {
        results[i] = run_trajectory(j.problem, j.options);
        continue;
      }
      validate(j.problem, j.options);  // as simulate() does
      auto lane = std::make_unique<Lane>();
      lane->job = i;
      if (spare.empty()) {
        lane->integ = std::make_unique<TaylorLeo>(j.options.tol, kTaylorMaxStep);
      } else {
        lane->integ = std::move(spare.back());
        spare.pop_back();
        lane->integ->restart(j.options.tol, kTaylorMaxStep);
      }
      lane->loop = std::make_unique<Loop>(j.problem, j.options, *lane->integ, kTaylorSamplesPerStep);
      lane->loop->begin();
      if (!lane->loop->wants_step()) {
        finish(*lane);
        continue;
      }
      lanes.push_back(std::move(lane));
    }
  };

  refill();
  std::vector<LaneJet*> pointers;
  while (!lanes.empty()) {
    pointers.clear();
    for (auto& lane : lanes) {
      TaylorLeo& integ = *lane->integ;
      integ.begin_step();
      LaneJet& j = lane->jet;
      to_lane(integ, j);
      pointers.push_back(&j);
    }
    // (Insertion sort by precomputed keys: at most 16 entries, and no allocation.)
    int keys[kRunsPerLane * 8];
    for (std::size_t i = 0; i < pointers.size(); ++i) {
      LaneJet* const p = pointers[i];
      const int key = (p->mode * 2 + (p->hint > 0.0 ? 1 : 0)) * 64 + p->order;
      std::size_t k = i;
      for (; k > 0 && keys[k - 1] > key; --k) {
        keys[k] = keys[k - 1];
        pointers[k] = pointers[k - 1];
      }
      keys[k] = key;
      pointers[k] = p;
    }
    for (std::size_t at = 0; at < pointers.size(); at += static_cast<std::size_t>(width))
      kernel(pointers.data() + at, static_cast<int>(std::min(pointers.size() - at, static_cast<std::size_t>(width))));
    // Each run finishes its step on its own; a finished run leaves its place to the next.
    for (std::size_t k = 0; k < lanes.size();) {
      Lane& lane = *lanes[k];
      lane.integ->jet_done(lane.jet.used);
      lane.integ->end_step(lane.loop->t_final());
      lane.loop->after_step();
      if (lane.loop->wants_step()) {
        ++k;
        continue;
      }
      finish(lane);
      lanes.erase(lanes.begin() + static_cast<long>(k));
    }
    refill();
  }
  return results;
}

}  // namespace orbmaint::leo
