#include "sim/app/common_options.h"

#include <filesystem>

#include "sim/scenario/config.h"

namespace quadloop::app {

void AddScenarioOptions(CLI::App* cmd, ScenarioOptions* opts) {
  cmd->add_option("--config", opts->config,
                  "Scenario YAML (default: config/default.yaml of the source tree)");
  cmd->add_option("--world", opts->world, "World MJCF, overrides the config's `world`");
  cmd->add_option("--seed", opts->seed, "Base seed, overrides the config's `seed`")->expected(1);
  cmd->add_option("--set", opts->sets,
                  "Override a config key, value read as YAML: --set mission.goal=[30,0,1.5] "
                  "(repeatable)")
      ->take_all();
}

sim::ScenarioConfig LoadScenarioFromOptions(const ScenarioOptions& opts) {
  std::vector<std::string> sets = opts.sets;
  if (!opts.world.empty()) {
    // A --world path on the command line is relative to the working directory.
    std::filesystem::path p(opts.world);
    const std::string resolved =
        std::filesystem::exists(p) ? std::filesystem::absolute(p).string() : opts.world;
    sets.push_back("world=\"" + resolved + "\"");
  }
  if (!opts.seed.empty()) sets.push_back("seed=" + std::to_string(opts.seed.front()));
  return sim::LoadScenario(opts.config.empty() ? sim::DefaultConfigPath() : opts.config, sets);
}

}  // namespace quadloop::app
