#pragma once
// A Monte Carlo sweep file (config/montecarlo_*.yaml): cells = variants x levels (sim/montecarlo.h
// runs it).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "config/param.h"

namespace quadloop::sim {

/// A speed-matched control arm (variants only): variant `base` flown with planner.v_max set so
/// that its calm-air time to goal equals variant `match`'s at each level's world, found by a
/// bisection on calm flights (sim/montecarlo/speed_match.h). All empty: not speed-matched.
struct SweepSpeedMatch {
  std::string base;
  std::string match;
  double tolerance = 0.01;
  int max_flights = 10;
  double v_min_mps = 0.5;
  bool scale_u_max = false;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("base", &base,
             {"", "", "the variant whose sets this arm flies, with planner.v_max matched"});
    a->Visit("match", &match, {"", "", "the variant whose calm-air time to goal the arm matches"});
    a->Visit("tolerance", &tolerance,
             {"", "(0, 0.5]", "stop when |T - T_match| <= tolerance T_match"});
    a->Visit("max_flights", &max_flights,
             {"", "[2, 40]", "calm flights of the bisection at most (per world)"});
    a->Visit("v_min_mps", &v_min_mps,
             {"m/s", "> 0", "lower end of the bisection (the upper: base's planner.v_max)"});
    a->Visit("scale_u_max", &scale_u_max,
             {"", "",
              "scale planner.u_max with v_max (u_max v / v_max of base), so that the lattice's "
              "velocity grid (steps of u_max dt) reaches the chosen v_max: without it the "
              "search's top speed, and its time to goal, change only in steps of u_max dt"});
  }
  bool empty() const { return base.empty() && match.empty(); }
};

/// One value of a sweep axis (a planner variant or a disturbance level): a name and the scenario
/// overrides it applies.
struct SweepAxisEntry {
  std::string name;
  std::vector<std::string> sets;
  int trials = 0;  // level: trials of its cells (0: the sweep's); variant: at most this many
  SweepSpeedMatch speed_matched;  // variants only

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name,
             {"", "", "[A-Za-z0-9_.-]+, unique on its axis; names the cell in the outputs"});
    a->Visit("sets", &sets, {"", "", "key.path=value scenario overrides (as --set), may be empty"});
    a->Visit("trials", &trials,
             {"", "[0, 1000000]",
              "on a level: trials per cell at this level (0: the sweep's `trials`); on a "
              "variant: at most this many per cell (0: no cap)"});
    a->Visit("speed_matched", &speed_matched,
             {"", "",
              "variants only: {base, match}: fly variant base's sets (then this entry's) with "
              "planner.v_max bisected on calm flights so that the calm time to goal equals "
              "variant match's"});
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
  /// Trials of cell (variant, level): the level's `trials` (else the sweep's), at most the
  /// variant's `trials` if that is set.
  int TrialsAt(size_t variant, size_t level) const;
};

}  // namespace quadloop::sim
