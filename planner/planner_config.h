#pragma once
// PlannerConfig: every key of the `planner:` section of a scenario YAML, with unit, default and
// allowed range. Loaded strictly by the lead's sim/config.h through Serialize(); checked by
// Validate(), which throws std::invalid_argument("<key>: <value>: <allowed>").
#include <cstdint>
#include <string>

namespace quadloop::planner {

/// Planning with motion uncertainty (Liu's thesis, ch. "collision cost"): potential
/// U(d) = f_max (1 - d/d_thr)^k for d < d_thr, 0 otherwise, integrated along the trajectory as
/// Jc = int U(d(p)) |v| dt and added to the cost with weight rho_c, inside a tunnel around the
/// nominal (rho_c = 0) plan.
struct CollisionCostConfig {
  double f_max = 1.0;           // potential at the obstacle surface, unitless, default 1, > 0
  double d_thr = 1.0;           // distance at which the potential vanishes, m, default 1, > 0
  double k = 2.0;               // exponent of the potential, unitless, default 2, >= 1
  double rho_c = 50.0;          // weight of Jc in the total cost, s^-1-ish, default 50, >= 0
  double tunnel_radius = 1.0;   // radius of the ball swept along the nominal plan in which the
                                // collision cost is active, m, default 1, > 0 (1e9 = global)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("f_max", &f_max);
    a->Visit("d_thr", &d_thr);
    a->Visit("k", &k);
    a->Visit("rho_c", &rho_c);
    a->Visit("tunnel_radius", &tunnel_radius);
  }
  void Validate() const;  // keys reported as "collision_cost.<key>"
};

/// Path-based baseline (implemented by the maps engineer, planner/path_based_planner.h): grid
/// search for a geometric path, then a polynomial through its waypoints.
struct PathBasedConfig {
  int connectivity = 8;          // grid neighbourhood: 4|8 (2-D) or 6|26 (3-D); on a 2-D map
                                 // 6 -> 4 and 26 -> 8, on a 3-D map 4 -> 6 and 8 -> 26; default 8
  bool shortcut = true;          // drop waypoints with line of sight to their predecessor's
                                 // predecessor (on the inflated map), default true
  std::string order = "min_snap";  // polynomial through the waypoints: min_jerk|min_snap
  int max_refinements = 5;       // times a colliding segment is split at its midpoint before
                                 // giving up, default 5, range [0, 50]

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("connectivity", &connectivity);
    a->Visit("shortcut", &shortcut);
    a->Visit("order", &order);
    a->Visit("max_refinements", &max_refinements);
  }
  void Validate() const;  // keys reported as "path_based.<key>"
};

/// Search-based motion planner (lattice of constant-control primitives + A*) and the variants.
/// The state dimension (2-D or 3-D) is taken from the map.
struct PlannerConfig {
  std::string variant = "search";  // search|search_collision_cost|path_based, default search
  std::string control = "acc";     // primitive input: acc (state p,v) | jrk (state p,v,a)
  double u_max = 2.0;              // per-axis max control (m/s^2 for acc, m/s^3 for jrk),
                                   // default 2, > 0
  int samples = 1;                 // control steps per side per axis: u in {-u_max..u_max} with
                                   // 2*samples+1 values per axis; default 1, range [1, 10]
  double dt = 0.5;                 // duration of one primitive, s, default 0.5, range (0, 10]
  double v_max = 3.0;              // per-axis (L-inf) speed limit, m/s, default 3, > 0
  double a_max = 3.0;              // per-axis acceleration limit, m/s^2, default 3, > 0 (acc
                                   // control: controls with |u_i| > a_max are dropped)
  double j_max = 0.0;              // per-axis jerk limit for jrk control, m/s^3, default 0 =
                                   // u_max; >= 0 (controls with |u_i| > j_max are dropped)
  double rho = 10.0;               // weight of time in the cost Jq + rho T, default 10, >= 0
  double goal_tolerance = 0.5;     // half-size of the L-inf goal box around the goal position
                                   // (any velocity/acceleration is accepted), m, default 0.5, > 0
  double epsilon = 1.0;            // weighted-A* inflation of the heuristic, default 1, >= 1
  std::string heuristic = "lqmt_steps";  // cheap (rho * time lower bound) | lqmt (min over
                                   // continuous T of the unconstrained min-effort cost + rho T:
                                   // closed form for acc, root finding for jrk) | lqmt_steps
                                   // (the same over whole steps T = k dt, tighter), default
                                   // lqmt_steps; see planner/heuristic.h
  double robot_radius = 0.3;       // inflation of the occupancy map, m, default 0.3, >= 0
  std::int64_t max_expansions = 500000;  // A* budget, nodes, default 500000, >= 1
  double max_time_ms = 250.0;      // A* wall-time budget, ms, default 250, > 0
  bool unknown_is_occupied = false;  // treat unknown cells as obstacles, default false
  std::string collision_check = "sweep";  // sweep: every cell of the box swept by each piece
                                   // of a primitive (exact, no corner clipping) | samples: only
                                   // the sample points, one cell apart per axis (reference)
  std::string smoothing = "none";  // none|min_jerk|min_snap through the search waypoints,
                                   // kept only if collision-free and within limits
  CollisionCostConfig collision_cost;  // variant search_collision_cost
  PathBasedConfig path_based;          // variant path_based

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("variant", &variant);
    a->Visit("control", &control);
    a->Visit("u_max", &u_max);
    a->Visit("samples", &samples);
    a->Visit("dt", &dt);
    a->Visit("v_max", &v_max);
    a->Visit("a_max", &a_max);
    a->Visit("j_max", &j_max);
    a->Visit("rho", &rho);
    a->Visit("goal_tolerance", &goal_tolerance);
    a->Visit("epsilon", &epsilon);
    a->Visit("heuristic", &heuristic);
    a->Visit("robot_radius", &robot_radius);
    a->Visit("max_expansions", &max_expansions);
    a->Visit("max_time_ms", &max_time_ms);
    a->Visit("unknown_is_occupied", &unknown_is_occupied);
    a->Visit("collision_check", &collision_check);
    a->Visit("smoothing", &smoothing);
    a->Visit("collision_cost", &collision_cost);
    a->Visit("path_based", &path_based);
  }
  void Validate() const;

  /// Effective jerk limit for jrk control (j_max, or u_max when j_max == 0).
  double EffectiveJerkLimit() const { return j_max > 0.0 ? j_max : u_max; }
};

}  // namespace quadloop::planner
