#pragma once
// Options shared by the subcommands that take a scenario: --config, --world, --seed, --set.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace quadloop::app {

struct ScenarioOptions {
  std::string config;               // empty: config/default.yaml
  std::string world;                // empty: the config's world
  std::vector<std::uint64_t> seed;  // zero or one value
  std::vector<std::string> sets;    // key.path=value overrides
};

/// Adds --config, --world, --seed and --set (repeatable) to `cmd`.
void AddScenarioOptions(CLI::App* cmd, ScenarioOptions* opts);

/// Loads the scenario the options name: --config (default config/default.yaml), then --set,
/// then --world and --seed. Throws sim::ConfigError / sim::WorldError.
sim::ScenarioConfig LoadScenarioFromOptions(const ScenarioOptions& opts);

}  // namespace quadloop::app
