# Derivation sweep of the crash gate (test/sim/montecarlo/crash_rate_regression_test.cc and
# crash_rate_gate_long_test.cc, issue 16): the three planners in two turbulent crosswinds on the
# corridor, flown ONCE on base seed 16160, a seed set used for nothing else. The gate's bands,
# its paired test's level and its false-fail probability are computed from these counts alone
# (recorded in docs/crash_gate_derivation.md); the gate then flies the same cells on fresh seeds
# (16161 fast, 16162 long) that were never flown before its thresholds were fixed.
#   quadloop montecarlo --config config/montecarlo_gate_derivation.yaml --jobs 2 --out OUT
# Default planner limits (a_max 3 m/s^2 per axis), unlike the shipped sweep's a_max 2: these
# winds are beyond the vehicle's authority on purpose, so that crashes occur at rates a short
# batch can bound from both sides. Keys: see config/montecarlo_corridor.yaml.
scenario: config/default.yaml
sets:
  - planner.max_time_ms=60000   # reproducible: the expansion budget binds, not wall time
trials: 30
seed: 16160
path_sample_s: 0.2
variants:
  - {name: search, sets: [planner.variant=search]}
  - {name: search_collision_cost, sets: [planner.variant=search_collision_cost]}
  - {name: path_based, sets: [planner.variant=path_based]}
levels:
  # MIL-F-8785C severe turbulence (sigma 2.1-5 m/s) on a 2 m/s crosswind: a quarter of the flights
  # crash (pilot, other seeds), mostly where the controller saturates near an obstacle.
  - {name: severe_2, sets: [wind.model=dryden, wind.preset=mil_severe_45kt, "wind.mean=[0,2,0]"]}
  # The same turbulence on the preset's own mean (16.5 m/s at 1.5 m, log profile): far beyond
  # the vehicle's authority, every flight must crash (and within seconds, so it costs little).
  - {name: severe_preset_mean, sets: [wind.model=dryden, wind.preset=mil_severe_45kt]}
primary: {a: search_collision_cost, b: search, level: severe_2}
