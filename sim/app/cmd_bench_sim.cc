// quadloop bench sim: real-time factor of the default corridor flight, part by part, and the
// full loop's wall time split by stage.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "sim/app/commands.h"
#include "sim/app/common_options.h"
#include "sim/loop/closed_loop.h"
#include "sim/loop/stage_timer.h"
#include "sim/scenario/config.h"

namespace quadloop::app {

void RegisterBenchSimCommand(CLI::App& bench) {
  auto opts = std::make_shared<ScenarioOptions>();
  auto seconds = std::make_shared<double>(20.0);
  CLI::App* cmd = bench.add_subcommand(
      "sim",
      "Real-time factor of the corridor flight: physics; + control; + lidar; full loop "
      "(mapping, re-planning, clearances); then the full loop's wall time by stage (physics, "
      "control, lidar, insertion, distance field, planning, logging). Prints one JSON object");
  AddScenarioOptions(cmd, opts.get());
  cmd->add_option("--seconds", *seconds,
                  "Simulated seconds per part (the full loop may end "
                  "sooner, at the goal)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->callback([opts, seconds] {
    ScenarioOptions o = *opts;
    o.sets.push_back("mission.max_time=" + std::to_string(*seconds));
    const sim::ScenarioConfig config = LoadScenarioFromOptions(o);
    struct Part {
      const char* name;
      sim::LoopParts parts;
    };
    const Part parts[] = {
        {"physics", {false, false, false, false}},
        {"physics_control", {true, false, false, false}},
        {"physics_control_lidar", {true, true, false, false}},
        {"full_loop", {true, true, true, true}},
    };
    nlohmann::ordered_json out;
    out["world"] = config.world;
    out["variant"] = config::NameOf(config.planner.variant);
    for (const Part& p : parts) {
      sim::ClosedLoop loop(config, p.parts);
      const sim::FlightSummary s = loop.Run();
      out[p.name] = {{"sim_time_s", s.sim_time_s},
                     {"wall_time_s", s.timing.wall_time_s},
                     {"real_time_factor", s.timing.real_time_factor},
                     {"outcome", sim::ToString(s.outcome)}};
      std::fprintf(stderr, "bench sim: %-22s %.0fx real time\n", p.name, s.timing.real_time_factor);
    }
    // The full loop again with its stages timed (sim/loop/stage_timer.h): each stage's share of
    // the loop's wall time, and the real-time factor with the timer on, beside the one above.
    sim::StageTimer timer;
    sim::LoopParts timed;
    timed.timer = &timer;
    sim::ClosedLoop loop(config, timed);
    const sim::FlightSummary s = loop.Run();
    nlohmann::ordered_json shares, seconds;
    for (int k = 0; k < sim::kLoopStages; ++k) {
      const auto stage = static_cast<sim::LoopStage>(k);
      shares[sim::ToString(stage)] = timer.seconds(stage) / timer.total_seconds();
      seconds[sim::ToString(stage)] = timer.seconds(stage);
    }
    out["full_loop_stages"] = {{"sim_time_s", s.sim_time_s},
                               {"wall_time_s", s.timing.wall_time_s},
                               {"real_time_factor", s.timing.real_time_factor},
                               {"share", shares},
                               {"seconds", seconds}};
    std::fprintf(stderr, "bench sim: full loop, share of wall time per stage (%.0fx real time):\n",
                 s.timing.real_time_factor);
    for (int k = 0; k < sim::kLoopStages; ++k) {
      const auto stage = static_cast<sim::LoopStage>(k);
      std::fprintf(stderr, "  %-15s %5.1f %%  %8.3f s\n", sim::ToString(stage),
                   100.0 * timer.seconds(stage) / timer.total_seconds(), timer.seconds(stage));
    }
    std::cout << out.dump(2) << std::endl;
  });
}

}  // namespace quadloop::app
