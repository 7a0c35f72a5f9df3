// Path-based baseline ("the traditional method"): grid A* on the inflated map -> line-of-sight
// shortcut -> time allocation (path_based.time_allocation: a speed profile along the whole path
// with corner limits from the turn angles, PathSpeedProfile, by default; or rest-to-rest
// trapezoids per segment) -> minimum-snap (or -jerk) polynomial from the current, possibly
// moving state to rest at the goal -> collision and limit check; a colliding segment is split at
// its midpoint, and a limit violation stretches times (profile: first only the segments over a
// limit, up to 5 times; then all), at most 10 times, before giving up with kNoPath. With the
// profile a plan that fails the stop check is fitted again with the profile's speed cap
// lowered by 0.75, up to 4 times.
#pragma once

#include <memory>

#include "planner/planner.h"

namespace quadloop::planner {

// Reads from PlannerConfig: v_max, a_max (per-axis limits, checked on the sampled polynomial;
// the time allocation uses them as Euclidean, which is stricter), rho and control (cost
// Jq + rho T with Jq = int |acc|^2 dt for "acc", int |jerk|^2 dt for "jrk"), max_expansions
// (grid A* budget -> kBudgetExhausted), max_time_ms (checked between stages ->
// kBudgetExhausted), collision_cost.{f_max, d_thr, k} (PlanResult::collision_cost, same
// evaluation as the search planner) and path_based.{connectivity, shortcut, order,
// max_refinements} (rounds of splitting every colliding segment). Limit violations stretch all
// segment times (at most 10 times). The start velocity and acceleration are matched (2-D: x, y;
// the plan keeps the start height); the goal is reached exactly, at rest. goal_tolerance,
// epsilon, heuristic, u_max, samples, dt, j_max, smoothing are not used. The map must have been
// built with config.robot_radius (not checked). PlanResult::expanded counts grid cells expanded.
// PlanRequest::goal_at_rest needs nothing more (the plan always ends at rest at the goal); with
// PlanRequest::stop_check_s > 0 the plan is post-checked with TrajectoryStopsInKnownFree over
// [0, stop_check_s] (planner/safe_stop.h) -> kOutrunsKnownFree if it fails.
// Throws std::invalid_argument if the config does not Validate().
std::unique_ptr<Planner> MakePathBasedPlanner(const PlannerConfig& config);

}  // namespace quadloop::planner
