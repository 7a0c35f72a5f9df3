#include "planner/scan_insertion.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadloop::planner {

namespace {

// The start of the voxel traversal shared by RayCells and InsertRay: the segment in grid
// coordinates clipped to the grid box (slab method), its entry and exit cells, and the
// Amanatides-Woo stepping state. Returns false if the segment misses the grid.
struct RayTraversal {
  int nd = 0;
  int c[3] = {0, 0, 0};           // entry cell
  int end[3] = {0, 0, 0};         // exit cell: the end point's cell, or the last cell inside
  int step[3] = {0, 0, 0};        // -1, 0, +1 per axis
  double t_max[3] = {0, 0, 0};    // parameter of the next cell boundary per axis
  double t_delta[3] = {0, 0, 0};  // parameter per cell per axis
  int max_steps = 0;              // |end - c|_1: the steps to the exit cell
};

bool SetupTraversal(const OccupancyGrid& grid, const Eigen::Vector3d& from_W,
                    const Eigen::Vector3d& to_W, RayTraversal* r) {
  const int nd = grid.dim();
  if (nd != 2 && nd != 3) return false;
  if (!from_W.allFinite() || !to_W.allFinite()) return false;
  const Eigen::Vector3i& size = grid.size();
  // Grid coordinates: cell c covers [c, c+1) per axis.
  const Eigen::Vector3d a = (from_W - grid.origin()) / grid.resolution();
  const Eigen::Vector3d b = (to_W - grid.origin()) / grid.resolution();
  const Eigen::Vector3d d = b - a;
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < nd; ++i) {
    const double lo = 0.0, hi = size[i];
    if (d[i] == 0.0) {
      if (a[i] < lo || a[i] >= hi) return false;
      continue;
    }
    double ta = (lo - a[i]) / d[i], tb = (hi - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return false;
  r->nd = nd;
  r->max_steps = 0;
  for (int i = 0; i < 3; ++i) {
    r->c[i] = r->end[i] = r->step[i] = 0;
    r->t_max[i] = r->t_delta[i] = std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < nd; ++i) {
    r->c[i] = std::clamp(static_cast<int>(std::floor(a[i] + t0 * d[i])), 0, size[i] - 1);
    r->end[i] = std::clamp(static_cast<int>(std::floor(a[i] + t1 * d[i])), 0, size[i] - 1);
    if (d[i] > 0) {
      r->step[i] = 1;
      r->t_max[i] = (r->c[i] + 1 - a[i]) / d[i];
      r->t_delta[i] = 1.0 / d[i];
    } else if (d[i] < 0) {
      r->step[i] = -1;
      r->t_max[i] = (r->c[i] - a[i]) / d[i];
      r->t_delta[i] = -1.0 / d[i];
    }
    r->max_steps += std::abs(r->end[i] - r->c[i]);
  }
  return true;
}

}  // namespace

std::vector<Eigen::Vector3i> RayCells(const OccupancyGrid& grid, const Eigen::Vector3d& from_W,
                                      const Eigen::Vector3d& to_W, bool include_touched) {
  std::vector<Eigen::Vector3i> cells;
  RayTraversal r;
  if (!SetupTraversal(grid, from_W, to_W, &r)) return cells;
  const int nd = r.nd;
  Eigen::Vector3i c(r.c[0], r.c[1], r.c[2]);
  const Eigen::Vector3i end(r.end[0], r.end[1], r.end[2]);
  const Eigen::Vector3i step(r.step[0], r.step[1], r.step[2]);
  Eigen::Vector3d t_max(r.t_max[0], r.t_max[1], r.t_max[2]);
  const Eigen::Vector3d t_delta(r.t_delta[0], r.t_delta[1], r.t_delta[2]);
  // The traversal reaches `end` after exactly |end - c|_1 steps in exact arithmetic; the bound
  // also guarantees termination under rounding.
  const int max_steps = r.max_steps;
  cells.reserve(max_steps + 1);
  cells.push_back(c);
  for (int s = 0; s < max_steps && c != end; ++s) {
    int axis = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < nd; ++i) {
      // Only step along axes that still move toward the end cell (guards rounding at corners).
      if (step[i] != 0 && c[i] != end[i] && t_max[i] < best) {
        best = t_max[i];
        axis = i;
      }
    }
    if (axis < 0) break;
    if (include_touched) {
      // Axes crossed at (nearly) the same parameter: the ray passes through an edge or vertex,
      // touching every cell c + (a non-empty proper subset of those axes' steps).
      int tied = 0;
      for (int i = 0; i < nd; ++i) {
        if (step[i] != 0 && std::fabs(t_max[i] - best) <= 1e-9) tied |= 1 << i;
      }
      if (tied != (1 << axis)) {
        for (int sub = (tied - 1) & tied; sub > 0; sub = (sub - 1) & tied) {
          if (sub == (1 << axis)) continue;  // the traversal's own next cell
          Eigen::Vector3i t = c;
          for (int i = 0; i < nd; ++i) {
            if ((sub >> i) & 1) t[i] += step[i];
          }
          if (grid.InBounds(t)) cells.push_back(t);
        }
      }
    }
    c[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    cells.push_back(c);
  }
  return cells;
}

void InsertRay(OccupancyGrid* grid, const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W,
               bool hit) {
  // The traversal of RayCells (same setup, same stepping rule, so the same cells), written
  // on linear indices without building the cell list: this is the closed loop's hot path.
  RayTraversal r;
  if (!SetupTraversal(*grid, from_W, to_W, &r)) return;
  const int nd = r.nd;
  const Eigen::Vector3i& size = grid->size();
  int* c = r.c;
  const int* end = r.end;
  const int* step = r.step;
  double* t_max = r.t_max;
  const double* t_delta = r.t_delta;
  const int max_steps = r.max_steps;
  const long stride[3] = {1, size.x(), static_cast<long>(size.x()) * size.y()};
  long idx = 0;
  for (int i = 0; i < nd; ++i) idx += c[i] * stride[i];
  std::vector<std::int8_t>& data = grid->mutable_data();
  auto free_cell = [&](long i) {
    if (data[i] != kOccupied) data[i] = kFree;
  };
  long last = idx;
  free_cell(idx);
  if (nd == 2) {
    // The same stepping rule in locals (the closed loop's maps are 2-D): axis 0 unless axis 1
    // crosses strictly first, never along an axis that has reached its end cell.
    int left0 = std::abs(end[0] - c[0]), left1 = std::abs(end[1] - c[1]);
    double tm0 = t_max[0], tm1 = t_max[1];
    const double td0 = t_delta[0], td1 = t_delta[1];
    const long s0 = step[0] * stride[0], s1 = step[1] * stride[1];
    std::int8_t* cells = data.data();
    while (left0 > 0 || left1 > 0) {
      if (left0 > 0 && (left1 == 0 || tm0 <= tm1)) {
        tm0 += td0;
        idx += s0;
        --left0;
      } else {
        tm1 += td1;
        idx += s1;
        --left1;
      }
      if (cells[idx] != kOccupied) cells[idx] = kFree;
    }
    last = idx;
    const bool end_inside = grid->InBounds(grid->CellOf(to_W));
    if (hit && end_inside) data[last] = kOccupied;
    return;
  }
  // 3-D: the same rule with the axes that have reached their end cell at t_max = +inf, so that
  // the axis is the first of the smallest t_max (ties to the lower axis, as RayCells' strict `<`
  // over axes in order), and the loop runs exactly |end - c|_1 steps.
  (void)max_steps;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double tm[3];
  int left[3];
  long delta[3];
  for (int i = 0; i < 3; ++i) {
    left[i] = i < nd ? std::abs(end[i] - c[i]) : 0;
    tm[i] = left[i] > 0 ? t_max[i] : kInf;
    delta[i] = step[i] * stride[i];
  }
  std::int8_t* cells = data.data();
  // In registers (an axis-indexed array puts a store and a load on every step's critical path).
  double t0 = tm[0], t1 = tm[1], t2 = tm[2];
  const double dt0 = t_delta[0], dt1 = t_delta[1], dt2 = t_delta[2];
  int l0 = left[0], l1 = left[1], l2 = left[2];
  const long d0 = delta[0], d1 = delta[1], d2 = delta[2];
  for (int n = l0 + l1 + l2; n > 0; --n) {
    if (t0 <= t1 && t0 <= t2) {
      idx += d0;
      t0 = --l0 == 0 ? kInf : t0 + dt0;
    } else if (t1 <= t2) {
      idx += d1;
      t1 = --l1 == 0 ? kInf : t1 + dt1;
    } else {
      idx += d2;
      t2 = --l2 == 0 ? kInf : t2 + dt2;
    }
    if (cells[idx] != kOccupied) cells[idx] = kFree;
  }
  last = idx;
  const bool end_inside = grid->InBounds(grid->CellOf(to_W));
  if (hit && end_inside) data[last] = kOccupied;
}

void InsertScan(OccupancyGrid* grid, const Eigen::Vector3d& from_W,
                const std::vector<ScanRay>& rays) {
  for (const ScanRay& r : rays) InsertRay(grid, from_W, r.end_W, r.hit);
}

}  // namespace quadloop::planner
