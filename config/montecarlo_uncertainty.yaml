# quadloop Monte Carlo study of issue 15: does planning with motion uncertainty (the collision
# cost, d_thr from the predicted funnel) make flights safer than the nominal planner flown AT THE
# SAME SPEED? `quadloop montecarlo --config config/montecarlo_uncertainty.yaml --jobs 2
# --out docs/uncertainty/batch` (README, "Planning with motion uncertainty").
#
# Keys: see config/montecarlo_corridor.yaml and sim/scenario/sweep_config.h. New here:
#   levels[].trials         trials per cell at that level (0 or absent: `trials`)
#   variants[].trials       at most this many trials per cell of that variant (0 or absent: no cap)
#   variants[].speed_matched {base, match}: variant base's sets, then planner.v_max bisected on
#                           calm flights (seed of trial 0, wind off, the level's world) until
#                           its calm time to goal is within `tolerance` of variant match's;
#                           recorded in sweep.json and summary.json cells (`speed_match`)
#
# Pre-registered before any trial of this file was flown (issue 15):
#   PRIMARY   crash rate of search_cc_auto vs search_speed_matched at level gaps_breeze_2.5,
#             paired exact McNemar test (two-sided, alpha 0.05), up to 800 pairs (`primary`
#             below; a run stopped early reports the pairs flown, all of them whole pairs).
#   SECONDARY (continuous, because crash counts inside authority may be ~0) the paired
#             difference in each flight's minimum clearance (a - b, same pair), mean and 95 %
#             t interval (summary.json pairs: min_clearance_diff_*), same pair, same level.
#   Everything else (other pairs, levels, the corridor, time to goal) is descriptive.
# Trial order: trial k of every cell runs before trial k + 1 of any, so a run stopped early holds
# whole pairs (sim/montecarlo/montecarlo.cc); --resume continues it.
scenario: config/default.yaml
sets:
  # Reproducible flights (expansion budget binds, not wall time) and room for the wind inside
  # the 35 degree tilt authority (as config/montecarlo_corridor.yaml).
  - planner.max_time_ms=60000
  - planner.a_max=2
  - world=worlds/gaps.xml
trials: 100
seed: 15
path_sample_s: 0.2
primary: {a: search_cc_auto, b: search_speed_matched, level: gaps_breeze_2.5}
variants:
  # Compute (2 cores shared by five engineers): the 800 pairs go to the primary comparison's two
  # arms; the descriptive arms fly at most 100 trials per cell.
  - {name: search, trials: 100, sets: [planner.variant=search]}
  # The nominal planner at the collision-cost planner's calm pace (the control arm). u_max is
  # scaled with v_max (scale_u_max): the lattice's velocities are steps of u_max dt, so without
  # it the search's time to goal jumps with v_max (calm gaps.xml, measured: v_max 3 -> 19.3 s,
  # 2.5 -> 21.1 s, 2.0 -> 29.4 s) and a 1 % match may not exist; scaled, the same lattice is
  # flown slower (v_max 1.8 -> 25.0 s, 1.6 -> 27.5 s).
  - name: search_speed_matched
    sets: []
    speed_matched: {base: search, match: search_cc_auto, tolerance: 0.01, max_flights: 10,
                    scale_u_max: true}
  # Collision cost with d_thr = hull radius + predicted 3-sigma funnel of the level's wind and
  # tunnel 2 d_thr (sim/loop/closed_loop.h AutoCollisionCostOf), without and with Eq. 5.7
  # (rho_v = 100 = 10 rho: the weight at which the velocity term pays for the time it costs,
  # test/planner/velocity_penalty_test.cc).
  - name: search_cc_auto
    sets: [planner.variant=search_collision_cost, planner.collision_cost.d_thr=auto,
           planner.collision_cost.tunnel_radius=auto]
  - name: search_cc_auto_rho_v
    trials: 100
    sets: [planner.variant=search_collision_cost, planner.collision_cost.d_thr=auto,
           planner.collision_cost.tunnel_radius=auto, planner.collision_cost.rho_v=100]
  - {name: path_based, trials: 100, sets: [planner.variant=path_based]}
levels:
  # Dryden frozen fields (dryden_field) across the hall (+y), both inside authority: margin left
  # at 3 sigma (`quadloop check` with the level's sets) light_air +1.08 m/s^2, breeze_2.5
  # (W20 2.5 m/s) +0.11 m/s^2. Predicted 3-sigma funnel on gaps.xml: calm 0.045 m (the drag
  # bias at cruise), light_air 0.062 m, breeze_2.5 0.078 m.
  # Calm: only the lidar noise differs between trials (the must-show figures of issue 15).
  - {name: gaps_calm, trials: 5, sets: [wind.model=none]}
  - name: gaps_light_air
    trials: 20
    sets: [wind.model=dryden_field, wind.preset=light_air, wind.direction_deg=90]
  - name: gaps_breeze_2.5
    trials: 800
    sets: [wind.model=dryden_field, wind.w20_mps=2.5, wind.direction_deg=90]
  - {name: corridor_calm, trials: 3, sets: [world=worlds/corridor.xml, wind.model=none]}
  - name: corridor_breeze_2.5
    trials: 20
    sets: [world=worlds/corridor.xml, wind.model=dryden_field, wind.w20_mps=2.5,
           wind.direction_deg=90]
