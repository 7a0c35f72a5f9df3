// quadloop check: load a scenario (config + --set + world) strictly, compose it, print it.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/app/commands.h"
#include "sim/app/common_options.h"
#include "sim/core/simulator.h"
#include "sim/scenario/config.h"

namespace quadloop::app {

void RegisterCheckCommand(CLI::App& app) {
  auto opts = std::make_shared<ScenarioOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Load a scenario strictly (config, --set, world), compose it and print it as JSON");
  AddScenarioOptions(cmd, opts.get());
  cmd->callback([opts] {
    const sim::ScenarioConfig config = LoadScenarioFromOptions(*opts);
    sim::Simulator simulator(config);
    nlohmann::ordered_json out;
    out["config"] = sim::ScenarioToJson(config);
    const auto& v = simulator.vehicle();
    out["vehicle"] = {
        {"mass_kg", v.mass_kg},
        {"inertia_diag_kg_m2", {v.inertia_B(0, 0), v.inertia_B(1, 1), v.inertia_B(2, 2)}},
        {"thrust_range_N", {v.thrust_min_N, v.thrust_max_N}}};
    const auto& s = simulator.mission_start();
    const auto& g = simulator.mission_goal();
    out["mission"] = {{"start", {s.x(), s.y(), s.z()}}, {"goal", {g.x(), g.y(), g.z()}}};
    std::cout << out.dump(2) << std::endl;
  });
}

}  // namespace quadloop::app
