# Range sensors fixed to the vehicle (pruned ray casting against the world's geoms).
quadloop_sim_library(sensors
  SOURCES lidar.cc
  LIBS quadloop::sim_scenario quadloop_mujoco)
