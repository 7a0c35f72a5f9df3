#pragma once
// The worker pool of a batch: threads fly pending trials (RunTrial) and append each line to
// trials.jsonl as it finishes, while the calling thread draws the progress bar.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/montecarlo/cells.h"
#include "sim/scenario/sweep_config.h"

namespace quadloop::sim {

/// Worker threads for `to_run` trials: `jobs` (0: all cores), at least 1, at most `to_run`.
int WorkerCount(int jobs, std::int64_t to_run);

/// What the progress bar counts besides the trials of this pool.
struct PoolProgress {
  bool show = true;                   // draw the bar on stderr
  std::int64_t total = 0;             // trials of the shard
  std::int64_t recorded = 0;          // already recorded before this pool (resume)
  std::int64_t recorded_crashes = 0;  // crashes among `recorded`
};

/// What the pool did.
struct PoolResult {
  std::int64_t finished = 0;      // trials flown and appended (or whose append failed)
  std::int64_t crashes = 0;       // among `finished`
  std::int64_t errors = 0;        // among `finished`
  double wall_s = 0.0;            // wall time of the pool
  std::string first_write_error;  // the first failed append, if any
};

/// Flies trial indices `trials` of `sweep` (cells from ResolveCells) in `jobs` threads,
/// appending each trial's line to `trials_path`. No new trial starts once `cancel` is set.
PoolResult RunPool(const SweepConfig& sweep, const std::vector<SweepCell>& cells,
                   const std::vector<std::int64_t>& trials, int jobs,
                   const std::string& trials_path, const PoolProgress& progress,
                   const std::atomic<bool>* cancel);

}  // namespace quadloop::sim
