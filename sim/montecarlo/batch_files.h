#pragma once
// The files of a batch directory (listed in montecarlo.h): sweep.json, trials.jsonl (appended
// line by line, read back with its last line possibly truncated), the cells' scenario records,
// and the checks that a directory may be resumed or that batch directories may be merged.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "sim/montecarlo/cells.h"
#include "sim/scenario/sweep_config.h"

namespace quadloop::sim {

/// Reads DIR/trials.jsonl (complete lines only) into records.
std::vector<nlohmann::json> ReadTrials(const std::string& dir);

/// Path of cell `cell`'s scenario record in batch directory `dir`.
std::string CellScenarioPath(const std::string& dir, const SweepCell& cell);

/// The whole text of file `path`. Throws UserError if it cannot be opened.
std::string ReadText(const std::string& path);

/// sweep.json of a batch: everything that makes two batches the same experiment (sweep,
/// overrides, base scenario, every cell's config and its hash, their `sweep_hash`), then `shard`.
nlohmann::ordered_json SweepRecord(const SweepConfig& sweep, const std::string& sweep_source,
                                   const std::vector<SweepCell>& cells,
                                   const std::vector<std::string>& cli_sets,
                                   const std::string& shard);

/// DIR/sweep.json, checked to be a batch's. Throws UserError naming the file.
nlohmann::json ReadSweepJson(const std::string& dir);

/// Complete lines of the trials file `path`; a truncated (no newline) or unparsable last line is
/// dropped and, if `repair`, cut from the file. Any other bad line throws UserError.
std::vector<nlohmann::json> ReadTrialsFile(const std::string& path, bool repair);

/// Appends lines to a file, each with a single write(2) on an O_APPEND descriptor (a killed run
/// leaves whole lines, and at most a truncated last one).
class LineAppender {
 public:
  explicit LineAppender(const std::string& path);
  ~LineAppender();
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;
  /// Throws UserError naming the file if the write fails.
  void Append(const std::string& line);

 private:
  std::string path_;
  int fd_ = -1;
};

/// Creates the output directory `dir` (flag --out). Throws UserError if it cannot.
void CreateOutDir(const std::string& dir);

/// The trials a directory already holds, when a batch resumes.
struct RecordedTrials {
  std::set<std::int64_t> indices;
  std::int64_t crashes = 0;
};

/// Makes `dir` hold batch `record` (sweep.json of this run) of shard K/N: with `resume` and an
/// existing sweep.json, checks that it is the same sweep and shard and that every recorded trial
/// belongs to it (a truncated last line is cut), and returns those trials; otherwise refuses a
/// directory that holds trials, starts an empty trials.jsonl and writes sweep.json.
RecordedTrials PrepareBatchDir(const std::string& dir, const SweepConfig& sweep,
                               const nlohmann::ordered_json& record, bool resume, int shard_index,
                               int shard_count);

/// Writes cells/<variant>/<level>/scenario.yaml of every cell whose scenario resolved.
void WriteCellRecords(const std::string& dir, const SweepConfig& sweep,
                      const std::vector<SweepCell>& cells);

/// Batch directories read for a merge.
struct MergeInputs {
  nlohmann::json sweep;                           // sweep.json of the first
  std::map<std::int64_t, nlohmann::json> trials;  // by index, from all
  std::vector<std::string> shards;                // the `shard` of each
};

/// Refuses an empty `dirs` and an `out_dir` that is one of them.
void CheckMergeOut(const std::vector<std::string>& dirs, const std::string& out_dir);

/// Reads the batches `dirs`; refuses sweeps that differ (sweep_hash) and trials in two of them.
MergeInputs ReadMergeInputs(const std::vector<std::string>& dirs);

/// Creates `out_dir` for a merge; refuses one that holds trials.
void CreateMergeDir(const std::string& out_dir);

/// Writes the merged batch into `out_dir`: trials.jsonl sorted by index, sweep.json of the
/// first input marked as shard 1/1 with the inputs and their shards, and the cell records.
void WriteMergedBatch(const std::vector<std::string>& dirs, const MergeInputs& inputs,
                      const std::string& out_dir);

}  // namespace quadloop::sim
