# quadloop Monte Carlo study of issue 19: what does a narrow field of view cost in closed loop,
# and does turning the sensor toward the motion buy it back? `quadloop montecarlo --config
# config/montecarlo_fov.yaml --jobs 2 --out docs/fov/batch` (README, "Limited field of view").
#
# Keys: see config/montecarlo_corridor.yaml and sim/scenario/sweep_config.h.
#
# Variants are the heading reference (loop.yaw_mode), levels the world x the lidar's field of
# view (lidar.fov_deg 270 / 120 / 90 / 60). Every flight starts at rest with its heading across
# the route (mission.start_yaw = pi/2, the goal along +x): a fixed heading then looks sideways,
# which is where a narrow sensor hurts. (With start_yaw 0 the fixed heading looks along the
# route of both worlds, and fixed and velocity fly alike: smoke runs at 90 and 60 degrees, W20
# 2.5 m/s, all reached the goal with seen_fraction 1.)
#   fixed     the heading stays mission.start_yaw
#   velocity  the field of view turned toward the reference velocity after the fact
#             (sim/loop/field_of_view.h YawFollower: loop.yaw_rate_max 1.5 rad/s, yaw_acc_max
#             3 rad/s^2, held below 0.3 m/s)
#   planned   the heading planned by the search (planner.yaw.mode planned: yaw a 4th lattice
#             dimension, the horizontal velocity kept within +-(planner.yaw.fov_deg / 2 -
#             margin_deg) of the heading above speed_threshold; the levels set
#             planner.yaw.fov_deg to the lidar's field of view), flown as planned.
# Outcomes per cell (summary.json / summary.csv): seen_fraction_mean / _min and
# seen_fast_fraction_mean / _min (the path flown through cells the map knew free when they
# were entered; fast: above loop.seen_speed_mps = 1 m/s), crash rate, goal rate, outcomes
# (stuck, timeout), time to goal.
scenario: config/default.yaml
sets:
  # Reproducible flights (the expansion budget binds, not wall time) and room for the wind inside
  # the 35 degree tilt authority (as config/montecarlo_uncertainty.yaml).
  - planner.max_time_ms=60000
  - planner.a_max=2
  - mission.start_yaw=1.5707963267948966
  # Moderate wind inside authority: W20 2.5 m/s across the route (+y) as a frozen Dryden field;
  # `quadloop check` with these sets: 3-sigma margin +0.11 m/s^2 of the tilt authority on the
  # corridor (config/montecarlo_uncertainty.yaml's breeze_2.5 levels).
  - wind.model=dryden_field
  - wind.w20_mps=2.5
  - wind.direction_deg=90
trials: 50
seed: 19
path_sample_s: 0.2
variants:
  - {name: fixed, sets: [loop.yaw_mode=fixed]}
  - {name: velocity, sets: [loop.yaw_mode=velocity]}
  - {name: planned, sets: [loop.yaw_mode=planned, planner.yaw.mode=planned]}
levels:
  # The UTM-30LX's 0.25 degree beam spacing at every field of view (beams = 4 fov + 1).
  - {name: corridor_fov270, sets: [world=worlds/corridor.xml, lidar.fov_deg=270, lidar.beams=1081,
                                  planner.yaw.fov_deg=270]}
  - {name: corridor_fov120, sets: [world=worlds/corridor.xml, lidar.fov_deg=120, lidar.beams=481,
                                  planner.yaw.fov_deg=120]}
  - {name: corridor_fov90, sets: [world=worlds/corridor.xml, lidar.fov_deg=90, lidar.beams=361,
                                  planner.yaw.fov_deg=90]}
  - {name: corridor_fov60, sets: [world=worlds/corridor.xml, lidar.fov_deg=60, lidar.beams=241,
                                  planner.yaw.fov_deg=60]}
  - {name: gaps_fov270, sets: [world=worlds/gaps.xml, lidar.fov_deg=270, lidar.beams=1081,
                                  planner.yaw.fov_deg=270]}
  - {name: gaps_fov120, sets: [world=worlds/gaps.xml, lidar.fov_deg=120, lidar.beams=481,
                                  planner.yaw.fov_deg=120]}
  - {name: gaps_fov90, sets: [world=worlds/gaps.xml, lidar.fov_deg=90, lidar.beams=361,
                                  planner.yaw.fov_deg=90]}
  - {name: gaps_fov60, sets: [world=worlds/gaps.xml, lidar.fov_deg=60, lidar.beams=241,
                                  planner.yaw.fov_deg=60]}
