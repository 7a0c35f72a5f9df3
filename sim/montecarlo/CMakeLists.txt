# Monte Carlo batches: seeded sweeps over variants x levels, shards, merge, aggregates.
quadloop_sim_library(montecarlo
  SOURCES montecarlo.cc
  LIBS quadloop::sim_loop Threads::Threads)
