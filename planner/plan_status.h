#pragma once
// The outcome of a planning query, shared by the planners and the grid search they use
// (OMPL's PlannerStatus: failing to plan is a value, never an exception).

namespace quadloop::planner {

enum class PlanStatus { kSuccess, kInvalidStart, kInvalidGoal, kNoPath, kBudgetExhausted };

/// "success", "invalid_start", "invalid_goal", "no_path", "budget_exhausted" (planner.cc).
const char* ToString(PlanStatus status);

}  // namespace quadloop::planner
