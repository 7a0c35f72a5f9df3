#pragma once
// The outcome of a planning query, shared by the planners and the grid search they use
// (OMPL's PlannerStatus: failing to plan is a value, never an exception).

namespace quadloop::planner {

enum class PlanStatus {
  kSuccess,
  kInvalidStart,
  kInvalidGoal,
  kNoPath,
  kBudgetExhausted,
  kOutrunsKnownFree,  // no plan whose states up to PlanRequest::stop_check_s can stop in
                      // known-free space (planner/safe_stop.h)
  kRestTailBlocked,   // goal_at_rest: neither quintic to exact rest from the plan's end is
                      // collision-free and within the limits
};

/// "success", "invalid_start", "invalid_goal", "no_path", "budget_exhausted",
/// "outruns_known_free", "rest_tail_blocked" (planner.cc).
const char* ToString(PlanStatus status);

}  // namespace quadloop::planner
