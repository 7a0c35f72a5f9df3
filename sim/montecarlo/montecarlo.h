#pragma once
// Monte Carlo batches of closed-loop flights: a sweep of planner variants x disturbance levels x
// N seeded trials, run in parallel worker threads, recorded one JSON line per trial.
//
// Trial enumeration (fixed, independent of jobs and shards): for variant v (0..V-1), level l
// (0..L-1) and trial number k (0..N-1) the trial index is i = (v * L + l) * N + k. The flight
// seed is DeriveSeed(sweep seed, k): trial k uses the same seed in every variant and level
// (common random numbers), so cells differ only by their config, which makes comparisons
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
//   summary.json, summary.csv, funnels.csv   aggregates, always recomputed from trials.jsonl.
//   cells/<variant>/<level>/scenario.yaml   each cell's effective scenario (ResolveScenario:
//                  the world's start and goal, absolute paths, the cell's sets applied) with the
//                  seed of trial 0; trial k flies it with the `seed` of its trials.jsonl line:
//                  `quadloop run --config cells/V/L/scenario.yaml --seed S`.
//
// A trial line holds what the flight is, plus one `timing` object (wall time, planning wall
// time, real-time factor, deadline overruns: what the machine measured). Two runs of one trial
// give the same line apart from `timing` (WithoutTiming), whatever the jobs, shards or load.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/sweep_config.h"
#include "sim/scenario/scenario.h"

namespace quadloop::sim {



/// Number of progress bins of the funnel data (s in [0, 1] along start -> goal).
constexpr int kFunnelBins = 50;

/// Loads a sweep file strictly (unknown keys, wrong types, bad ranges: ConfigError naming the
/// file, key, value and what is allowed). `sets` override sweep keys (not scenario keys).
SweepConfig LoadSweep(const std::string& path, const std::vector<std::string>& sets = {});

/// A sweep as JSON (the `sweep` member of sweep.json).
nlohmann::ordered_json SweepToJson(const SweepConfig& sweep);

/// "K/N" -> (K, N), 1 <= K <= N. Throws UserError naming the value and what is allowed.
std::pair<int, int> ParseShard(const std::string& text);

/// One cell of the sweep: a variant x level, with its resolved scenario (seed not yet set).
struct SweepCell {
  int variant = 0;
  int level = 0;
  std::string variant_name;
  std::string level_name;
  ScenarioConfig config;     // effective scenario (ResolveScenario), or as composed if that failed
  std::string config_hash;   // 16 hex digits, FNV-1a of the composed config JSON without seed
                             // (before ResolveScenario, so batches of earlier versions resume)
  std::string resolve_error;  // why ResolveScenario failed (its trials record outcome "error")
};

/// Resolves every cell: base scenario + sweep sets + variant sets + level sets + `cli_sets`
/// (last wins), then ResolveScenario (loads each cell's world). Throws ConfigError (the message
/// names the cell) on any bad override; a world that does not load is left to the trials.
std::vector<SweepCell> ResolveCells(const SweepConfig& sweep,
                                    const std::vector<std::string>& cli_sets);

/// Trial i of the fixed enumeration.
struct TrialId {
  std::int64_t index = 0;
  int variant = 0;
  int level = 0;
  int trial = 0;             // k, 0..trials-1
  std::uint64_t seed = 0;    // DeriveSeed(sweep.seed, k)
};
TrialId TrialOf(const SweepConfig& sweep, std::int64_t index);
std::int64_t TotalTrials(const SweepConfig& sweep);

/// Per-trial funnel data and the decimated path, collected from the log rows of one flight.
struct TrialTrace {
  std::vector<double> tracking_max_m;     // kFunnelBins, NaN: bin not visited
  std::vector<double> ref_clearance_min_m;  // kFunnelBins, NaN: bin not visited
  std::vector<std::array<double, 2>> path_xy;  // every path_sample_s, plus the last point
};

/// Flies trial `id` of `cell` and returns its jsonl record (never throws for a failing flight:
/// a std::exception becomes outcome "error" with its message).
nlohmann::ordered_json RunTrial(const SweepConfig& sweep, const SweepCell& cell, const TrialId& id);

/// Path of cell `cell`'s scenario record in batch directory `dir`.
std::string CellScenarioPath(const std::string& dir, const SweepCell& cell);

struct MonteCarloOptions {
  std::string out_dir = "out/montecarlo";
  int jobs = 0;                        // worker threads; 0: all cores
  bool resume = false;                 // skip trials already in out_dir/trials.jsonl
  int shard_index = 1;                 // K of K/N
  int shard_count = 1;                 // N of K/N
  std::vector<std::string> sets;       // --set scenario overrides for every trial
  bool progress = true;                // progress bar on stderr
  std::int64_t max_new_trials = -1;    // >= 0: start at most this many (tests: a simulated kill)
  const std::atomic<bool>* cancel = nullptr;  // set: no new trials start
};

struct MonteCarloStats {
  std::int64_t total = 0;     // trials of this shard
  std::int64_t skipped = 0;   // already recorded (resume)
  std::int64_t ran = 0;       // flown in this call
  std::int64_t crashes = 0;   // among `ran`
  std::int64_t errors = 0;    // among `ran`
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

/// Reads DIR/trials.jsonl (complete lines only) into records.
std::vector<nlohmann::json> ReadTrials(const std::string& dir);

/// Recomputes summary.json, summary.csv and funnels.csv of DIR from its sweep.json and
/// trials.jsonl.
void WriteAggregates(const std::string& dir);

/// Wilson score interval of `successes` out of `n` at normal quantile z (95 %: 1.959964).
/// n == 0 gives [0, 1].
std::pair<double, double> WilsonInterval(std::int64_t successes, std::int64_t n,
                                         double z = 1.959963984540054);

/// Quantile q in [0, 1] of `values` by linear interpolation between order statistics
/// (Hyndman-Fan type 7, numpy's default). Empty: NaN.
double Quantile(std::vector<double> values, double q);

/// Runs tools/plot_montecarlo.py on DIR with /usr/bin/python3. Returns false (and prints a
/// warning on stderr) on failure.
bool PlotMonteCarlo(const std::string& dir);

}  // namespace quadloop::sim
