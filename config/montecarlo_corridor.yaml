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
  # Per-axis acceleration 2 m/s^2 (default 3) leaves the controller room for the wind: the linear
  # funnel analyses hold while reference (sqrt(2) a_max) + disturbance stay inside the 35 degree
  # tilt authority of 6.87 m/s^2 (`quadloop check` prints the margin of each level).
  - planner.a_max=2
trials: 100
seed: 1
path_sample_s: 0.2
variants:
  - {name: search, sets: [planner.variant=search]}
  - {name: search_collision_cost, sets: [planner.variant=search_collision_cost]}
  - {name: path_based, sets: [planner.variant=path_based]}
levels:
  # Low-altitude winds by their W20 (MIL-F-8785C: Dryden sigmas and the log-profile mean at the
  # 1.5 m flight altitude), blowing across the corridor (+y), as frozen turbulence fields
  # (dryden_field): trial k of every planner meets the same gust at the same place. Margin: authority left at 3 sigma,
  # `quadloop check --set ...` with the level's sets: light_air (W20 1.5 m/s, mean 1.07 m/s)
  # +1.08 m/s^2, breeze_2.5 (W20 2.5 m/s, mean 1.78 m/s) +0.11 m/s^2: inside authority;
  # gentle_breeze (W20 5 m/s, mean 3.57 m/s) -2.76 m/s^2: beyond it, where the funnel bound does
  # not apply and the controller saturates.
  - {name: calm, sets: [wind.model=none]}
  - {name: light_air, sets: [wind.model=dryden_field, wind.preset=light_air, wind.direction_deg=90]}
  - {name: breeze_2.5, sets: [wind.model=dryden_field, wind.w20_mps=2.5, wind.direction_deg=90]}
  - name: gentle_breeze_beyond_authority
    sets: [wind.model=dryden_field, wind.preset=gentle_breeze, wind.direction_deg=90]
