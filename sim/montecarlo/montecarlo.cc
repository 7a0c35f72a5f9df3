#include "sim/montecarlo/montecarlo.h"

#include <algorithm>
#include <stdexcept>

#include "sim/montecarlo/runner.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

SweepConfig ValidatedSweep(const SweepConfig& sweep_in, const std::string& sweep_source) {
  SweepConfig sweep = sweep_in;
  try {
    sweep.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(sweep_source + ": " + e.what());
  }
  return sweep;
}

void CheckOptions(const MonteCarloOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count) {
    throw UserError("--shard " + std::to_string(options.shard_index) + "/" +
                    std::to_string(options.shard_count) + ": allowed K/N with 1 <= K <= N");
  }
  if (options.jobs < 0) {
    throw UserError("--jobs " + std::to_string(options.jobs) + ": allowed >= 1 (0: all cores)");
  }
}

// The shard's trials not yet recorded, trial k of every cell before trial k + 1 of any (then by
// index), at most options.max_new_trials of them; counts the shard's trials and the recorded ones
// into `stats`. The order makes a batch stopped early hold whole pairs: every cell has flown its
// first k trials, so the paired comparisons use them all.
std::vector<std::int64_t> PendingTrials(const SweepConfig& sweep, const MonteCarloOptions& options,
                                        const RecordedTrials& done, MonteCarloStats* stats) {
  std::vector<std::int64_t> pending;
  for (std::int64_t i = options.shard_index - 1; i < TotalTrials(sweep); i += options.shard_count) {
    ++stats->total;
    if (!done.indices.count(i)) pending.push_back(i);
  }
  stats->skipped = stats->total - static_cast<std::int64_t>(pending.size());
  std::stable_sort(pending.begin(), pending.end(), [&](std::int64_t a, std::int64_t b) {
    return TrialOf(sweep, a).trial < TrialOf(sweep, b).trial;
  });
  if (options.max_new_trials >= 0 &&
      static_cast<std::int64_t>(pending.size()) > options.max_new_trials) {
    pending.resize(static_cast<size_t>(options.max_new_trials));
  }
  return pending;
}

}  // namespace

MonteCarloStats RunMonteCarlo(const SweepConfig& sweep_in, const std::string& sweep_source,
                              const MonteCarloOptions& options) {
  const SweepConfig sweep = ValidatedSweep(sweep_in, sweep_source);
  CheckOptions(options);
  const std::vector<SweepCell> cells = ResolveCells(sweep, options.sets);
  const std::string shard =
      std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
  const nlohmann::ordered_json record =
      SweepRecord(sweep, sweep_source, cells, options.sets, shard);

  // Nothing is flown before the directory is known to be this batch's (or a new one).
  const std::string& dir = options.out_dir;
  const RecordedTrials done =
      PrepareBatchDir(dir, sweep, record, options.resume, options.shard_index, options.shard_count);
  WriteCellRecords(dir, sweep, cells);

  MonteCarloStats stats;
  const std::vector<std::int64_t> pending = PendingTrials(sweep, options, done, &stats);
  const int jobs = WorkerCount(options.jobs, static_cast<std::int64_t>(pending.size()));
  const PoolProgress progress{options.progress, stats.total, stats.skipped, done.crashes};
  const PoolResult pool =
      RunPool(sweep, cells, pending, jobs, dir + "/trials.jsonl", progress, options.cancel);
  stats.ran = pool.finished;
  stats.crashes = pool.crashes;
  stats.errors = pool.errors;
  stats.wall_s = pool.wall_s;
  if (!pool.first_write_error.empty()) throw UserError(pool.first_write_error);

  // The aggregates cover every recorded trial of the directory, not only this call's.
  WriteAggregates(dir);
  return stats;
}

std::int64_t MergeMonteCarlo(const std::vector<std::string>& dirs, const std::string& out_dir,
                             std::int64_t* missing) {
  CheckMergeOut(dirs, out_dir);
  // Every input is checked before the output directory is touched.
  const MergeInputs inputs = ReadMergeInputs(dirs);
  CreateMergeDir(out_dir);
  WriteMergedBatch(dirs, inputs, out_dir);
  const std::int64_t merged = static_cast<std::int64_t>(inputs.trials.size());
  if (missing) *missing = inputs.sweep["total_trials"].get<std::int64_t>() - merged;
  WriteAggregates(out_dir);
  return merged;
}

}  // namespace quadloop::sim
