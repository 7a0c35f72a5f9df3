# The physics core: model + world composition, rotor lag, wind, drag, outcomes, world geometry.
quadloop_sim_library(core
  SOURCES simulator.cc wind.cc dryden_field.cc drag.cc world_geometry.cc mujoco_ptr.cc
  LIBS quadloop::sim_scenario quadloop::planner quadloop::controller quadloop_mujoco)
