#include "planner/planner.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "planner/path_based_planner.h"
#include "planner/search_planner.h"

namespace quadloop::planner {

namespace {

template <typename T>
[[noreturn]] void Fail(const std::string& key, const T& value, const std::string& allowed) {
  std::ostringstream s;
  s << key << ": " << value << ": allowed " << allowed;
  throw std::invalid_argument(s.str());
}

bool Finite(double x) { return std::isfinite(x); }

}  // namespace

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kInvalidStart: return "invalid_start";
    case PlanStatus::kInvalidGoal: return "invalid_goal";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kBudgetExhausted: return "budget_exhausted";
  }
  return "unknown";
}

void CollisionCostConfig::Validate() const {
  if (!(f_max > 0.0 && Finite(f_max))) Fail("collision_cost.f_max", f_max, "> 0");
  if (!(d_thr > 0.0 && Finite(d_thr))) Fail("collision_cost.d_thr", d_thr, "> 0");
  if (!(k >= 1.0 && k <= 16.0)) Fail("collision_cost.k", k, "[1, 16]");
  if (!(rho_c >= 0.0 && Finite(rho_c))) Fail("collision_cost.rho_c", rho_c, ">= 0");
  if (!(tunnel_radius > 0.0)) Fail("collision_cost.tunnel_radius", tunnel_radius, "> 0");
}

void PathBasedConfig::Validate() const {
  if (connectivity != 4 && connectivity != 8 && connectivity != 6 && connectivity != 26) {
    Fail("path_based.connectivity", connectivity, "4|8|6|26");
  }
  if (order != "min_jerk" && order != "min_snap") {
    Fail("path_based.order", order, "min_jerk|min_snap");
  }
  if (max_refinements < 0 || max_refinements > 50) {
    Fail("path_based.max_refinements", max_refinements, "[0, 50]");
  }
}

void PlannerConfig::Validate() const {
  if (variant != "search" && variant != "search_collision_cost" && variant != "path_based") {
    Fail("variant", variant, "search|search_collision_cost|path_based");
  }
  if (control != "acc" && control != "jrk") Fail("control", control, "acc|jrk");
  if (!(u_max > 0.0 && Finite(u_max))) Fail("u_max", u_max, "> 0");
  if (samples < 1 || samples > 10) Fail("samples", samples, "[1, 10]");
  if (!(dt > 0.0 && dt <= 10.0)) Fail("dt", dt, "(0, 10]");
  if (!(v_max > 0.0 && Finite(v_max))) Fail("v_max", v_max, "> 0");
  if (!(a_max > 0.0 && Finite(a_max))) Fail("a_max", a_max, "> 0");
  if (!(j_max >= 0.0 && Finite(j_max))) Fail("j_max", j_max, ">= 0 (0 = u_max)");
  if (!(rho >= 0.0 && Finite(rho))) Fail("rho", rho, ">= 0");
  if (!(goal_tolerance > 0.0 && Finite(goal_tolerance))) {
    Fail("goal_tolerance", goal_tolerance, "> 0");
  }
  if (!(epsilon >= 1.0 && Finite(epsilon))) Fail("epsilon", epsilon, ">= 1");
  if (heuristic != "cheap" && heuristic != "lqmt" && heuristic != "lqmt_steps") {
    Fail("heuristic", heuristic, "cheap|lqmt|lqmt_steps");
  }
  if (!(robot_radius >= 0.0 && Finite(robot_radius))) Fail("robot_radius", robot_radius, ">= 0");
  if (max_expansions < 1) Fail("max_expansions", max_expansions, ">= 1");
  if (!(max_time_ms > 0.0)) Fail("max_time_ms", max_time_ms, "> 0");
  if (collision_check != "sweep" && collision_check != "samples") {
    Fail("collision_check", collision_check, "sweep|samples");
  }
  if (smoothing != "none" && smoothing != "min_jerk" && smoothing != "min_snap") {
    Fail("smoothing", smoothing, "none|min_jerk|min_snap");
  }
  collision_cost.Validate();
  path_based.Validate();
}

std::unique_ptr<Planner> MakePlanner(const PlannerConfig& config) {
  config.Validate();
  if (config.variant == "path_based") return MakePathBasedPlanner(config);
  return std::make_unique<SearchPlanner>(config);
}

}  // namespace quadloop::planner
