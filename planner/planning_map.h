// The map a planner plans on: raw grid, grid inflated by the robot radius, distance fields.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "planner/occupancy_grid.h"

namespace quadloop::planner {

// Built once per planning call (or per map update) by BuildPlanningMap; read-only afterwards.
// Distances are from cell centres to obstacle cell centres (exact EDT), looked up at the cell
// holding the query point (nearest-cell, no interpolation), in m; +infinity if no obstacle.
struct PlanningMap {
  OccupancyGrid raw;       // as given (kUnknown kept)
  OccupancyGrid inflated;  // kFree / kOccupied after the unknown policy and ball inflation
  std::vector<double> raw_distance_m;  // per cell: distance to nearest raw obstacle, m
  // Per cell: distance to the nearest inflated obstacle, m. Empty unless built with
  // PlanningMapFields::inflated_distance (only the collision cost reads it).
  std::vector<double> inflated_distance_m;
  double robot_radius_m = 0.0;       // inflation radius used, m
  bool unknown_is_occupied = false;  // unknown policy used
  // raw_distance_m holds min(distance, this), m (+infinity: exact); see PlanningMapFields.
  double distance_cap_m = std::numeric_limits<double>::infinity();
  // Same for inflated_distance_m.
  double inflated_distance_cap_m = std::numeric_limits<double>::infinity();

  // Inflated map at p; out of bounds is not free.
  bool IsFree(const Eigen::Vector3d& p_W) const;
  bool IsFreeCell(const Eigen::Vector3i& c) const { return inflated.At(c) == kFree; }
  // Distance of p's cell centre to the nearest raw obstacle cell centre, m, at most
  // distance_cap_m; out of bounds -> 0.
  double Clearance(const Eigen::Vector3d& p_W) const;
  // Same on the inflated map (surface clearance of the robot, the d of the collision
  // potential), m; 0 inside inflated obstacles and out of bounds.
  double InflatedDistance(const Eigen::Vector3d& p_W) const;
  // InflatedDistance(p) where it is below limit_m, else +infinity: from the field if it was
  // built, else by a search of the inflated cells within limit_m of p's cell (the same cell-centre
  // distances, so the same values). For the collision cost along one trajectory, whose U is zero
  // from d_thr on: no whole-window EDT needed.
  double InflatedDistanceBelow(const Eigen::Vector3d& p_W, double limit_m) const;
  // Raw clearance trilinearly (2-D: bilinearly) interpolated between cell centres, m; smoother
  // than Clearance for gradients. Out of bounds -> 0.
  double InterpolatedClearance(const Eigen::Vector3d& p_W) const;
  // The farthest an inflated obstacle cell centre lies from its raw obstacle, m: every cell
  // centre is at least raw distance - this from the nearest inflated obstacle cell centre
  // (triangle inequality), a lower bound for the search's clearance shortcut.
  double InflationReach() const;
  bool has_inflated_distance() const { return !inflated_distance_m.empty(); }
  int dim() const { return raw.dim(); }
  double resolution() const { return raw.resolution(); }
};

// Which fields BuildPlanningMap computes beyond the raw field and the inflated grid.
struct PlanningMapFields {
  // The inflated map's own distance field (a second EDT of the whole window): the collision
  // cost's d. The plain search and the path-based planner do without it.
  bool inflated_distance = true;
  // The raw field holds min(d, cap) (m, > 0; +infinity: exact), computed in less time
  // (SquaredDistanceTransformCells' cap: a whole number of cells, ceil(cap / resolution), raised
  // to the inflation radius + one cell, so the inflated grid is the exact one's). Its readers need
  // no more: the inflation; the escape check (Clearance < hull radius, below the robot radius);
  // the lattice search's clearance shortcut and InflatedDistanceBelow's lower bound, which only
  // skip exact checks (a capped bound is still a lower bound: fewer skips, the same results).
  // What changes: Clearance, and the sampled min_clearance_m of a checked trajectory, are capped.
  double distance_cap_m = std::numeric_limits<double>::infinity();
  // The inflated field holds min(d, cap) the same way (whole cells, ceil): with cap > the
  // collision cost's d_thr, its potential, gradient and InflatedDistanceBelow(p, d_thr) are the
  // exact field's.
  double inflated_distance_cap_m = std::numeric_limits<double>::infinity();
};

// Throws std::invalid_argument if raw is empty (dim 0) or robot_radius_m is negative/not finite.
PlanningMap BuildPlanningMap(const OccupancyGrid& raw, double robot_radius_m,
                             bool unknown_is_occupied, PlanningMapFields fields = {});
// Same, into *map, reusing its buffers (a rebuild of a same-sized map allocates nothing new:
// use it in loops, first-touch page faults dominate a fresh build).
void BuildPlanningMap(const OccupancyGrid& raw, double robot_radius_m, bool unknown_is_occupied,
                      PlanningMap* map, PlanningMapFields fields = {});

// The known-space map of an optimistic one (built with unknown cells free): its obstacles are
// the optimistic map's inflated obstacles and every unknown cell itself (not inflated: a plan on
// it crosses only cells the sensor has seen free, and keeps the robot radius from seen
// obstacles only, as the optimistic map does). raw_distance_m is the distance to the nearest
// occupied or unknown cell, so that the search's shortcut bound (raw distance less
// InflationReach) still holds; the inflated field is computed on the combined obstacles if
// `fields` asks. Throws std::invalid_argument if `optimistic` counts unknown cells occupied.
void BuildKnownSpaceMap(const PlanningMap& optimistic, PlanningMap* map,
                        PlanningMapFields fields = {});

}  // namespace quadloop::planner
