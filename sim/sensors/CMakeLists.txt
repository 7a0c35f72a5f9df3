# Range sensors fixed to the vehicle (pruned ray casting against the world's geoms).
quadloop_sim_library(sensors
  SOURCES ray_caster.cc ray_geom.cc lidar.cc spinning_lidar.cc range_sensor.cc
  LIBS quadloop::sim_scenario quadloop_mujoco)
# ray_geom.cc repeats MuJoCo's ray arithmetic bit for bit: no fused multiply-add contraction
# (which -march=native would otherwise allow).
set_source_files_properties(ray_geom.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
