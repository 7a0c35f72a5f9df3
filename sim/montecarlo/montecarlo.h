#pragma once
// Monte Carlo batches of closed-loop flights: a sweep of planner variants x disturbance levels x
// N seeded trials, run in parallel worker threads, recorded one JSON line per trial.
//
// Trial enumeration (fixed, independent of jobs and shards): for variant v (0..V-1), level l
// (0..L-1) and trial number k (0..N-1) the trial index is i = (v * L + l) * N + k (with counts
// per cell, SweepConfig::TrialsAt: the cells in (v, l) order, each a run of its N_vl trials, which
// is the same when every N_vl = N); trials run k-major (trial k of every cell before trial k + 1 of
// any). The flight seed is DeriveSeed(sweep seed, k): trial k uses the same seed in every variant
// and level (common random numbers), so cells differ only by their config, which makes comparisons
// between planners fairer (paired) than independent seeds would. A shard K/N runs the trials
// with i mod N == K - 1. Results do not depend on the number of jobs or on sharding because
// each flight is a pure function of (cell config, seed) (latency is charged in sim time; the
// shipped sweeps lift planner.max_time_ms so that the expansion budget, not wall time, binds).
//
// Files of a batch directory DIR:
//   sweep.json     the resolved sweep, the hash of every cell's resolved scenario config and the
//                  shard; --resume and merge refuse a directory whose hash differs.
//   trials.jsonl   one line per finished trial (appended with one write, flushed at once; a
//                  killed run loses only the trials in flight; --resume drops a truncated last
//                  line and runs what is missing).
//   summary.json, summary.csv, funnels.csv, pairs.csv   aggregates, always recomputed from
//                  trials.jsonl (pairs.csv: paired crash comparisons, sim/montecarlo/aggregates.h).
//   cells/<variant>/<level>/scenario.yaml   each cell's effective scenario (ResolveScenario:
//                  the world's start and goal, absolute paths, the cell's sets applied) with the
//                  seed of trial 0; trial k flies it with the `seed` of its trials.jsonl line:
//                  `quadloop run --config cells/V/L/scenario.yaml --seed S`.
//
// A trial line holds what the flight is, plus one `timing` object (wall time, planning wall
// time, real-time factor, deadline overruns: what the machine measured). Two runs of one trial
// give the same line apart from `timing` (WithoutTiming), whatever the jobs, shards or load.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/montecarlo/aggregates.h"
#include "sim/montecarlo/batch_files.h"
#include "sim/montecarlo/cells.h"
#include "sim/montecarlo/trial.h"
#include "sim/scenario/sweep_config.h"

// The parts, by role: cells.h (sweep cells, trial enumeration, shards), trial.h (one flight and
// its record), batch_files.h (the files of a batch directory, resume and merge checks),
// runner.h (the worker pool), aggregates.h (rates, intervals, quantiles, summary and funnels).

namespace quadloop::sim {

struct MonteCarloOptions {
  std::string out_dir = "out/montecarlo";
  int jobs = 0;                      // worker threads; 0: all cores
  bool resume = false;               // skip trials already in out_dir/trials.jsonl
  int shard_index = 1;               // K of K/N
  int shard_count = 1;               // N of K/N
  std::vector<std::string> sets;     // --set scenario overrides for every trial
  bool progress = true;              // progress bar on stderr
  std::int64_t max_new_trials = -1;  // >= 0: start at most this many (tests: a simulated kill)
  const std::atomic<bool>* cancel = nullptr;  // set: no new trials start
};

struct MonteCarloStats {
  std::int64_t total = 0;    // trials of this shard
  std::int64_t skipped = 0;  // already recorded (resume)
  std::int64_t ran = 0;      // flown in this call
  std::int64_t crashes = 0;  // among `ran`
  std::int64_t errors = 0;   // among `ran`
  double wall_s = 0.0;
};

/// Runs (or resumes) the batch into options.out_dir, then writes the aggregates.
/// `sweep_source` is the sweep file's path (recorded). Throws UserError for bad input, a
/// mismatched directory on resume, or an existing batch without resume.
MonteCarloStats RunMonteCarlo(const SweepConfig& sweep, const std::string& sweep_source,
                              const MonteCarloOptions& options);

/// Merges batch directories (shards) into `out_dir`: refuses mismatched sweeps and duplicate
/// trials; writes sweep.json, trials.jsonl (sorted by index) and the aggregates. Returns the
/// number of trials merged; `missing` (optional) gets how many of the sweep are absent.
std::int64_t MergeMonteCarlo(const std::vector<std::string>& dirs, const std::string& out_dir,
                             std::int64_t* missing = nullptr);

}  // namespace quadloop::sim
