#include "sim/montecarlo/cells.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "config/check.h"
#include "sim/core/seed.h"
#include "sim/loop/closed_loop.h"
#include "sim/montecarlo/speed_match.h"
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

size_t VariantIndex(const SweepConfig& sweep, const std::string& name) {
  for (size_t i = 0; i < sweep.variants.size(); ++i) {
    if (sweep.variants[i].name == name) return i;
  }
  QUADLOOP_CHECK(false, "a speed_matched variant name that Validate did not check");
  return 0;
}

// Sweep sets, then variant sets (a speed-matched arm: its base's, then its own), then level sets,
// then --set: the last one wins.
std::vector<std::string> CellSets(const SweepConfig& sweep, size_t v, size_t l,
                                  const std::vector<std::string>& cli_sets) {
  std::vector<std::string> sets = sweep.sets;
  const SweepSpeedMatch& m = sweep.variants[v].speed_matched;
  if (!m.empty()) {
    const SweepAxisEntry& base = sweep.variants[VariantIndex(sweep, m.base)];
    sets.insert(sets.end(), base.sets.begin(), base.sets.end());
  }
  sets.insert(sets.end(), sweep.variants[v].sets.begin(), sweep.variants[v].sets.end());
  sets.insert(sets.end(), sweep.levels[l].sets.begin(), sweep.levels[l].sets.end());
  sets.insert(sets.end(), cli_sets.begin(), cli_sets.end());
  return sets;
}

// u_max scaled with v_max (SweepSpeedMatch::scale_u_max).
double ScaledUMax(const planner::PlannerConfig& base, double v_max) {
  return base.u_max * v_max / base.v_max;
}

// The calm time to goal of `config` (wind off) flown with trial 0's seed; NaN without the goal.
double CalmTimeToGoal(ScenarioConfig config, std::uint64_t seed) {
  config.seed = seed;
  ClosedLoop loop(config);
  const FlightSummary s = loop.Run();
  return s.outcome == Outcome::kGoal ? s.sim_time_s : std::numeric_limits<double>::quiet_NaN();
}

// The speed match of variant v at level l: base's calm scenario (its sets, v's, the level's
// with the wind off) with v_max bisected against match's calm time to goal. Memoised by the two
// calm scenarios, so levels of one world (that differ in wind only) share one bisection.
SpeedMatchResult MatchAtLevel(const SweepConfig& sweep, const std::string& base_path, size_t v,
                              size_t l, const std::vector<std::string>& cli_sets,
                              std::map<std::string, SpeedMatchResult>* memo) {
  const SweepSpeedMatch& m = sweep.variants[v].speed_matched;
  std::vector<std::string> calm_arm = CellSets(sweep, v, l, cli_sets);
  std::vector<std::string> calm_match = CellSets(sweep, VariantIndex(sweep, m.match), l, cli_sets);
  calm_arm.push_back("wind.model=none");
  calm_match.push_back("wind.model=none");
  const ScenarioConfig arm = LoadScenario(base_path, calm_arm);
  const ScenarioConfig match = LoadScenario(base_path, calm_match);
  const std::string key = CellHash(arm) + CellHash(match);
  const auto it = memo->find(key);
  if (it != memo->end()) return it->second;
  const std::uint64_t seed = DeriveSeed(sweep.seed, 0);
  SpeedMatchResult r;
  const double target = CalmTimeToGoal(ResolveScenario(match), seed);
  if (!std::isfinite(target)) {
    r.note = "the matched variant " + m.match + " did not reach the goal in calm air";
  } else {
    const ScenarioConfig arm_resolved = ResolveScenario(arm);
    r = MatchVMax(
        [&](double v_max) {
          ScenarioConfig c = arm_resolved;
          c.planner.v_max = v_max;
          if (m.scale_u_max) c.planner.u_max = ScaledUMax(arm.planner, v_max);
          return CalmTimeToGoal(c, seed);
        },
        target, m.v_min_mps, arm.planner.v_max, m.tolerance, m.max_flights);
  }
  (*memo)[key] = r;
  return r;
}

std::string VMaxSet(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "planner.v_max=%.3f", v);
  return buf;
}

std::string UMaxSet(double u) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "planner.u_max=%.17g", u);
  return buf;
}

SweepCell ResolveCell(const SweepConfig& sweep, const std::string& base, size_t v, size_t l,
                      const std::vector<std::string>& cli_sets,
                      std::map<std::string, SpeedMatchResult>* memo) {
  SweepCell c;
  c.variant = static_cast<int>(v);
  c.level = static_cast<int>(l);
  c.variant_name = sweep.variants[v].name;
  c.level_name = sweep.levels[l].name;
  try {
    std::vector<std::string> sets = CellSets(sweep, v, l, cli_sets);
    const SweepSpeedMatch& m = sweep.variants[v].speed_matched;
    if (!m.empty()) {
      SpeedMatchResult r;
      try {
        r = MatchAtLevel(sweep, base, v, l, cli_sets, memo);
      } catch (const UserError& e) {
        r.note = e.what();
      }
      c.speed_match = SpeedMatchJson(r, m.base, m.match);
      if (r.v_max_mps > 0.0) {
        sets.push_back(VMaxSet(r.v_max_mps));
        if (m.scale_u_max) {
          // Scaled from base's own u_max and v_max (the cell's sets without the match).
          const ScenarioConfig plain = LoadScenario(base, CellSets(sweep, v, l, cli_sets));
          const double u = ScaledUMax(plain.planner, r.v_max_mps);
          sets.push_back(UMaxSet(u));
          c.speed_match["u_max"] = u;
        }
      } else {
        c.resolve_error = "speed_matched: " + r.note;
      }
    }
    c.config = LoadScenario(base, sets);
  } catch (const ConfigError& e) {
    throw ConfigError("sweep cell variant " + c.variant_name + " x level " + c.level_name + ": " +
                      e.what());
  }
  c.config_hash = CellHash(c.config);
  // The record is the effective scenario; a world that does not load fails its trials.
  if (!c.resolve_error.empty()) return c;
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
  std::map<std::string, SpeedMatchResult> memo;
  for (size_t v = 0; v < sweep.variants.size(); ++v) {
    for (size_t l = 0; l < sweep.levels.size(); ++l) {
      cells.push_back(ResolveCell(sweep, base, v, l, cli_sets, &memo));
    }
  }
  return cells;
}

std::int64_t TotalTrials(const SweepConfig& sweep) {
  std::int64_t n = 0;
  for (size_t v = 0; v < sweep.variants.size(); ++v) {
    for (size_t l = 0; l < sweep.levels.size(); ++l) n += sweep.TrialsAt(v, l);
  }
  return n;
}

TrialId TrialOf(const SweepConfig& sweep, std::int64_t index) {
  TrialId id;
  id.index = index;
  // Cells in (variant, level) order, each a run of its trials.
  std::int64_t r = index;
  for (size_t v = 0; v < sweep.variants.size(); ++v) {
    for (size_t l = 0; l < sweep.levels.size(); ++l) {
      const std::int64_t n = sweep.TrialsAt(v, l);
      if (r < n) {
        id.variant = static_cast<int>(v);
        id.level = static_cast<int>(l);
        id.trial = static_cast<int>(r);
        // Common random numbers: the seed depends on k alone, not on the variant or level.
        id.seed = DeriveSeed(sweep.seed, static_cast<std::uint64_t>(id.trial));
        return id;
      }
      r -= n;
    }
  }
  QUADLOOP_CHECK(false, "TrialOf: an index beyond TotalTrials");
  return id;
}

const SweepCell& CellOf(const std::vector<SweepCell>& cells, const SweepConfig& sweep,
                        const TrialId& id) {
  return cells[static_cast<size_t>(id.variant) * sweep.levels.size() +
               static_cast<size_t>(id.level)];
}

}  // namespace quadloop::sim
