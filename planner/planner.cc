#include "planner/planner.h"

#include <cmath>

#include "planner/path_based_planner.h"
#include "planner/search_planner.h"

namespace quadloop::planner {

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kBudgetExhausted:
      return "budget_exhausted";
    case PlanStatus::kOutrunsKnownFree:
      return "outruns_known_free";
    case PlanStatus::kRestTailBlocked:
      return "rest_tail_blocked";
  }
  return "unknown";
}

void CollisionCostConfig::Validate() const { config::CheckParams(*this, "collision_cost."); }

void PathBasedConfig::Validate() const { config::CheckParams(*this, "path_based."); }

double YawConfig::HalfAngleRad() const { return (0.5 * fov_deg - margin_deg) * M_PI / 180.0; }

void PlannerConfig::Validate() const {
  config::CheckParams(*this);
  if (!(yaw.margin_deg < 0.5 * yaw.fov_deg)) {
    config::FailValue("yaw.margin_deg", config::FormatValue(yaw.margin_deg),
                      "< yaw.fov_deg / 2 = " + config::FormatValue(0.5 * yaw.fov_deg));
  }
  if (yaw.mode == YawMode::kPlanned && variant == PlannerVariant::kPathBased) {
    config::FailValue("yaw.mode", "planned",
                      "none with variant path_based (planned yaw needs a search variant)");
  }
}

std::unique_ptr<Planner> MakePlanner(const PlannerConfig& config) {
  config.Validate();
  // `auto` keys are numbers once the scenario is resolved (sim/loop ResolveScenario); a planner
  // never plans with one left open.
  if (config::IsAuto(config.collision_cost.d_thr)) {
    config::FailValue("collision_cost.d_thr", "auto",
                      "a number > 0 here: `auto` is resolved from the scenario's funnel by "
                      "ResolveScenario (sim/loop), which did not run");
  }
  if (config::IsAuto(config.collision_cost.tunnel_radius)) {
    config::FailValue("collision_cost.tunnel_radius", "auto",
                      "a number > 0 here: `auto` is resolved by ResolveScenario (sim/loop), which "
                      "did not run");
  }
  if (config.variant == PlannerVariant::kPathBased) return MakePathBasedPlanner(config);
  return std::make_unique<SearchPlanner>(config);
}

}  // namespace quadloop::planner
