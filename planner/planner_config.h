#pragma once
// PlannerConfig: the `planner:` section of a scenario YAML. Each key's unit, range and help are
// declared once, in Serialize (config/param.h); Validate() enforces those ranges and throws
// std::invalid_argument("<key>: <value>: allowed <range>"). config/default.yaml is generated
// from the declarations (`quadloop config --defaults`).
#include <cstdint>

#include "config/param.h"
#include "planner/heuristic.h"
#include "planner/polynomial_smoothing.h"
#include "planner/primitive.h"

namespace quadloop::planner {

/// `planner.variant`: which planner MakePlanner builds (planner/planner.h).
enum class PlannerVariant {
  kSearch,               // lattice search, cost Jq + rho T (planner/search_planner.h)
  kSearchCollisionCost,  // the same, then + rho_c Jc inside a tunnel (CollisionCostConfig)
  kPathBased,            // grid path -> shortcut -> polynomial (planner/path_based_planner.h)
};
inline const auto& EnumNames(PlannerVariant) {
  static constexpr config::EnumName<PlannerVariant> kNames[] = {
      {PlannerVariant::kSearch, "search"},
      {PlannerVariant::kSearchCollisionCost, "search_collision_cost"},
      {PlannerVariant::kPathBased, "path_based"}};
  return kNames;
}

/// `planner.stop_check_until`: which states of a first-period primitive the lattice search's
/// stop check tests (planner/lattice_search.h).
enum class StopCheckUntil {
  kAuto,          // horizon on 3-D maps, primitive_end on 2-D maps
  kHorizon,       // its states up to stop_check_s (the loop's own rule)
  kPrimitiveEnd,  // and the end state of a primitive that starts before stop_check_s
};
inline const auto& EnumNames(StopCheckUntil) {
  static constexpr config::EnumName<StopCheckUntil> kNames[] = {
      {StopCheckUntil::kAuto, "auto"},
      {StopCheckUntil::kHorizon, "horizon"},
      {StopCheckUntil::kPrimitiveEnd, "primitive_end"}};
  return kNames;
}

/// `planner.rest_bound`: which lower bound lqmt_steps gives when a plan must end at rest (every
/// plan of the closed loop): the least effort to the rest box, or to a free end state.
enum class RestBound {
  kOn,    // the rest box on every map
  kOff,   // the free end state on every map
  kAuto,  // the rest box on 3-D maps, the free end state on 2-D maps (quadloop before session 13)
};
inline const auto& EnumNames(RestBound) {
  static constexpr config::EnumName<RestBound> kNames[] = {
      {RestBound::kOn, "on"}, {RestBound::kOff, "off"}, {RestBound::kAuto, "auto"}};
  return kNames;
}

/// `planner.collision_check`: how a primitive is tested against the map.
enum class CollisionCheck {
  kSweep,    // every cell of the box swept by each piece (exact, no corner clipping)
  kSamples,  // only the sample points, one cell apart per axis (as MPL)
};
inline const auto& EnumNames(CollisionCheck) {
  static constexpr config::EnumName<CollisionCheck> kNames[] = {
      {CollisionCheck::kSweep, "sweep"}, {CollisionCheck::kSamples, "samples"}};
  return kNames;
}

/// `planner.smoothing`: polynomial through the search waypoints, or none.
enum class SearchSmoothing { kNone, kMinJerk, kMinSnap };
inline const auto& EnumNames(SearchSmoothing) {
  static constexpr config::EnumName<SearchSmoothing> kNames[] = {
      {SearchSmoothing::kNone, "none"},
      {SearchSmoothing::kMinJerk, "min_jerk"},
      {SearchSmoothing::kMinSnap, "min_snap"}};
  return kNames;
}

/// Planning with motion uncertainty (Liu's thesis, ch. "collision cost"): potential
/// U(d) = f_max (1 - d/d_thr)^k for d < d_thr, 0 otherwise, integrated along the trajectory as
/// Jc = int U(d(p)) |v| dt and added to the cost with weight rho_c, inside a tunnel around the
/// nominal (rho_c = 0) plan. Eq. 5.7's velocity term adds rho_v Jv,
/// Jv = int max(0, dU/dt) |v| dt with dU/dt = grad U . v: moving toward an obstacle costs in
/// proportion to the square of the speed, moving along an iso-line of U costs nothing.
/// (int max(0, dU/dt) dt alone is the rise of U along the path whatever the speed, so it could
/// not slow a trajectory; the |v| weight, as in Jc, makes the cost of a path grow with speed.)
struct CollisionCostConfig {
  double f_max = 1.0;
  double d_thr = 1.0;
  double k = 2.0;
  double rho_c = 50.0;
  double rho_v = 0.0;
  double tunnel_radius = 1.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("f_max", &f_max, {"", "> 0", "potential at contact, U(0)"});
    a->Visit("d_thr", &d_thr,
             {"m", "auto or > 0",
              "the potential is zero beyond this clearance (distance to the inflated obstacles); "
              "auto: the vehicle's hull radius + the predicted 3-sigma statistical funnel of the "
              "scenario's wind (sim/loop/funnel_analysis.h), resolved with the scenario"});
    a->Visit("k", &k, {"", "[1, 16]", "exponent of (1 - d/d_thr)"});
    a->Visit("rho_c", &rho_c,
             {"s^-1", ">= 0",
              "weight of the collision cost Jc in the total cost (chosen by "
              "config/montecarlo_tune_rho_c.yaml, see README)"});
    a->Visit("rho_v", &rho_v,
             {"", ">= 0",
              "weight of the velocity term Jv = int max(0, grad U . v) |v| dt (Eq. 5.7: slow "
              "down when moving toward obstacles), same sampling and tunnel as Jc; 0: off"});
    a->Visit("tunnel_radius", &tunnel_radius,
             {"m", "auto or > 0",
              "radius of the tunnel around the nominal plan in which the collision cost is "
              "active (1e9: global); auto: 2 d_thr (resolved d_thr), room for the plan to move "
              "d_thr off an obstacle the nominal grazes plus a lattice step's swing"});
  }
  void Validate() const;  // keys reported as "collision_cost.<key>"
};

/// `planner.path_based.time_allocation`: how the baseline's segment times are chosen.
enum class TimeAllocation {
  kProfile,     // a speed profile along the whole path (corner limits, a_max passes)
  kRestToRest,  // each segment trapezoidal from rest to rest (the earlier baseline)
};
inline const auto& EnumNames(TimeAllocation) {
  static constexpr config::EnumName<TimeAllocation> kNames[] = {
      {TimeAllocation::kProfile, "profile"}, {TimeAllocation::kRestToRest, "rest_to_rest"}};
  return kNames;
}

/// Path-based baseline (planner/path_based_planner.h): grid search for a geometric path, then a
/// polynomial through its waypoints.
struct PathBasedConfig {
  int connectivity = 8;
  bool shortcut = true;
  SmoothingOrder order = SmoothingOrder::kMinSnap;
  TimeAllocation time_allocation = TimeAllocation::kProfile;
  int max_refinements = 5;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("connectivity", &connectivity,
             {"", "4 | 8 | 6 | 26",
              "grid neighbours: 4 | 8 on 2-D maps, 6 | 26 on 3-D maps (on a 2-D map 6 -> 4 and "
              "26 -> 8, on a 3-D map 4 -> 6 and 8 -> 26)"});
    a->Visit("shortcut", &shortcut,
             {"", "", "line-of-sight shortcutting of the grid path (on the inflated map)"});
    a->Visit("order", &order, {"", "", "polynomial through the waypoints"});
    a->Visit("time_allocation", &time_allocation,
             {"", "",
              "profile: speed profile along the whole path, corner limits sqrt(a_max R) from "
              "the turn angles, forward/backward passes at a_max (PathSpeedProfile); "
              "rest_to_rest: each segment from rest to rest"});
    a->Visit(
        "max_refinements", &max_refinements,
        {"", "[0, 50]", "times a colliding segment is split at its midpoint before giving up"});
  }
  void Validate() const;  // keys reported as "path_based.<key>"
};

/// `planner.yaw.mode`: the heading of the plan.
enum class YawMode {
  kNone,     // no yaw in the search: the trajectory's constant `yaw` (the loop's), as before
  kPlanned,  // yaw jointly searched as a 4th dimension, heading kept on the motion (below)
};
inline const auto& EnumNames(YawMode) {
  static constexpr config::EnumName<YawMode> kNames[] = {{YawMode::kNone, "none"},
                                                         {YawMode::kPlanned, "planned"}};
  return kNames;
}

/// Planning with a limited field of view (thesis section 5.2; planner/lattice_search.h): the
/// yaw psi is a 4th dimension of the lattice with its own primitive, a constant yaw
/// acceleration w in {-acc_max .. acc_max} (`samples` steps per side) for dt, state (psi, r),
/// |r| <= rate_max. Constraint: wherever the horizontal speed exceeds speed_threshold, the
/// angle between the horizontal velocity direction and the heading stays within
/// +-(fov_deg / 2 - margin_deg). Cost: + weight * int w^2 dt. Search variants only.
struct YawConfig {
  YawMode mode = YawMode::kNone;
  double rate_max = 1.5;
  double acc_max = 3.0;
  int samples = 1;
  double fov_deg = 90.0;
  double margin_deg = 10.0;
  double speed_threshold = 0.5;
  double weight = 1.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("mode", &mode,
             {"", "",
              "none: constant heading (the loop's); planned: yaw searched jointly with the "
              "position, keeping the motion inside the sensor's field of view"});
    a->Visit("rate_max", &rate_max, {"rad/s", "> 0", "yaw rate limit |r| of the yaw primitives"});
    a->Visit("acc_max", &acc_max,
             {"rad/s^2", "> 0", "bound of the yaw primitive's input, the yaw acceleration |w|"});
    a->Visit("samples", &samples,
             {"", "[1, 10]", "yaw input grid steps on each side of 0 (2 samples + 1 values)"});
    a->Visit("fov_deg", &fov_deg, {"deg", "(0, 360]", "field of view the heading must keep"});
    a->Visit("margin_deg", &margin_deg,
             {"deg", ">= 0",
              "the velocity direction stays within +-(fov_deg / 2 - margin_deg) of the heading; "
              "must be < fov_deg / 2"});
    a->Visit("speed_threshold", &speed_threshold,
             {"m/s", "> 0",
              "the constraint applies where the horizontal speed exceeds this (below it the "
              "vehicle may turn on the spot)"});
    a->Visit("weight", &weight, {"", ">= 0", "weight of the yaw effort int w^2 dt in the cost"});
  }
  /// fov_deg / 2 - margin_deg, rad.
  double HalfAngleRad() const;
};

/// Search-based motion planner (lattice of constant-control primitives + A*) and the variants.
/// The state dimension (2-D or 3-D) is taken from the map.
struct PlannerConfig {
  PlannerVariant variant = PlannerVariant::kSearch;
  ControlOrder control = ControlOrder::kAcc;
  double u_max = 2.0;
  int samples = 1;
  double dt = 0.5;
  double v_max = 3.0;
  double a_max = 3.0;
  double j_max = 0.0;
  double rho = 10.0;
  double goal_tolerance = 0.5;
  double epsilon = 1.0;
  HeuristicKind heuristic = HeuristicKind::kLqmtSteps;
  RestBound rest_bound = RestBound::kOn;
  double robot_radius = 0.4;
  std::int64_t max_expansions = 500000;
  std::int64_t stop_max_expansions = 20000;
  double max_time_ms = 60000.0;
  bool unknown_is_occupied = false;
  StopCheckUntil stop_check_until = StopCheckUntil::kAuto;
  CollisionCheck collision_check = CollisionCheck::kSweep;
  SearchSmoothing smoothing = SearchSmoothing::kNone;
  CollisionCostConfig collision_cost;
  PathBasedConfig path_based;
  YawConfig yaw;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("variant", &variant, {"", "", ""});
    a->Visit("control", &control,
             {"", "", "primitive input: acceleration (state p, v) or jerk (state p, v, a)"});
    a->Visit("u_max", &u_max,
             {"m/s^2 (acc) or m/s^3 (jrk)", "> 0", "per-axis bound of the primitive input"});
    a->Visit("samples", &samples,
             {"", "[1, 10]",
              "input grid steps on each side of 0 per axis (2 samples + 1 values per axis)"});
    a->Visit("dt", &dt, {"s", "(0, 10]", "duration of one primitive"});
    a->Visit("v_max", &v_max, {"m/s", "> 0", "per-axis (L-inf) speed limit"});
    a->Visit("a_max", &a_max,
             {"m/s^2", "> 0",
              "per-axis acceleration limit (acc control: inputs with |u_i| > a_max are dropped)"});
    a->Visit("j_max", &j_max,
             {"m/s^3", ">= 0 (0 = u_max)",
              "per-axis jerk limit under jrk control (inputs with |u_i| > j_max are dropped)"});
    a->Visit("rho", &rho, {"", ">= 0", "weight of time in the cost Jq + rho T"});
    a->Visit("goal_tolerance", &goal_tolerance,
             {"m", "> 0",
              "half-size of the L-inf goal box around the goal position (any velocity is "
              "accepted unless the request asks for the goal at rest)"});
    a->Visit("epsilon", &epsilon, {"", ">= 1", "weighted-A* inflation of the heuristic"});
    a->Visit("heuristic", &heuristic,
             {"", "",
              "cheap: rho * time lower bound; lqmt: min over continuous T of the unconstrained "
              "min-effort cost + rho T; lqmt_steps: the same over whole steps T = k dt, tighter "
              "(planner/heuristic.h)"});
    a->Visit("rest_bound", &rest_bound,
             {"", "",
              "lqmt_steps for a plan that must end at rest (every closed-loop "
              "plan): on bounds the effort to the rest box, off to a free end state; the same "
              "lattice cost is found either way, on with fewer expansions (the 2-D corridor "
              "flight: a quarter of them under acc, an eleventh under jrk), the plan among "
              "equal-cost ones may differ; auto = on for 3-D maps, off for 2-D (how the 2-D "
              "studies before session 13 were flown)"});
    a->Visit("robot_radius", &robot_radius,
             {"m", ">= 0",
              "obstacle inflation of the planning map (vehicle collision radius "
              "0.35 m)"});
    a->Visit("max_expansions", &max_expansions, {"nodes", ">= 1", "A* budget in nodes"});
    a->Visit("stop_max_expansions", &stop_max_expansions,
             {"nodes", ">= 1",
              "budget of the stop search (PlanStop, planner/safe_stop.h): a lattice search from "
              "the current state to any state at rest on known-free cells"});
    a->Visit("max_time_ms", &max_time_ms,
             {"ms", "> 0",
              "A* budget in wall time. A wall-time budget makes a flight depend on machine load, "
              "so the default lets max_expansions bind; the loop counts slow plans as overruns"});
    a->Visit("unknown_is_occupied", &unknown_is_occupied,
             {"", "", "unknown map cells are occupied (true) or free (false)"});
    a->Visit("stop_check_until", &stop_check_until,
             {"", "",
              "the search's stop check of its first-period "
              "primitives: horizon tests their states up to the re-plan period (the loop's own "
              "check); primitive_end also the end state of a primitive that outlasts the period "
              "(dt 0.5 s > 1/3 s: stricter than the loop, a plan cannot start a motion whose "
              "braking room it needs only later, so under a low ceiling it rests through its "
              "first primitive at every re-plan); auto = horizon on 3-D maps, primitive_end on "
              "2-D maps (the 2-D studies were flown with it)"});
    a->Visit("collision_check", &collision_check,
             {"", "",
              "sweep: every cell of the box swept by each piece of a primitive (exact, no corner "
              "clipping); samples: only the sample points, one cell apart per axis (as MPL)"});
    a->Visit("smoothing", &smoothing,
             {"", "",
              "polynomial through the search waypoints, kept only if collision-free and within "
              "limits"});
    a->Visit("collision_cost", &collision_cost,
             {"", "", "planning with motion uncertainty (variant search_collision_cost)"});
    a->Visit("path_based", &path_based,
             {"", "",
              "traditional baseline: grid path -> shortcut -> polynomial (variant "
              "path_based)"});
    a->Visit("yaw", &yaw,
             {"", "",
              "planning with a limited field of view: yaw as a 4th searched dimension (search "
              "variants)"});
  }
  void Validate() const;

  /// Effective jerk limit for jrk control (j_max, or u_max when j_max == 0).
  double EffectiveJerkLimit() const { return j_max > 0.0 ? j_max : u_max; }
};

}  // namespace quadloop::planner
