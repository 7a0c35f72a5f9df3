#include "sim/app/commands.h"

namespace quadloop::app {

void RegisterCommands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print measured ratios as JSON");
  bench->require_subcommand(1);
  RegisterBenchLidarCommand(*bench);
  RegisterBenchPlannerCommand(*bench);
  RegisterBenchSimCommand(*bench);
  RegisterBenchRenderCommand(*bench);
  RegisterBenchMonteCarloCommand(*bench);
  RegisterPlanCommand(app);
  RegisterCheckCommand(app);
  RegisterConfigCommand(app);
  RegisterRunCommand(app);
  RegisterMonteCarloCommand(app);
  RegisterMergeCommand(app);
  RegisterPlotCommand(app);
}

}  // namespace quadloop::app
