#pragma once
// The cells of a sweep (variant x level, each with its resolved scenario), the fixed trial
// enumeration over them and the shard syntax (the enumeration is documented in montecarlo.h).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sim/scenario/scenario.h"
#include "sim/scenario/sweep_config.h"

namespace quadloop::sim {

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
  ScenarioConfig config;      // effective scenario (ResolveScenario), or as composed if that failed
  std::string config_hash;    // 16 hex digits, FNV-1a of the composed config JSON without seed
                              // (before ResolveScenario, so batches of earlier versions resume)
  std::string resolve_error;  // why ResolveScenario failed (its trials record outcome "error")
  nlohmann::ordered_json speed_match;  // a speed-matched arm's bisection (SpeedMatchJson), else
                                       // null
};

/// Resolves every cell: base scenario + sweep sets + variant sets + level sets + `cli_sets`
/// (last wins), then ResolveScenario (loads each cell's world). A speed-matched variant
/// (SweepSpeedMatch) takes its base's sets before its own and, last, planner.v_max from the
/// bisection on calm flights at the level's world (speed_match.h; flights, so this takes a few
/// seconds per world); a bisection that finds no v_max fails the cell's trials (resolve_error).
/// Throws ConfigError (the message names the cell) on any bad override; a world that does not load
/// is left to the trials.
std::vector<SweepCell> ResolveCells(const SweepConfig& sweep,
                                    const std::vector<std::string>& cli_sets);

/// Trial i of the fixed enumeration.
struct TrialId {
  std::int64_t index = 0;
  int variant = 0;
  int level = 0;
  int trial = 0;           // k, 0..trials-1
  std::uint64_t seed = 0;  // DeriveSeed(sweep.seed, k)
};
TrialId TrialOf(const SweepConfig& sweep, std::int64_t index);
std::int64_t TotalTrials(const SweepConfig& sweep);

/// The cell trial `id` flies, out of ResolveCells(sweep, ...).
const SweepCell& CellOf(const std::vector<SweepCell>& cells, const SweepConfig& sweep,
                        const TrialId& id);

/// 16 hex digits of the 64-bit FNV-1a hash of `text` (cell and sweep hashes of sweep.json).
std::string Fnv1a(const std::string& text);

/// Hash of a scenario's JSON without its seed (set per trial): a cell's `config_hash`.
std::string CellHash(const ScenarioConfig& config);

}  // namespace quadloop::sim
