# quadloop default scenario: the Pelican flies the obstacle corridor in still air.
# Every key is listed with its unit, default and allowed range. Any key can be overridden on the
# command line: --set key.path=value (value read as YAML), e.g. --set mission.goal=[30,0,1.5].
# Paths are absolute, relative to the working directory, or relative to the source tree.

model: models/pelican.xml      # MJCF of the vehicle (mass, inertia, rotors come from it)
world: worlds/corridor.xml     # MJCF of the static world (worlds/empty.xml, single_obstacle.xml, ...)
seed: 1                        # base seed of every random part, integer >= 0

sim:
  timestep: 0.001              # s, physics step, (0, 0.01]
  integrator: euler            # euler | rk4 (MuJoCo's semi-implicit Euler or RK4)

mission:
  # start, goal: [x, y, z] m, world. Default: the world's quadloop_start / quadloop_goal
  # numerics (corridor: [1, 0, 1.5] -> [39, 0, 1.5]). Must lie inside the world's bounds.
  # start: [1.0, 0.0, 1.5]
  # goal: [39.0, 0.0, 1.5]
  start_velocity: [0.0, 0.0, 0.0]  # m/s, world; a moving start (also for `quadloop plan`)
  start_yaw: 0.0               # rad, heading at the start
  max_time: 60.0               # s, (0, 36000]; the flight times out after this
  goal_radius: 0.5             # m, (0, 10]; goal reached within this distance ...
  goal_speed: 0.5              # m/s, (0, 10]; ... at no more than this speed

vehicle:                       # drag on the air-relative velocity (sim/drag.h)
  rotor_drag_xy: 0.4           # N/(m/s), >= 0; linear rotor drag along body x and y
  rotor_drag_z: 0.1            # N/(m/s), >= 0; linear drag along body z
  body_drag_quadratic: 0.025   # N/(m/s)^2, >= 0; quadratic body drag 0.5 rho Cd A

wind:                          # air velocity = mean + gusts + turbulence (sim/wind.h)
  model: none                  # none | constant | gusts | dryden
  mean: [0.0, 0.0, 0.0]        # m/s, world; steady wind (constant, gusts, dryden)
  gusts: []                    # 1-cosine gusts: [{start_s: s, duration_s: s > 0, amplitude: [x,y,z] m/s}]
  preset: light                # light | moderate | severe: W20 = 15 | 30 | 45 kt (Dryden intensity)
  w20_mps: 0.0                 # m/s, >= 0; wind speed at 20 ft, overrides the preset when > 0
  sigma_override: [0.0, 0.0, 0.0]  # m/s, >= 0; [su, sv, sw]; all zero: the formula; else used as given
  altitude_m: 0.0              # m, >= 0; altitude for the scale lengths (0: the vehicle's)
  airspeed_min_mps: 2.0        # m/s, > 0; floor on the airspeed V of the Dryden filters
  force_constant_N: [0.0, 0.0, 0.0]  # N, world; constant direct force disturbance
  force_sigma_N: 0.0           # N, >= 0; std dev per axis of a random (Gauss-Markov) force
  force_tau_s: 1.0             # s, > 0; correlation time of that random force

lidar:                         # Hokuyo UTM-30LX-class planar scanner on top (sim/lidar.h)
  rate_hz: 40.0                # Hz, (0, 1000]
  fov_deg: 270.0               # deg, (0, 360]
  beams: 1081                  # [1, 100000]
  range_min: 0.1               # m, [0, range_max)
  range_max: 30.0              # m, (range_min, 1000]; no return is reported as range_max, flagged
  noise_sigma_near: 0.01       # m, [0, 1]; Gaussian range noise up to noise_switch_range
  noise_sigma_far: 0.03        # m, [0, 1]; beyond it
  noise_switch_range: 10.0     # m, [0, 1000]
  enabled: true                # false: the closed loop takes no scans (no map: it flies blind)

controller:                    # PD position loop + SO(3) attitude loop (controller/controller_config.h)
  rate_hz: 500.0               # Hz, > 0
  kp: [25.0, 25.0, 30.0]       # 1/s^2, > 0; position gain per world axis
  kd: [10.0, 10.0, 11.0]       # 1/s, > 0; velocity gain per world axis
  k_R: [300.0, 300.0, 120.0]   # 1/s^2, > 0; attitude gain per body axis (scaled by inertia)
  k_w: [36.0, 36.0, 24.0]      # 1/s, > 0; body-rate gain per body axis
  max_tilt_deg: 35.0           # deg, (0, 80]
  thrust_headroom: 0.1         # [0, 0.45]; share of the rotor range kept for roll/pitch
  feed_forward_rates: true     # body rates from the reference jerk and yaw rate
  estimate_noise:              # Gaussian noise on the state the controller sees
    position_sigma_m: 0.0      # m, >= 0
    velocity_sigma_mps: 0.0    # m/s, >= 0
    attitude_sigma_rad: 0.0    # rad, >= 0

planner:                       # search-based motion planner (planner/planner_config.h)
  variant: search              # search | search_collision_cost | path_based
  control: acc                 # acc | jrk (acceleration- or jerk-controlled primitives)
  u_max: 2.0                   # m/s^2 (acc) or m/s^3 (jrk), > 0; per-axis input bound
  samples: 1                   # >= 1; input grid steps on each side of 0 per axis
  dt: 0.5                      # s, > 0; primitive duration
  v_max: 3.0                   # m/s, > 0; per-axis speed limit
  a_max: 3.0                   # m/s^2, > 0; per-axis acceleration limit
  j_max: 0.0                   # m/s^3, >= 0; jerk limit under jrk control (0: u_max)
  rho: 10.0                    # >= 0; weight of time in the cost Jq + rho T
  goal_tolerance: 0.5          # m, > 0; goal region, L-inf box half-width
  epsilon: 1.0                 # >= 1; weighted A* inflation of the heuristic
  heuristic: lqmt_steps        # cheap | lqmt (continuous T) | lqmt_steps (T = k dt, tighter)
  robot_radius: 0.4            # m, >= 0; obstacle inflation (vehicle collision radius 0.35 m)
  max_expansions: 500000       # >= 1; A* budget in nodes
  max_time_ms: 60000.0         # ms, > 0; A* budget in wall time. A wall-time budget makes a flight
                               # depend on machine load, so the scenario lets max_expansions bind
                               # (module default 250 ms); the loop counts slow plans as overruns
  unknown_is_occupied: false   # unknown map cells are occupied (true) or free (false)
  collision_check: sweep       # sweep (every cell a primitive can touch) | samples (points, as MPL)
  smoothing: none              # none | min_jerk | min_snap, re-checked and dropped if it fails
  collision_cost:              # planning with motion uncertainty (thesis section 5.1)
    f_max: 1.0                 # > 0; potential at contact, U(0)
    d_thr: 1.0                 # m, > 0; potential is zero beyond this clearance
    k: 2.0                     # > 0; exponent of (1 - d/d_thr)
    rho_c: 50.0                # >= 0; weight of the collision cost Jc (chosen by
                               # config/montecarlo_tune_rho_c.yaml, see README)
    tunnel_radius: 1.0         # m, > 0; tunnel around the nominal trajectory (large: global)
  path_based:                  # traditional baseline: grid path -> shortcut -> polynomial
    connectivity: 8            # 8 (2-D) | 26 (3-D) grid neighbours
    shortcut: true             # line-of-sight shortcutting of the grid path
    order: min_snap            # min_jerk | min_snap
    max_refinements: 5         # >= 0; re-tries that split a colliding segment

map:                           # occupancy grid built from the lidar (planner/map_config.h)
  resolution: 0.1              # m, > 0; cell size
  window_size_m: 24.0          # m, > 0; side of the sliding window around the vehicle
  height_m: 4.0                # m, > 0; vertical extent of 3-D maps

loop:                          # receding-horizon navigation loop (sim/loop_config.h)
  replan_hz: 3.0               # Hz, (0, 50]
  horizon_periods: 1.0         # planning periods, (0, 10]; plan from the reference at t + delta
  latency_periods: 1.0         # planning periods, (0, horizon_periods]; sim-time latency charged
  charge_measured_latency: false  # charge measured wall time instead (non-deterministic)
  planning_dim: 2              # 2 | 3; 2: plan in the horizontal plane at altitude_m
  altitude_m: 1.5              # m, (0, 100]; flight altitude of 2-D planning
  ground_filter_m: 0.3         # m, >= 0; lidar hits below this height are ground, not obstacles
  stuck_time_s: 10.0           # s, > 0; stuck: no progress toward the goal for this long ...
  stuck_progress_m: 0.5        # m, > 0; ... of at least this much
  goal_edge_margin_m: 1.0      # m, >= 0; a goal beyond the map is projected to its edge minus this
  log_every: 1                 # controller steps per log.csv row, >= 1

render:                        # off-screen videos (sim/render_config.h); used by run --video/--frames
  backend: auto                # auto | osmesa | egl (auto: egl, then osmesa)
  width: 1280                  # px, even, [16, 4096]
  height: 720                  # px, even, [16, 4096]
  fps: 30.0                    # frames per second of simulated time and of the video, (0, 240]
  camera: chase                # chase | top | fixed
  chase_distance: 3.0          # m, (0, 100]; horizontal distance behind the vehicle
  chase_height: 1.5            # m, [-100, 100]; height above the vehicle
  fixed_pos: [20.0, -24.0, 16.0]   # m, world; the fixed camera's position
  fixed_lookat: [20.0, 0.0, 0.0]   # m, world; the point it looks at
  top_view_min: [0.0, 0.0, 0.0]    # m, world; top view box (equal to max: the world's bounds)
  top_view_max: [0.0, 0.0, 0.0]
  quality: fast                # fast (no shadows/reflections, coarse floor) | nice (MuJoCo defaults)
  video_preset: ultrafast      # x264 preset: ultrafast | superfast | veryfast | faster | fast | medium
  video_crf: 23                # [0, 51], lower is better quality
  video_threads: 1             # [0, 16], ffmpeg encoder threads (0: ffmpeg decides)
  show_planned_path: true      # green: the active planned trajectory
  show_flown_path: true        # blue: the path flown so far
  show_lidar_hits: true        # red: the latest lidar hits
  show_map: true               # grey: occupied cells of the built map
  show_funnel: true            # yellow tube: the funnel bound around the reference
  show_tunnel: true            # cyan tube: the collision-cost planner's tunnel
  show_text: true              # time, speed, wind speed, planner status
  max_overlay_geoms: 15000     # [0, 100000]; overlay geoms beyond this are decimated
