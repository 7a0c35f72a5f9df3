#pragma once
// GoalBoxReachable: a necessary condition for a lattice plan, checked on cells before searching.
//
// With collision_check sweep (the default) every primitive the lattice search accepts has every
// cell of each piece's swept box kFree, and consecutive boxes share the cell of the sample point
// between them, so the cells a plan tests, from the start's cell to the last primitive's end cell
// in the goal box, form a chain of free cells, each within one index per axis of the next. So a
// plan exists only if such a chain (26-neighbours; 8 on 2-D grids) joins the start to a cell that
// meets the goal box. (SearchPlanner does not use it with collision_check samples, whose sample
// points are about one cell apart but not provably within one index.) Where none does (a goal
// sealed off by walls the lidar has seen, the 2-D windows world), the search would only prove it by
// exhausting its expansion budget (under jerk control 500000 nodes, about 2 s): this answers in one
// flood fill. The seed cells and the goal cells are taken one cell wider than the start's cell and
// the box, so that no rounding of cell boundaries (CellOf against the sweep's CellFloor) can make
// the condition stricter than the search: a false answer is always a plan the search cannot find.
#include <Eigen/Core>

#include "planner/occupancy_grid.h"

namespace quadloop::planner {

/// True iff a chain of kFree cells of `grid`, each within one index per axis of the next, joins
/// a cell within one index per axis of from_W's cell to a cell within one index per axis of a
/// cell that meets the L-inf box of half side tol around goal_W (first grid.dim() axes). Best-first
/// toward the box; per-thread buffers, no allocation after the first call on a grid of that size.
bool GoalBoxReachable(const OccupancyGrid& grid, const Eigen::Vector3d& from_W,
                      const Eigen::Vector3d& goal_W, double tol);

}  // namespace quadloop::planner
