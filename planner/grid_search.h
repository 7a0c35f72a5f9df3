// Geometric shortest paths on the inflated occupancy grid (A*), and line-of-sight shortcutting.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "planner/plan_status.h"
#include "planner/planning_map.h"

namespace quadloop::planner {

struct GridPath {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Eigen::Vector3i> cells;     // start cell .. goal cell (empty unless success)
  std::vector<Eigen::Vector3d> points_W;  // their centres, m (z = origin.z on a 2-D map)
  double length_m = 0.0;                  // path length through the cell centres, m
  std::int64_t expanded = 0;              // nodes taken off the open list
  explicit operator bool() const { return status == PlanStatus::kSuccess; }
};

struct GridSearchOptions {
  int connectivity = 8;              // 4|8 (2-D) or 6|26 (3-D); on a 2-D map 6 -> 4 and
                                     // 26 -> 8, on a 3-D map 4 -> 6 and 8 -> 26
  std::int64_t max_expansions = -1;  // budget, nodes; < 0: unlimited
  // A step into a cell that is kUnknown on map.raw costs this many times its length (>= 1; the
  // heuristic stays admissible and consistent): paths through seen space are preferred. 1: off.
  double unknown_step_factor = 1.0;
};

// A* over the free cells of map.inflated; a diagonal move is allowed only if every cell of the
// box it spans is free (no corner cutting, so each step's straight segment is collision-free
// in the SegmentIsFree sense), step cost = Euclidean distance between cell centres,
// heuristic = the exact obstacle-free distance of the neighbourhood (octile in 2-D, its 3-D
// generalisation with 26 neighbours, Manhattan with 4/6), which is consistent, so the returned
// path is a shortest one (with unknown_step_factor > 1: a cheapest one, its length_m still the
// geometric length). Start/goal are the cells holding start_W/goal_W; a start or goal
// outside the map or on an inflated obstacle gives kInvalidStart / kInvalidGoal.
GridPath GridAStar(const PlanningMap& map, const Eigen::Vector3d& start_W,
                   const Eigen::Vector3d& goal_W, const GridSearchOptions& options = {});
GridPath GridAStarCells(const PlanningMap& map, const Eigen::Vector3i& start,
                        const Eigen::Vector3i& goal, const GridSearchOptions& options = {});

// Normalised connectivity for a map of dimension dim (see GridSearchOptions); throws
// std::invalid_argument for a value other than 4, 6, 8, 26.
int EffectiveConnectivity(int connectivity, int dim);

// True iff both ends are in bounds and every cell the segment passes through (exact voxel
// traversal, see RayCells, including cells only touched at an edge or vertex) is free on the
// inflated map.
bool SegmentIsFree(const PlanningMap& map, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W);

// String pulling: keeps the first and last points and, from each kept point, skips ahead to the
// last point that it still sees (SegmentIsFree); a waypoint is removed only if the straight
// segment replacing it is collision-free. Output is a subsequence of the input.
std::vector<Eigen::Vector3d> ShortcutPath(const PlanningMap& map,
                                          const std::vector<Eigen::Vector3d>& path_W);

}  // namespace quadloop::planner
