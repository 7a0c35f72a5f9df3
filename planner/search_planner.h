#pragma once
// The search-based planner (variants `search` and `search_collision_cost`) and its tunnel tools.
//
// search: A* over the primitive lattice (planner/lattice_search.h) on the inflated map, cost
//   Jq + rho T; optional smoothing (config.smoothing) through the primitive end points with the
//   primitive times, kept only if it passes CheckTrajectory on the same map and limits.
// search_collision_cost (planning with motion uncertainty): (1) the nominal plan as above,
//   (2) a tunnel mask = cells within tunnel_radius of the nominal trajectory (Minkowski sum with
//   a ball/disk) that are free on the inflated map, (3) a re-plan restricted to the tunnel with
//   the cost Jq + rho T + rho_c Jc, Jc = int U(d(p)) |v| dt, U = CollisionPotential of the
//   inflated-map distance d, + rho_v Jv if rho_v > 0 (Eq. 5.7, Jv = int max(0, grad U . v) |v|
//   dt, CollisionCostConfig). If the re-plan fails (budget) the nominal plan is returned.
// PlanResult.collision_cost is always Jc of the returned trajectory (global potential, same
// sampling as the search), min_clearance_m the sampled raw-map clearance.
// PlanRequest::goal_at_rest: both searches (and the tunnel re-plan) end at a lattice state at
//   rest in the goal box; a quintic to exact rest is appended, MakeSettleTrajectory to the goal
//   (2-D: at the start height; also over 1.5 and 2 times its duration) or else
//   MakeBrakingTrajectory, the first one that passes
//   CheckTrajectory on the same map and limits (and the stop check, if on); neither:
//   kRestTailBlocked. PlanResult.cost then includes the tail's Jq + rho T.
// PlanRequest::stop_check_s > 0: the searches apply the stop check (planner/lattice_search.h);
//   smoothing is kept only if it passes it too, and the returned trajectory is post-checked
//   with TrajectoryStopsInKnownFree over [0, stop_check_s]. A search that fails with successors
//   rejected by the check, or a failed post-check, gives kOutrunsKnownFree. The start itself is
//   not rejected for being too fast (the loop then uses PlanStop, planner/safe_stop.h).
// config.yaw.mode planned (limited field of view, planner/lattice_search.h): the nominal search,
//   the tunnel re-plan and the rest search are 4-D (yaw from PlanRequest::start_yaw /
//   start_yaw_rate); the trajectory gets the yaw profile of the primitives (one quadratic per
//   primitive); smoothing is not applied (the heading check holds for the primitives only); the
//   rest tail holds the last heading and is kept only if its horizontal velocity stays in view
//   (HeadingErrorExcess, sampled every 1 ms, <= 0), else the next tail is tried. With goal at
//   rest the search's goal also has |r| <= yaw.acc_max / yaw.samples * dt / 2. PlanStop
//   (planner/safe_stop.h) does not plan yaw: its trajectory holds the heading the loop gives it.
#include <chrono>
#include <cstdint>
#include <vector>

#include "planner/lattice_search.h"
#include "planner/planner.h"

namespace quadloop::planner {

class SearchPlanner : public Planner {
 public:
  /// config.variant must be search or search_collision_cost. Throws std::invalid_argument if
  /// config does not Validate().
  explicit SearchPlanner(const PlannerConfig& config);
  PlanResult Plan(const PlanRequest& request, const PlanningMap& map) override;
  const PlannerConfig& config() const { return config_; }

 private:
  // search_collision_cost: re-plans inside the tunnel around *primitives with the collision
  // cost and the budget left; on success replaces *primitives and out->cost. Adds the
  // expansions to out->expanded.
  void RefineInTunnel(const PrimitiveState& start, const Eigen::Vector3d& goal,
                      const PlanningMap& map, const LatticeSearchOptions& nominal,
                      std::chrono::steady_clock::time_point t_begin,
                      std::vector<Primitive>* primitives, PlanResult* out);
  // goal_at_rest: appends the checked quintic to exact rest to out->trajectory and its cost to
  // out->cost; false (nothing appended) if no tail passes.
  bool AppendRestTail(const PlanRequest& request, const PlanningMap& map,
                      const Eigen::Vector3d& goal, PlanResult* out) const;

  PlannerConfig config_;
  LatticeSearch search_;  // reused workspace
};

/// The lattice search's options from the config and the map (no tunnel, no collision cost,
/// goal anywhere in the box, no stop check): the nominal search of the search variants, and
/// the base of PlanStop's.
LatticeSearchOptions LatticeOptionsFromConfig(const PlannerConfig& config, const PlanningMap& map);

/// The trajectory of a primitive sequence (one segment per primitive); a single zero-length
/// segment at `start` if `primitives` is empty. Primitives with has_yaw also give the yaw
/// profile (one yaw segment per primitive); without, there is none (yaw stays the constant).
Trajectory TrajectoryFromPrimitives(const std::vector<Primitive>& primitives,
                                    const Eigen::Vector3d& start);

/// The search options of planned yaw from config.yaw (mode planned) on top of `opt` (whose dt,
/// a_max and the map's samples per primitive set the heading check's pieces); `opt` unchanged
/// with mode none.
void AddYawOptions(const PlannerConfig& config, int n_samples, LatticeSearchOptions* opt);

/// The largest excess HeadingError - half_angle over the samples t0, t0 + step, ..., <= t1 of
/// `traj` whose horizontal speed exceeds speed_threshold (<= 0: the samples keep the heading;
/// -half_angle if no sample is fast), rad.
double HeadingErrorExcess(const Trajectory& traj, const HeadingConstraint& hc, double t0, double t1,
                          double step);

/// Per cell of map.inflated: U(d) with d = inflated-map distance (0 where U = 0).
std::vector<float> CollisionPotentialGrid(const PlanningMap& map, const CollisionCostConfig& cc);

/// Per cell of map.inflated: grad U (x, y, z; 3 floats per cell, 1/m) of `potential`
/// (CollisionPotentialGrid) by central differences, one-sided at the grid's faces; the axes
/// beyond map.dim() are 0. The velocity term of Eq. 5.7 reads it (CollisionCostConfig::rho_v).
std::vector<float> CollisionPotentialGradientGrid(const PlanningMap& map,
                                                  const std::vector<float>& potential);

/// Per cell of map.inflated: 1 iff the cell is free and its centre lies within `radius` m of a
/// cell the trajectory passes through (sampled at <= half a cell). radius >= the map diagonal
/// marks every free cell.
std::vector<std::uint8_t> TunnelMask(const PlanningMap& map, const Trajectory& trajectory,
                                     double radius);

/// Jc = int U(d(p(t))) |v(t)| dt along a trajectory, U from `cc`, d = InflatedDistance (by
/// InflatedDistanceBelow(p, d_thr): the map needs no inflated field),
/// right Riemann sum with `samples_per_segment` samples per segment (0: one per half cell).
double TrajectoryCollisionCost(const Trajectory& trajectory, const PlanningMap& map,
                               const CollisionCostConfig& cc, int samples_per_segment);

}  // namespace quadloop::planner
