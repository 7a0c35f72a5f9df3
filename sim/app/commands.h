#pragma once
// Subcommands of the `quadloop` program. Each Register* adds one CLI11 subcommand whose callback
// does the work; bad input throws sim::UserError (printed by main, exit status 2).
#include <CLI/CLI.hpp>

namespace quadloop::app {

/// Adds every subcommand to `app` (bench gets its own sub-subcommands). A callback that wants a
/// non-zero exit status without an error message throws CLI::RuntimeError(status).
void RegisterCommands(CLI::App& app);

void RegisterRunCommand(CLI::App& app);                // quadloop run
void RegisterCheckCommand(CLI::App& app);              // quadloop check
void RegisterConfigCommand(CLI::App& app);             // quadloop config --defaults
void RegisterPlanCommand(CLI::App& app);               // quadloop plan
void RegisterBenchLidarCommand(CLI::App& bench);       // quadloop bench lidar
void RegisterBenchPlannerCommand(CLI::App& bench);     // quadloop bench planner
void RegisterBenchSimCommand(CLI::App& bench);         // quadloop bench sim
void RegisterBenchRenderCommand(CLI::App& bench);      // quadloop bench render
void RegisterMonteCarloCommand(CLI::App& app);         // quadloop montecarlo
void RegisterMergeCommand(CLI::App& app);              // quadloop merge
void RegisterPlotCommand(CLI::App& app);               // quadloop plot
void RegisterBenchMonteCarloCommand(CLI::App& bench);  // quadloop bench montecarlo

}  // namespace quadloop::app
