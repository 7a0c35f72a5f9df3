// Inflation, exact Euclidean distance transform and the collision potential.
#pragma once

#include <vector>

#include "planner/occupancy_grid.h"

namespace quadloop::planner {

// Which cell values count as obstacles.
inline bool IsObstacleValue(std::int8_t v, bool unknown_is_occupied) {
  return v == kOccupied || (unknown_is_occupied && v == kUnknown) || v > 0;
}

// Exact squared Euclidean distance transform in cells^2 (Felzenszwalb & Huttenlocher, separable,
// O(n) per axis): out[i] = min over obstacle cells o of |c_i - o|^2 (cell-index distance);
// +infinity if the grid holds no obstacle. 2-D grids use x and y only.
std::vector<double> SquaredDistanceTransformCells(const OccupancyGrid& grid,
                                                  bool unknown_is_occupied);
// The cells a transform computed: outside [lo, hi] (inclusive, per axis) every cell is an
// obstacle (0). Empty (lo > hi on x) if every cell is an obstacle.
struct TransformBox {
  int lo[3] = {0, 0, 0};
  int hi[3] = {-1, -1, -1};
  bool empty() const { return hi[0] < lo[0]; }
};

// Same, into *out (resized; its capacity is reused, which avoids page faults on rebuilds). The
// transform runs on the bounding box of the non-obstacle cells grown by one cell (exact: see
// the .cc), returned in *box if not null.
// cap_cells > 0: out[i] = min(d^2, cap_cells^2) instead, the exact transform capped (equal
// integers). Up to 24 cells it is computed as a min-plus filter over |k| < cap_cells along y
// and x (3-D: after the exact z pass; 2-D: after the exact x pass), vectorised, O(cap) per cell
// per axis: on the corridor flight's 3-D window about 8 ms per re-plan at 10 cells against the
// envelope's 17 ms (the loop's distance-field stage). A cell's value below the cap is reached
// through an obstacle within cap_cells per axis, and every other term is >= cap^2; larger caps
// are applied to the exact values. 2-D grids gain nothing (their envelope is cheap). 0: exact.
void SquaredDistanceTransformCells(const OccupancyGrid& grid, bool unknown_is_occupied,
                                   std::vector<double>* out, TransformBox* box = nullptr,
                                   int cap_cells = 0);

// Distance in metres from each cell centre to the nearest obstacle cell centre (0 on obstacles,
// +infinity if there is none), indexed like grid.data().
std::vector<double> EuclideanDistanceField(const OccupancyGrid& grid, bool unknown_is_occupied);

// Binary grid (kFree / kOccupied): a cell is occupied iff some obstacle cell centre lies within
// radius_m of its centre (ball inflation; radius 0 copies the obstacles). Unknown cells become
// obstacles or free per unknown_is_occupied. Same geometry as `grid`.
OccupancyGrid InflateGrid(const OccupancyGrid& grid, double radius_m, bool unknown_is_occupied);

// Collision potential U(d) = f_max (1 - d/d_thr)^k for 0 <= d < d_thr, f_max for d < 0, else 0.
double CollisionPotential(double d, double f_max, double d_thr, double k);

}  // namespace quadloop::planner
