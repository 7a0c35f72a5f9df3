# Monte Carlo batches: seeded sweeps over variants x levels, shards, merge, aggregates.
quadloop_sim_library(montecarlo
  SOURCES aggregates.cc batch_files.cc cells.cc montecarlo.cc paired_stats.cc runner.cc
          speed_match.cc trial.cc
  LIBS quadloop::sim_loop Threads::Threads)
