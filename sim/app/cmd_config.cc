// quadloop config --defaults: print config/default.yaml as generated from the key declarations.
#include <iostream>
#include <memory>

#include "sim/app/commands.h"
#include "sim/scenario/config.h"

namespace quadloop::app {

void RegisterConfigCommand(CLI::App& app) {
  auto defaults = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "config", "Print the scenario keys (default, unit, range, help) as config/default.yaml");
  cmd->add_flag("--defaults", *defaults,
                "Print every scenario key with its default, unit, range and help (the text of "
                "config/default.yaml)")
      ->required();
  cmd->callback([defaults] { std::cout << sim::DefaultsYaml(); });
}

}  // namespace quadloop::app
