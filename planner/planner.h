#pragma once
// Planner interface shared by all planner variants (search, search_collision_cost, path_based).
// A planner returns a PlanResult whose status says whether a plan was found; failing to plan is
// an outcome, never an exception.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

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
  // Planned yaw (PlannerConfig::yaw.mode planned, search variants): the start heading and yaw
  // rate (the reference's at the plan's start, as for start_p/v/a). The plan's trajectory then
  // has a yaw profile from start_yaw (Trajectory::Sample fills yaw, yaw_rate from it) and its
  // constant `yaw` is start_yaw. A start with |start_yaw_rate| > yaw.rate_max, or whose heading
  // violates the field-of-view constraint at its speed, is kInvalidStart. Ignored otherwise.
  double start_yaw = 0.0;       // rad
  double start_yaw_rate = 0.0;  // rad/s
  // The plan ends at rest: the search's goal is a state in the goal box with per-axis
  // |v_i| <= rest speed (and |a_i| <= rest acceleration under jrk; LatticeRestTolerances), then
  // a checked quintic to exact rest (at the goal, else straight braking) is appended. false: the
  // goal is any state in the box (as before). path_based always ends at rest at the goal.
  bool goal_at_rest = false;
  // Stop check (planner/safe_stop.h): every state of the plan at times in [0, stop_check_s] can
  // fly on for latency_s and brake at a_brake within known-free cells (StopInKnownFree).
  // stop_check_s <= 0: off (the default). With it on, known_free must hold one entry per cell
  // of map.inflated (KnownFreeMask), latency_s >= 0 and a_brake > 0 (always-on checks).
  const std::vector<std::uint8_t>* known_free = nullptr;  // per cell, != 0: known free
  double stop_check_s = 0.0;                              // s, plan time checked up to
  double latency_s = 0.0;                                 // s, until a new plan takes over
  double a_brake = 0.0;                                   // m/s^2, braking acceleration
  // The stop starts from the state's acceleration (a reference continuous in acceleration, as
  // under jrk control), or from zero (acc control, whose references jump in acceleration at
  // every primitive anyway: a brake that first had to undo a forward acceleration would need
  // up to a T^2 / 12 + |a| / a_brake * v more room for nothing).
  bool brake_keeps_acceleration = true;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  Trajectory trajectory;         // valid iff success
  double cost = 0.0;             // Jq + rho T (+ rho_c Jc) (+ yaw.weight Jy)
  double collision_cost = 0.0;   // Jc of the returned trajectory (always evaluated)
  double yaw_cost = 0.0;         // Jy = int w^2 dt of the planned yaw (0 without planned yaw)
  double min_clearance_m = 0.0;  // min distance of the trajectory to an obstacle (distance
                                 // field of the raw, un-inflated map), sampled
  std::int64_t expanded = 0;     // nodes expanded by the search (all passes)
  double planning_ms = 0.0;      // wall time of Plan()
  // path_based only (empty for the search planners): the grid A* path it started from (start,
  // the path's cell centres, goal) and the waypoints the polynomial was first fitted through
  // (after the shortcut, before any refinement); `quadloop plan --out-path` writes them.
  std::vector<Eigen::Vector3d> grid_path;
  std::vector<Eigen::Vector3d> waypoints;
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
