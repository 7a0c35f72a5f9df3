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
#   (velocity, at rest: toward the trajectory's next velocity above loop.yaw_hold_speed_mps
#   within 3 s, so that a vehicle waiting for its map looks where its plan is about to go.)
# Outcomes per cell (summary.json / summary.csv): seen_fraction_mean / _min and
# seen_fast_fraction_mean / _min (the path flown through cells the map knew free when they
# were entered; fast: above loop.seen_speed_mps = 1 m/s), crash rate, goal rate, outcomes
# (stuck, timeout), time to goal.
#
# Pre-registered before the study's flights (docs/fov/fov_table.py prints it first). Only a first
# look had flown seed 19 before: trial 0 of each cell under the earlier input grid (samples 1),
# which found the bugs fixed before the study (README, "Limited field of view").
#   primary: planned vs velocity at 90 degrees, both worlds pooled (40 pairs: trial k of both
#     variants flies the same seed, world and wind), outcome the restricted time to goal (a flight
#     that does not reach the goal counts as mission.max_time, 60 s), paired difference with its
#     95 % t interval and the two-sided paired t test.
#   secondary: per world and field of view, planned vs velocity, planned vs fixed and velocity
#     vs fixed: "did not reach the goal", exact two-sided McNemar, and the time difference; per
#     cell the seen fractions and the cells entered fast before they were known free.
#   Sample size: the pilot's two 90-degree pairs differed by 4.2 and 0.2 s; if the paired sd is
#     2.5 s, 40 pairs give 80 % power for a 1.1 s difference (alpha 0.05, (1.96 + 0.84) 2.5 /
#     sqrt(40)). The tool's own `primary` key is not set: its paired test counts crashes
#     only, and the fail-safe loop makes crashes rare in every arm.
# Design choices from a pilot (seed 1919, one trial per cell, not part of the study):
#   planner.samples 2 (inputs -2, -1, 0, 1, 2 m/s^2): with samples 1 (inputs -2, 0, 2) the first
#     primitive from rest needs about 0.6 m of known-free space to pass the stop check, so a
#     narrow sensor waiting before a partly seen gap defers its motion to after the first period
#     at every re-plan and never moves (stuck in every arm at 90 and 60 degrees on the corridor).
#   20 trials per cell: a planned-yaw flight costs 10 to 60 s of CPU here (its 4-D search).
scenario: config/default.yaml
sets:
  # Reproducible flights (the expansion budget binds, not wall time) and room for the wind inside
  # the 35 degree tilt authority (as config/montecarlo_uncertainty.yaml).
  - planner.max_time_ms=60000
  - planner.a_max=2
  - planner.samples=2
  - mission.start_yaw=1.5707963267948966
  # Moderate wind inside authority: W20 2.5 m/s across the route (+y) as a frozen Dryden field;
  # `quadloop check` with these sets: 3-sigma margin +0.11 m/s^2 of the tilt authority on the
  # corridor (config/montecarlo_uncertainty.yaml's breeze_2.5 levels).
  - wind.model=dryden_field
  - wind.w20_mps=2.5
  - wind.direction_deg=90
trials: 20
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
