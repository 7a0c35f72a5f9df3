#pragma once
// LoopConfig: the `loop:` section, the receding-horizon navigation loop (sim/closed_loop.h).
// Keys declared once in Serialize (config/param.h).
#include <string>

#include "config/param.h"

namespace quadloop::sim {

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
  int log_every = 1;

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
    a->Visit("log_every", &log_every, {"", ">= 1", "controller steps per log.csv row"});
  }
  void Validate() const;
};

}  // namespace quadloop::sim
