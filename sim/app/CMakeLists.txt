# The subcommands of the `quadloop` program (CLI11).
quadloop_sim_library(app
  SOURCES cmd_bench_lidar.cc cmd_bench_planner.cc cmd_bench_render.cc cmd_bench_sim.cc
          cmd_check.cc cmd_config.cc cmd_montecarlo.cc cmd_plan.cc cmd_run.cc commands.cc
          common_options.cc
  LIBS quadloop::sim_montecarlo quadloop::sim_render quadloop::sim_loop CLI11::CLI11)
add_library(quadloop::app ALIAS quadloop_sim_app)
