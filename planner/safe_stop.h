#pragma once
// Stopping inside known-free space (issue 13): can the vehicle, from a state, fly on for a
// latency and then brake to rest without leaving the cells it has seen free? And, when it can
// not brake straight, where can it stop?
//
// The straight stop from a state s (p, v, a): during the latency the vehicle keeps flying at
// s.v (the plan that takes over has not started yet), then brakes with MakeBrakingTrajectory
// (planner/trajectory.h), whose end point is p + 0.5 v T + a T^2/12,
// T = BrakingDuration(s, a_brake). Stop displacement: v latency + 0.5 v T + a T^2/12.
// For a = 0 the braking quintic moves monotonically along v (p(t) = p + v (t - t^3/T^2 +
// t^4/2T^3), a non-decreasing factor), so the straight segment p -> p + stop displacement is
// exactly the path flown. For a != 0 (a state inside a primitive) the quintic bulges off that
// segment by O(|a| T^2); the check stays on the segment, as specified, and a caller that needs
// the exact curve checks MakeBrakingTrajectory itself.
//
// Known-free cells: per cell of the planning map's grid, 1 = observed free (raw cell not
// kUnknown) and free in the inflated map (KnownFreeMask). Unknown cells count as free for the
// planning map (unknown_is_occupied = false) but never as known free.
//
// Cell tests are exact, not sampled: a segment (or ray) is walked cell by cell (Amanatides-Woo),
// every cell whose interior it crosses is tested, plus the cells of its end points as
// OccupancyGrid::CellOf rounds them; where it passes exactly through a cell corner, the cells
// on both sides are tested (conservative). 2-D grids ignore z.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "planner/lattice_search.h"
#include "planner/occupancy_grid.h"
#include "planner/planner.h"
#include "planner/planning_map.h"
#include "planner/trajectory.h"

namespace quadloop::planner {

/// Time step bound of the stop check along a trajectory (TrajectoryStopsInKnownFree and the
/// lattice search's check of its first primitives), s.
constexpr double kStopCheckMaxStep_s = 0.05;

/// Per cell of map.inflated: 1 iff the raw cell is not kUnknown and the inflated cell is kFree.
std::vector<std::uint8_t> KnownFreeMask(const PlanningMap& map);
/// Same, into *mask (resized; its capacity is reused: no allocation in the loop's re-plans).
void KnownFreeMask(const PlanningMap& map, std::vector<std::uint8_t>* mask);

/// Displacement of MakeBrakingTrajectory(s, a_brake) (a_brake > 0, m/s^2): 0.5 v T + a T^2/12,
/// T = BrakingDuration(s, a_brake), m.
Eigen::Vector3d BrakingDisplacement(const TrajectorySample& s, double a_brake);
/// s.v latency_s (latency_s >= 0, s) + BrakingDisplacement(s, a_brake), m.
Eigen::Vector3d StopDisplacement(const TrajectorySample& s, double latency_s, double a_brake);

/// True iff the segment from s.p to s.p + StopDisplacement(s, latency_s, a_brake) lies entirely
/// on cells of `grid`'s lattice with known_free[index] != 0 (a point outside the grid is not
/// known free). known_free has one entry per cell of grid (checked).
bool StopInKnownFree(const TrajectorySample& s, double latency_s, double a_brake,
                     const OccupancyGrid& grid, const std::vector<std::uint8_t>& known_free);

/// How far from p along `direction` (any non-zero length; 2-D: its x, y) the known-free cells
/// reach: the distance r at which the ray first enters a cell that is not known free (or leaves
/// the grid), at most max_range (m, >= 0); 0 if p's own cell is not known free.
double KnownFreeRange(const Eigen::Vector3d& p, const Eigen::Vector3d& direction,
                      const OccupancyGrid& grid, const std::vector<std::uint8_t>& known_free,
                      double max_range);

/// StopInKnownFree at samples of traj over [t_from, t_to] (clamped to [0, duration]): t_from,
/// t_to, every segment start in between (Trajectory::Sample's state there: the next segment's),
/// and steps of at most kStopCheckMaxStep_s and half a cell at the sampled speed. True if all
/// pass (or the interval is empty); otherwise false with the first failing time in
/// *first_fail_t (if non-null; -1 when all pass).
/// keep_acceleration false: each sample brakes from zero acceleration (see
/// PlanRequest::brake_keeps_acceleration).
bool TrajectoryStopsInKnownFree(const Trajectory& traj, double t_from, double t_to,
                                double latency_s, double a_brake, const OccupancyGrid& grid,
                                const std::vector<std::uint8_t>& known_free, double* first_fail_t,
                                bool keep_acceleration = true);

/// Programmer-error checks of a request's stop-check fields (always-on): with stop_check_s > 0,
/// known_free is set with one entry per cell of map.inflated, latency_s >= 0, a_brake > 0.
void CheckStopRequest(const PlanRequest& request, const PlanningMap& map);

/// The stop search: a lattice search (the config's lattice: control, u_max, samples, dt, v_max,
/// a_max, rho) from the request's start state to ANY state at rest (per-axis |v_i| <=
/// rest_speed, |a_i| <= rest_acc under jrk: LatticeRestTolerances), on known-free cells only
/// (the tunnel mechanism), cost Jq + rho T, admissible heuristic rho dt * whole steps needed to
/// slow down at a_max; budget config.stop_max_expansions nodes (config.max_time_ms applies as
/// well). The plan then ends in a quintic to exact rest (MakeBrakingTrajectory, else
/// MakeSettleTrajectory back to the rest state's position) that passes CheckTrajectory and stays
/// on known-free cells. Statuses: kInvalidStart (start not known free, outside the limits),
/// kNoPath / kBudgetExhausted (search), kRestTailBlocked (no tail), kSuccess. goal_p,
/// goal_at_rest and the stop-check fields of the request are not used. PlanResult::cost
/// includes the tail.
class StopPlanner {
 public:
  /// Throws std::invalid_argument if config does not Validate().
  explicit StopPlanner(const PlannerConfig& config);
  PlanResult Plan(const PlanRequest& from, const PlanningMap& map,
                  const std::vector<std::uint8_t>& known_free);

 private:
  PlannerConfig config_;
  LatticeSearch search_;  // reused workspace
};

/// StopPlanner(config).Plan(from, map, known_free) (a fresh workspace per call).
PlanResult PlanStop(const PlannerConfig& config, const PlanRequest& from, const PlanningMap& map,
                    const std::vector<std::uint8_t>& known_free);

}  // namespace quadloop::planner
