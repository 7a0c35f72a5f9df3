#pragma once
// Planner interface shared by all planner variants (search, search_collision_cost, path_based).
// A planner returns a PlanResult whose status says whether a plan was found; failing to plan is
// an outcome, never an exception.
#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "planner/plan_status.h"
#include "planner/planner_config.h"
#include "planner/planning_map.h"
#include "planner/trajectory.h"

namespace quadloop::planner {

/// One planning query, world frame.
struct PlanRequest {
  Eigen::Vector3d start_p{Eigen::Vector3d::Zero()};  // start position, m
  Eigen::Vector3d start_v{Eigen::Vector3d::Zero()};  // start velocity, m/s
  Eigen::Vector3d start_a{Eigen::Vector3d::Zero()};  // start acceleration, m/s^2 (jrk control)
  Eigen::Vector3d goal_p{Eigen::Vector3d::Zero()};   // goal position, m
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  Trajectory trajectory;         // valid iff success
  double cost = 0.0;             // Jq + rho T (+ rho_c Jc)
  double collision_cost = 0.0;   // Jc of the returned trajectory (always evaluated)
  double min_clearance_m = 0.0;  // min distance of the trajectory to an obstacle (distance
                                 // field of the raw, un-inflated map), sampled
  std::int64_t expanded = 0;     // nodes expanded by the search (all passes)
  double planning_ms = 0.0;      // wall time of Plan()
  explicit operator bool() const { return status == PlanStatus::kSuccess; }
};

class Planner {
 public:
  virtual ~Planner() = default;
  /// Plans from request.start_* to the goal box around request.goal_p on `map` (whose dim()
  /// decides 2-D or 3-D planning; in 2-D the z components of the request are ignored).
  virtual PlanResult Plan(const PlanRequest& request, const PlanningMap& map) = 0;
};

/// Variant switch on config.variant: search | search_collision_cost | path_based.
/// Throws std::invalid_argument if the config does not Validate().
std::unique_ptr<Planner> MakePlanner(const PlannerConfig& config);

}  // namespace quadloop::planner
