#pragma once
// LoopConfig: the `loop:` section, the receding-horizon navigation loop (sim/closed_loop.h).
// Keys declared once in Serialize (config/param.h).
#include <string>

#include "config/param.h"
#include "planner/map_config.h"

namespace quadloop::sim {

/// Where the heading reference of the controller comes from (loop.yaw_mode).
enum class LoopYawMode {
  kAuto,      // planned with planner.yaw.mode planned, else fixed (resolved with the scenario)
  kFixed,     // mission.start_yaw throughout, yaw rate 0
  kVelocity,  // turned toward the reference's horizontal velocity after the fact (YawFollower;
              // at rest toward the trajectory's next faster velocity)
  kPlanned,   // the flown trajectory's own yaw profile (planner::Trajectory::Sample)
};
inline const auto& EnumNames(LoopYawMode) {
  static constexpr config::EnumName<LoopYawMode> kNames[] = {{LoopYawMode::kAuto, "auto"},
                                                             {LoopYawMode::kFixed, "fixed"},
                                                             {LoopYawMode::kVelocity, "velocity"},
                                                             {LoopYawMode::kPlanned, "planned"}};
  return kNames;
}

/// What the planner is asked to reach at each re-plan (loop.target).
enum class LoopTarget {
  kAuto,      // grid_path in 3-D, goal in 2-D
  kGoal,      // the goal, projected into the map window (goal_edge_margin_m)
  kGridPath,  // the point target_path_m along a shortest grid path toward it
};
inline const auto& EnumNames(LoopTarget) {
  static constexpr config::EnumName<LoopTarget> kNames[] = {{LoopTarget::kAuto, "auto"},
                                                            {LoopTarget::kGoal, "goal"},
                                                            {LoopTarget::kGridPath, "grid_path"}};
  return kNames;
}

struct LoopConfig {
  double replan_hz = 3.0;
  double planning_budget_s = 0.1;
  bool charge_measured_latency = false;
  int planning_dim = 2;
  double altitude_m = 1.5;
  double ground_filter_m = 0.3;
  double stuck_time_s = 10.0;
  double stuck_progress_m = 0.5;
  double goal_edge_margin_m = 1.0;
  LoopTarget target = LoopTarget::kAuto;
  double target_path_m = 6.0;
  double target_unknown_factor = 1.0;
  planner::AutoOnOff known_fallback = planner::AutoOnOff::kAuto;
  double known_fallback_after_s = 2.0;
  int log_every = 1;
  LoopYawMode yaw_mode = LoopYawMode::kAuto;
  double yaw_rate_max = 1.5;
  double yaw_acc_max = 3.0;
  double yaw_hold_speed_mps = 0.3;
  double seen_speed_mps = 1.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("replan_hz", &replan_hz, {"Hz", "(0, 50]", "re-planning rate"});
    a->Visit("planning_budget_s", &planning_budget_s,
             {"s", "(0, 1]; at most 1 / replan_hz",
              "sim time one plan is given: each cycle plans from the reference this far ahead, "
              "and the plan takes over there (the latency charged, deterministic)"});
    a->Visit("charge_measured_latency", &charge_measured_latency,
             {"", "",
              "charge the measured planning wall time instead (non-deterministic; a plan later "
              "than planning_budget_s is dropped)"});
    a->Visit("planning_dim", &planning_dim,
             {"", "2 | 3", "2: plan in the horizontal plane at altitude_m"});
    a->Visit("altitude_m", &altitude_m, {"m", "(0, 100]", "flight altitude of 2-D planning"});
    a->Visit("ground_filter_m", &ground_filter_m,
             {"m", ">= 0",
              "2-D planning: lidar hits below this height are the ground, not obstacles (the "
              "tilted scan plane meets the floor); 3-D planning maps the floor"});
    a->Visit("stuck_time_s", &stuck_time_s,
             {"s", "> 0", "stuck: no progress toward the goal for this long ..."});
    a->Visit("stuck_progress_m", &stuck_progress_m, {"m", "> 0", "... of at least this much"});
    a->Visit("goal_edge_margin_m", &goal_edge_margin_m,
             {"m", ">= 0", "a goal beyond the map is projected to its edge minus this margin"});
    a->Visit("target", &target,
             {"", "",
              "the planner's target at each re-plan: goal = the goal projected into the map "
              "window; grid_path = the point target_path_m along a shortest 26-connected grid "
              "path (inflated map, unknown cells free) from the plan's start to that projected "
              "goal, after string pulling (the local goal of the thesis's receding-horizon "
              "planning: the search's obstacle-blind heuristic then meets a detour only near "
              "the vehicle); the projected goal itself when the path is shorter or not found; "
              "auto = grid_path in 3-D, goal in 2-D (the 2-D studies' flights)"});
    a->Visit("target_path_m", &target_path_m,
             {"m", "(0, 1000]", "loop.target grid_path: how far along the grid path"});
    a->Visit("target_unknown_factor", &target_unknown_factor,
             {"", "[1, 100]",
              "loop.target grid_path: a step of the grid path into an unknown cell costs this "
              "many times its length (1: unknown cells as free as seen ones; > 1: the path "
              "prefers space the lidar has seen, e.g. a seen window over the unseen top of a "
              "wall)"});
    a->Visit("known_fallback", &known_fallback,
             {"", "",
              "known-space fallback: after known_fallback_after_s without progress toward the "
              "goal, each re-plan first plans on the map whose unknown cells are obstacles (the "
              "optimistic map's inflated obstacles plus every unknown cell; planner.robot_radius "
              "kept from seen obstacles only) toward the seen free cell nearest the target, and "
              "flies that plan if one is found (the optimistic plan otherwise): a plan that rests "
              "because its way runs through unseen space (the top of a wall above a 30 deg "
              "lidar) is replaced by one through space already seen (the wall's window); auto = "
              "on in 3-D, off in 2-D (the 2-D studies' flights)"});
    a->Visit("known_fallback_after_s", &known_fallback_after_s,
             {"s", "(0, 1000]",
              "loop.known_fallback: time without progress (loop.stuck_progress_m toward the "
              "goal) before it plans in known space"});
    a->Visit("log_every", &log_every, {"", ">= 1", "controller steps per log.csv row"});
    a->Visit(
        "yaw_mode", &yaw_mode,
        {"", "",
         "heading reference: auto = planned with planner.yaw.mode planned, else fixed; "
         "fixed = mission.start_yaw throughout; velocity = the sensor's "
         "field of view (lidar.yaw_offset_deg) turned toward the reference's horizontal "
         "velocity after the fact, within yaw_rate_max and yaw_acc_max, held below "
         "yaw_hold_speed_mps; planned = the trajectory's own yaw profile (its Sample), planned "
         "by the search with planner.yaw.mode planned (without it: the constant heading, as "
         "fixed); planner.yaw.mode planned refuses fixed and velocity"});
    a->Visit("yaw_rate_max", &yaw_rate_max,
             {"rad/s", "(0, 20]", "yaw_mode velocity: largest yaw rate of the heading reference"});
    a->Visit("yaw_acc_max", &yaw_acc_max,
             {"rad/s^2", "(0, 200]",
              "yaw_mode velocity: largest yaw acceleration (the yaw-rate feed-forward stays "
              "continuous)"});
    a->Visit("yaw_hold_speed_mps", &yaw_hold_speed_mps,
             {"m/s", ">= 0",
              "yaw_mode velocity: below this horizontal reference speed the heading turns toward "
              "the trajectory's first faster velocity within 3 s, else is held"});
    a->Visit("seen_speed_mps", &seen_speed_mps,
             {"m/s", ">= 0",
              "the seen-before-entered metric (summary seen_fraction) is also given over the path "
              "flown faster than this (seen_fast_fraction)"});
  }
  void Validate() const;
};

}  // namespace quadloop::sim
