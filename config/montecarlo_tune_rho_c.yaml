# Tuning run that chose planner.collision_cost.rho_c = 50 (Dec 2026): the nominal planner against
# the collision-cost planner at three weights, moderate Dryden turbulence on a 2 m/s crosswind,
# 100 trials, base seed 8 (seeds kept apart from the shipped sweep's 1 and the regression test's
# 2024). `quadloop montecarlo --config config/montecarlo_tune_rho_c.yaml --jobs 2`. Measured:
#   search 14/100 crashes, t_goal 19.2 s; rho_c 30: 11, 21.0 s; rho_c 50: 8, 23.3 s;
#   rho_c 100: 6, 26.8 s (the previous default, rho_c 10, crashed 8/40 vs search 4/40 in a
#   40-trial pilot with seed 7). Heavier weights trade time for fewer crashes; 50 was taken as the
#   middle of that trade. Keys: see config/montecarlo_corridor.yaml.
scenario: config/default.yaml
sets:
  - planner.max_time_ms=60000
trials: 100
seed: 8
path_sample_s: 0.2
variants:
  - {name: search, sets: [planner.variant=search]}
  - {name: cc_rho30, sets: [planner.variant=search_collision_cost, planner.collision_cost.rho_c=30]}
  - {name: cc_rho50, sets: [planner.variant=search_collision_cost, planner.collision_cost.rho_c=50]}
  - {name: cc_rho100, sets: [planner.variant=search_collision_cost, planner.collision_cost.rho_c=100]}
levels:
  - {name: moderate, sets: [wind.model=dryden, wind.preset=mil_moderate_30kt, "wind.mean=[0,2,0]"]}
