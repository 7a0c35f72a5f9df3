#pragma once
// A Monte Carlo sweep file (config/montecarlo_*.yaml): cells = variants x levels (sim/montecarlo.h
// runs it).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "config/param.h"

namespace quadloop::sim {

/// One value of a sweep axis (a planner variant or a disturbance level): a name and the scenario
/// overrides it applies.
struct SweepAxisEntry {
  std::string name;
  std::vector<std::string> sets;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name,
             {"", "", "[A-Za-z0-9_.-]+, unique on its axis; names the cell in the outputs"});
    a->Visit("sets", &sets, {"", "", "key.path=value scenario overrides (as --set), may be empty"});
  }
  void Validate() const;  // throws std::invalid_argument "name: ...: allowed ..."
};

/// The pre-registered primary comparison of a sweep: variant a against variant b at one level
/// (paired exact McNemar test of crashes, reported first). All empty: none.
struct SweepPrimary {
  std::string a;
  std::string b;
  std::string level;

  template <typename Archive>
  void Serialize(Archive* ar) {
    ar->Visit("a", &a, {"", "", "a variant name of the sweep (\"\" with b and level: none)"});
    ar->Visit("b", &b, {"", "", "another variant name of the sweep"});
    ar->Visit("level", &level, {"", "", "a level name of the sweep"});
  }
  bool empty() const { return a.empty() && b.empty() && level.empty(); }
};

/// A sweep file (config/montecarlo_*.yaml).
struct SweepConfig {
  std::string scenario = "config/default.yaml";
  std::vector<std::string> sets;
  int trials = 100;
  std::uint64_t seed = 1;
  double path_sample_s = 0.2;
  std::vector<SweepAxisEntry> variants;
  std::vector<SweepAxisEntry> levels;
  SweepPrimary primary;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("scenario", &scenario, {"", "", "base scenario YAML (cwd or source tree)"});
    a->Visit("sets", &sets, {"", "", "key.path=value scenario overrides for every trial"});
    a->Visit("trials", &trials, {"", "[1, 1000000]", "trials per cell"});
    a->Visit("seed", &seed, {"", "", "base seed of the trial seeds"});
    a->Visit("path_sample_s", &path_sample_s,
             {"s", "(0, 10]", "the flown xy path is kept every path_sample_s"});
    a->Visit("variants", &variants, {"", "", "planner variants, >= 1 entries {name, sets}"});
    a->Visit("levels", &levels, {"", "", "disturbance levels, >= 1 entries {name, sets}"});
    a->Visit("primary", &primary,
             {"", "",
              "the primary comparison {a: variant, b: variant, level: name}, fixed before the "
              "trials are flown: its paired test is reported first (summary.json, pairs.csv)"});
  }
  void Validate() const;  // throws std::invalid_argument "<key>: <value>: allowed ..."
};

}  // namespace quadloop::sim
