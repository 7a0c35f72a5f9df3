// Ray casting into occupancy grids: exact voxel traversal (Amanatides & Woo 1987) and the
// insertion of range scans.
//
// Insertion policy (a single-state map, no log-odds): cells a ray passes through become kFree
// (overwriting kUnknown and kFree), the end cell of a hit becomes kOccupied, and an kOccupied cell
// is never cleared by a passing ray. Why: at grid resolution a ray grazing a wall corner passes
// through cells that also hold the wall, so clearing would erase thin walls; the worlds are
// static, so there is nothing to clear. A consequence, tested: the result does not depend on the
// order of the rays (with FreeRays::kEveryBeam). A no-hit ray (max range) also frees its end cell.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "planner/occupancy_grid.h"

namespace quadloop::planner {

// In-bounds cells pierced by the segment from_W -> to_W, in order from from_W (both end cells
// included when in bounds; parts outside the grid are clipped away). 2-D grids use x, y only.
// Consecutive cells share a face (one axis changes by one), so no cell is skipped.
// include_touched: where the segment passes exactly (within 1e-9 of the segment parameter)
// through a cell edge or vertex, the other cells sharing that edge or vertex are inserted too
// (conservative, for collision checks; the sequence is then no longer face-connected).
std::vector<Eigen::Vector3i> RayCells(const OccupancyGrid& grid, const Eigen::Vector3d& from_W,
                                      const Eigen::Vector3d& to_W, bool include_touched = false);

// Marks the cells along the ray free and, if `hit` and to_W is inside the grid, its end cell
// occupied (policy above). Out-of-grid parts are ignored.
void InsertRay(OccupancyGrid* grid, const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W,
               bool hit);

// One return of a range scan.
struct ScanRay {
  Eigen::Vector3d end_W{Eigen::Vector3d::Zero()};  // ray end (hit point or max-range point), m
  bool hit = false;                                // true: an obstacle at end_W
};

// Which rays of a scan free the cells they pass. Hits are marked either way.
enum class FreeRays {
  // Every ray (InsertRay per ray): the result does not depend on the order of the rays.
  kEveryBeam,
  // Of the rays whose last cell in the grid (the end cell, or where the ray leaves the grid) is
  // the same, only the first in the scan's order (OctoMap's `discretize`, Hornung et al. 2013,
  // with a beam of the scan in place of the cell centre). The free cells are a subset of
  // kEveryBeam's: no cell is freed that no ray crossed. Neighbouring beams that end in one cell
  // cross nearly the same cells: in the corridor flight the 1081 planar beams have about 330
  // distinct last cells (38 % of the steps) and free 0.5 % fewer cells per scan; the 28 800 beams
  // of a VLP-16 scan about 8 200 (34 % of the steps), 1.4 % fewer. The cells missed lie between
  // the beams kept, far out, and stay unknown until a later scan crosses them: the closed loop
  // inserts the skipped rays of its latest scan before each re-plan (map.free_rays). The result
  // depends on the rays' order (deterministic: the sensor's beam order).
  kOnePerEndCell,
};

// The rays of a scan taken from sensor position from_W inserted by the policy above, the rays
// that free cells chosen by free_rays; kEveryBeam gives the same cells as InsertRay per ray. If
// `skipped` is not null it receives the rays that freed no cells (kOnePerEndCell; their hits are
// marked; it is cleared first, so it must not be `rays`): inserting them later with kEveryBeam
// completes the scan to kEveryBeam's cells. The
// sensor's grid coordinates are computed once per scan. On 2-D grids (the closed loop's) with
// SSE2 (every x86-64), four rays are stepped side by side without branches, about 1.4x faster
// than one ray at a time; 3-D grids take one ray at a time (there lanes measured slower).
void InsertScan(OccupancyGrid* grid, const Eigen::Vector3d& from_W,
                const std::vector<ScanRay>& rays, FreeRays free_rays = FreeRays::kEveryBeam,
                std::vector<ScanRay>* skipped = nullptr);

// One scan: where it was taken from and its rays.
struct SensorScan {
  Eigen::Vector3d from_W{Eigen::Vector3d::Zero()};
  std::vector<ScanRay> rays;
  // Optional, for InsertScanBatch: per ray the index of its end cell in the grid, -1 if the end
  // lies outside it, as MarkHits finds them (valid while the grid's window stays where it was);
  // ignored unless one per ray.
  std::vector<long> end_cells;
};

// Inserts scans[0, n) (oldest first) as one batch, by the policy above: every scan's hits are
// marked; every ray of the newest scan frees cells (and claims its last cell); of the older
// scans, newest first and in each in beam order, a ray frees cells only if no ray traced before
// it in the batch has the same last cell (kOnePerEndCell across scans). The free cells are a
// superset of the newest scan's kEveryBeam cells and a subset of every scan's kEveryBeam cells
// (for scans taken in this window). Returns the number of rays traced.
long InsertScanBatch(OccupancyGrid* grid, const std::vector<SensorScan>& scans, std::size_t n);

// Only the hits of a scan: each hit ray's end cell, if inside the grid, becomes kOccupied (the
// cells InsertScan marks occupied). Inserting the scan later adds free cells only. If end_cells is
// not null it receives every ray's end cell index (-1: outside), for SensorScan::end_cells.
void MarkHits(OccupancyGrid* grid, const Eigen::Vector3d& from_W, const std::vector<ScanRay>& rays,
              std::vector<long>* end_cells = nullptr);

// InsertScan's path without SSE2 (each ray on its own), on any machine: for tests.
void InsertScanOneRayAtATime(OccupancyGrid* grid, const Eigen::Vector3d& from_W,
                             const std::vector<ScanRay>& rays,
                             FreeRays free_rays = FreeRays::kEveryBeam,
                             std::vector<ScanRay>* skipped = nullptr);

}  // namespace quadloop::planner
