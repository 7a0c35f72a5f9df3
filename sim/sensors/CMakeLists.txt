# Range sensors fixed to the vehicle (pruned ray casting against the world's geoms).
quadloop_sim_library(sensors
  SOURCES ray_caster.cc lidar.cc spinning_lidar.cc range_sensor.cc
  LIBS quadloop::sim_scenario quadloop_mujoco)
