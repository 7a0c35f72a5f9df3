#include "sim/montecarlo/cells.h"

#include <cstdio>
#include <filesystem>

#include "sim/core/seed.h"
#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"
#include "sim/scenario/config_archive.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

std::string Hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Sweep sets, then variant sets, then level sets, then --set: the last one wins.
std::vector<std::string> CellSets(const SweepConfig& sweep, size_t v, size_t l,
                                  const std::vector<std::string>& cli_sets) {
  std::vector<std::string> sets = sweep.sets;
  sets.insert(sets.end(), sweep.variants[v].sets.begin(), sweep.variants[v].sets.end());
  sets.insert(sets.end(), sweep.levels[l].sets.begin(), sweep.levels[l].sets.end());
  sets.insert(sets.end(), cli_sets.begin(), cli_sets.end());
  return sets;
}

SweepCell ResolveCell(const SweepConfig& sweep, const std::string& base, size_t v, size_t l,
                      const std::vector<std::string>& cli_sets) {
  SweepCell c;
  c.variant = static_cast<int>(v);
  c.level = static_cast<int>(l);
  c.variant_name = sweep.variants[v].name;
  c.level_name = sweep.levels[l].name;
  try {
    c.config = LoadScenario(base, CellSets(sweep, v, l, cli_sets));
  } catch (const ConfigError& e) {
    throw ConfigError("sweep cell variant " + c.variant_name + " x level " + c.level_name + ": " +
                      e.what());
  }
  c.config_hash = CellHash(c.config);
  // The record is the effective scenario; a world that does not load fails its trials.
  try {
    c.config = ResolveScenario(c.config);
  } catch (const UserError& e) {
    c.resolve_error = e.what();
  }
  return c;
}

}  // namespace

std::string Fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return Hex64(h);
}

std::string CellHash(const ScenarioConfig& config) {
  nlohmann::ordered_json j = ScenarioToJson(config);
  j.erase("seed");
  return Fnv1a(j.dump());
}

SweepConfig LoadSweep(const std::string& path, const std::vector<std::string>& sets) {
  if (fs::is_directory(path)) throw ConfigError(path + ": is a directory, expected a sweep YAML");
  return LoadConfigStruct<SweepConfig>(path, sets);
}

nlohmann::ordered_json SweepToJson(const SweepConfig& sweep) { return ToJson(sweep); }

std::pair<int, int> ParseShard(const std::string& text) {
  const auto bad = [&]() {
    return UserError("--shard " + text + ": allowed K/N with integers 1 <= K <= N, e.g. 2/8");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() < 10 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(a) || !digits(b)) throw bad();
  const int k = std::stoi(a), n = std::stoi(b);
  if (n < 1 || k < 1 || k > n) throw bad();
  return {k, n};
}

std::vector<SweepCell> ResolveCells(const SweepConfig& sweep,
                                    const std::vector<std::string>& cli_sets) {
  const std::string base = ResolveDataPath(sweep.scenario, "scenario");
  std::vector<SweepCell> cells;
  for (size_t v = 0; v < sweep.variants.size(); ++v) {
    for (size_t l = 0; l < sweep.levels.size(); ++l) {
      cells.push_back(ResolveCell(sweep, base, v, l, cli_sets));
    }
  }
  return cells;
}

std::int64_t TotalTrials(const SweepConfig& sweep) {
  return static_cast<std::int64_t>(sweep.variants.size()) *
         static_cast<std::int64_t>(sweep.levels.size()) * sweep.trials;
}

TrialId TrialOf(const SweepConfig& sweep, std::int64_t index) {
  TrialId id;
  id.index = index;
  const std::int64_t n = sweep.trials;
  const std::int64_t levels = static_cast<std::int64_t>(sweep.levels.size());
  id.trial = static_cast<int>(index % n);
  id.level = static_cast<int>((index / n) % levels);
  id.variant = static_cast<int>(index / (n * levels));
  // Common random numbers: the seed depends on k alone, not on the variant or level.
  id.seed = DeriveSeed(sweep.seed, static_cast<std::uint64_t>(id.trial));
  return id;
}

const SweepCell& CellOf(const std::vector<SweepCell>& cells, const SweepConfig& sweep,
                        const TrialId& id) {
  return cells[static_cast<size_t>(id.variant) * sweep.levels.size() +
               static_cast<size_t>(id.level)];
}

}  // namespace quadloop::sim
