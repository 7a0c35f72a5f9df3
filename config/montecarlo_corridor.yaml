# quadloop Monte Carlo sweep: the three planner variants x four wind levels x 100 seeded trials
# in the obstacle corridor (worlds/corridor.xml). `quadloop montecarlo --config THIS`.
#
# Keys (sim/scenario/sweep_config.h, SweepConfig):
#   scenario       base scenario YAML (working directory or source tree)
#   sets           key.path=value overrides for every trial (as `quadloop run --set`)
#   trials         trials per (variant, level) cell, [1, 1000000]; --trials overrides
#   seed           base seed; trial k flies with seed DeriveSeed(seed, k) in EVERY cell (common
#                  random numbers: the variants meet the same turbulence and lidar noise)
#   path_sample_s  s, (0, 10]; the flown xy path is kept every this many seconds (plots)
#   variants, levels: lists of {name, sets}; a cell's scenario = scenario + sets + variant sets +
#                  level sets + the command line's --set (last wins)
#   primary        optional {a: variant, b: variant, level: name}: the comparison fixed before
#                  the trials are flown; its paired test (exact McNemar, pairs needed for 80 %
#                  power) is reported first in summary.json, pairs.csv and on stdout. Every pair
#                  of variants at every level is reported after it. (Not set here: this sweep
#                  was flown before the key existed.)
# Trial index i = (variant * levels + level) * trials + k; --shard K/N runs i mod N == K-1.
scenario: config/default.yaml
sets:
  # The A* wall-time budget (250 ms by default) would make a flight depend on machine load; lift
  # it so the expansion budget (planner.max_expansions) binds and every flight is reproducible.
  - planner.max_time_ms=60000
trials: 100
seed: 1
path_sample_s: 0.2
variants:
  - {name: search, sets: [planner.variant=search]}
  - {name: search_collision_cost, sets: [planner.variant=search_collision_cost]}
  - {name: path_based, sets: [planner.variant=path_based]}
levels:
  # Dryden turbulence presets (MIL-F-8785C, W20 = 15 / 30 / 45 kt) on a 2 m/s crosswind (+y,
  # across the corridor) in the windy levels.
  - {name: calm, sets: [wind.model=none]}
  - {name: light, sets: [wind.model=dryden, wind.preset=light, "wind.mean=[0,2,0]"]}
  - {name: moderate, sets: [wind.model=dryden, wind.preset=moderate, "wind.mean=[0,2,0]"]}
  - {name: severe, sets: [wind.model=dryden, wind.preset=severe, "wind.mean=[0,2,0]"]}
