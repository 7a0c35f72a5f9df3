# Small Monte Carlo sweep for CI and `quadloop bench montecarlo`: two planners in severe Dryden
# turbulence on a 2 m/s crosswind, 4 trials per cell (keys: config/montecarlo_corridor.yaml).
scenario: config/default.yaml
sets:
  - planner.max_time_ms=60000   # reproducible: the expansion budget binds, not wall time
trials: 4
seed: 1
path_sample_s: 0.2
variants:
  - {name: search, sets: [planner.variant=search]}
  - {name: search_collision_cost, sets: [planner.variant=search_collision_cost]}
levels:
  - {name: severe, sets: [wind.model=dryden, wind.preset=mil_severe_45kt, "wind.mean=[0,2,0]"]}
primary: {a: search_collision_cost, b: search, level: severe}
