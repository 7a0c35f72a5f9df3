# quadloop's version of the thesis's Table 4.2 (planning time of the search-based planner) flown in
# closed loop: 2-D and 3-D planning x acceleration and jerk control, on the corridor and on the
# 3-D windows world, in still air (issue 18).
#   build/tools/quadloop montecarlo --config config/montecarlo_table42.yaml --jobs 2 --out out/table42
# prints, after the usual outcome table, the planning time per cell over every re-plan of its
# flights (average, standard deviation, maximum in ms, deadline overruns) from out/table42/timing.csv.
# Those are wall times of this machine, kept apart from the flights' results (summary.*): the
# flights themselves are charged loop.planning_budget_s (0.1 s) of latency whatever a plan took,
# so an overrun (a plan longer than that) makes the flight optimistic, never different.
#
# Keys: see config/montecarlo_corridor.yaml and sim/scenario/sweep_config.h.
#   2d_acc / 2d_jrk  loop.planning_dim 2: the planar Hokuyo-class lidar, a 2-D map at 1.5 m
#   3d_acc / 3d_jrk  loop.planning_dim 3: the VLP-16-class lidar, the 3-D sliding window map
#                    (map.height_m 4 m)
# acc: planner.control acc (piecewise-constant acceleration, u_max = a_max); jrk: planner.control
# jrk (piecewise-constant jerk, planner.u_max). Everything else is config/default.yaml's.
# The windows world is closed at the 2-D flight altitude (worlds/windows.xml header), so the 2-D
# cells there end without reaching the goal (goal_unreachable or stuck): their planning times are
# those of plans that fail or end at the wall, shown as they are (with the fence: no_path).
#
# What the table is not: the thesis timed its planner on fixed maps, one query each; these are the
# re-plans of a receding-horizon loop (3 Hz, each from the reference 0.1 s ahead, to a target in a
# 24 m window, with the known-free stop check), so the queries differ, and so does the machine.
scenario: config/default.yaml
sets:
  - planner.max_time_ms=60000   # reproducible: the expansion budget binds, not wall time
  - mission.max_time=60
trials: 2
seed: 42
path_sample_s: 0.2
variants:
  - {name: 2d_acc, sets: [loop.planning_dim=2, planner.control=acc]}
  - {name: 2d_jrk, sets: [loop.planning_dim=2, planner.control=jrk]}
  - {name: 3d_acc, sets: [loop.planning_dim=3, planner.control=acc]}
  - {name: 3d_jrk, sets: [loop.planning_dim=3, planner.control=jrk]}
levels:
  - {name: corridor, sets: [world=worlds/corridor.xml]}
  # map.fence on: the flight volume is known, as 3-D planning assumes by default (map.fence auto);
  # without it the 2-D map's unknown cells beyond the world's side walls count as free, and every
  # 2-D plan searches around the closed wall out there until its 500000 nodes are spent (about
  # 3 s each under jerk control, every one an overrun); with it the planner sees no free chain to
  # the goal and answers no_path at once (planner/reachability.h). 3-D cells: unchanged (auto = on).
  - {name: windows, sets: [world=worlds/windows.xml, map.fence=on]}
