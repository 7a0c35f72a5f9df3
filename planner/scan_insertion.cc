#include "planner/scan_insertion.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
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

namespace {

// One ray of a 2-D scan, set up for InsertRay's 2-D loop: the first cell, per axis the
// parameter of the next boundary (+inf once the axis has reached its end cell), the parameter
// per cell, the index step and the steps left.
struct Ray2D {
  long idx = 0;
  double t0 = 0.0, t1 = 0.0, dt0 = 0.0, dt1 = 0.0;
  long s0 = 0, s1 = 0;
  int l0 = 0, l1 = 0;
};

// Marks a cell free unless it is occupied, without a branch.
inline void FreeCell(std::int8_t* p) { *p = *p == kOccupied ? kOccupied : kFree; }

// InsertRay's 2-D loop for one set-up ray.
inline void TraceRay2D(std::int8_t* cells, const Ray2D& r) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  long idx = r.idx;
  double t0 = r.t0, t1 = r.t1;
  int l0 = r.l0, l1 = r.l1;
  for (int n = l0 + l1; n > 0; --n) {
    if (t0 <= t1) {
      idx += r.s0;
      t0 = --l0 == 0 ? kInf : t0 + r.dt0;
    } else {
      idx += r.s1;
      t1 = --l1 == 0 ? kInf : t1 + r.dt1;
    }
    FreeCell(cells + idx);
  }
}

#if defined(__SSE2__)
// Two rays side by side in SSE2 registers (one per 64-bit half), stepped without a branch: one
// ray's steps form a chain of dependent choices that follow its slope, which the branch
// predictor cannot learn; the choices of independent rays overlap.
struct RayPair {
  // per half: Ray2D's fields as doubles (exact), with ds = s0 - s1 in place of s0
  __m128d t0, t1, dt0, dt1, ds, s1, idx, l0, l1;
};

// One step of both rays (the next cell of each, InsertRay's rule); returns the two cell
// indices.
inline __m128i StepPair(RayPair* p) {
  const __m128d inf = _mm_set1_pd(std::numeric_limits<double>::infinity());
  const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();
  const __m128d m = _mm_cmple_pd(p->t0, p->t1);  // all ones: the step is along axis 0
  p->idx = _mm_add_pd(_mm_add_pd(p->idx, p->s1), _mm_and_pd(m, p->ds));
  p->l0 = _mm_sub_pd(p->l0, _mm_and_pd(m, one));
  p->l1 = _mm_sub_pd(p->l1, _mm_andnot_pd(m, one));
  // t += dt on the stepped axis, then + inf once that axis has no steps left (exact: x + 0 = x,
  // and an axis at +inf stays there).
  p->t0 = _mm_add_pd(p->t0, _mm_and_pd(m, p->dt0));
  p->t1 = _mm_add_pd(p->t1, _mm_andnot_pd(m, p->dt1));
  p->t0 = _mm_add_pd(p->t0, _mm_and_pd(_mm_cmpeq_pd(p->l0, zero), inf));
  p->t1 = _mm_add_pd(p->t1, _mm_and_pd(_mm_cmpeq_pd(p->l1, zero), inf));
  return _mm_cvttpd_epi32(p->idx);
}
#endif

// InsertScan on a 2-D grid: the same cells as InsertRay per ray. The result does not depend on
// the order of the rays (policy in the header), so the hit cells are marked first, then every
// ray's cells, four rays at a time.
void InsertScan2D(OccupancyGrid* grid, const Eigen::Vector3d& from_W,
                  const std::vector<ScanRay>& rays, bool lanes) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3i& size = grid->size();
  const long stride1 = size.x();
  std::int8_t* cells = grid->mutable_data().data();
  thread_local std::vector<Ray2D> todo;  // the scan's rays, reused between scans
  todo.clear();
  if (!from_W.allFinite()) return;
  // SetupTraversal's arithmetic for nd = 2, term by term (so the same doubles), with the sensor's
  // grid coordinates once per scan, and the end cell's bounds test (CellOf + InBounds) on them.
  const double res = grid->resolution();
  const Eigen::Vector3d& o = grid->origin();
  const double ax = (from_W.x() - o.x()) / res, ay = (from_W.y() - o.y()) / res;
  const int nx = size.x(), ny = size.y();
  for (const ScanRay& ray : rays) {
    const Eigen::Vector3d& to = ray.end_W;
    if (!to.allFinite()) continue;
    const double a[2] = {ax, ay};
    const double b[2] = {(to.x() - o.x()) / res, (to.y() - o.y()) / res};
    const double d[2] = {b[0] - a[0], b[1] - a[1]};
    const int n[2] = {nx, ny};
    double t0 = 0.0, t1 = 1.0;
    bool miss = false;
    for (int i = 0; i < 2; ++i) {
      const double lo = 0.0, hi = n[i];
      if (d[i] == 0.0) {
        if (a[i] < lo || a[i] >= hi) miss = true;
        continue;
      }
      double ta = (lo - a[i]) / d[i], tb = (hi - a[i]) / d[i];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (miss || t0 > t1) continue;
    Ray2D l;
    int c[2], step[2], left[2];
    double t_max[2], t_delta[2];
    for (int i = 0; i < 2; ++i) {
      c[i] = std::clamp(static_cast<int>(std::floor(a[i] + t0 * d[i])), 0, n[i] - 1);
      const int end = std::clamp(static_cast<int>(std::floor(a[i] + t1 * d[i])), 0, n[i] - 1);
      step[i] = 0;
      t_max[i] = t_delta[i] = kInf;
      if (d[i] > 0) {
        step[i] = 1;
        t_max[i] = (c[i] + 1 - a[i]) / d[i];
        t_delta[i] = 1.0 / d[i];
      } else if (d[i] < 0) {
        step[i] = -1;
        t_max[i] = (c[i] - a[i]) / d[i];
        t_delta[i] = -1.0 / d[i];
      }
      left[i] = std::abs(end - c[i]);
    }
    l.idx = c[0] + c[1] * stride1;
    l.l0 = left[0];
    l.l1 = left[1];
    l.t0 = l.l0 > 0 ? t_max[0] : kInf;
    l.t1 = l.l1 > 0 ? t_max[1] : kInf;
    l.dt0 = t_delta[0];
    l.dt1 = t_delta[1];
    l.s0 = step[0];
    l.s1 = step[1] * stride1;
    FreeCell(cells + l.idx);
    // The last cell: exactly l0 steps along axis 0 and l1 along axis 1. CellOf(to) is in bounds
    // iff floor(b) is, iff 0 <= b < n per axis.
    const bool end_inside = b[0] >= 0.0 && b[0] < nx && b[1] >= 0.0 && b[1] < ny;
    if (ray.hit && end_inside) cells[l.idx + l.l0 * l.s0 + l.l1 * l.s1] = kOccupied;
    if (l.l0 + l.l1 > 0) todo.push_back(l);
  }
#if defined(__SSE2__)
  if (!lanes) {
    for (const Ray2D& r : todo) TraceRay2D(cells, r);
    return;
  }
  std::size_t next = 0;
  // Four lanes in two pairs. A lane without a ray steps on a private cell with no steps left
  // to count down to (its l0 is 2^60, which stays 2^60 under - 1 in double).
  std::int8_t idle_cell = kFree;
  alignas(16) double lane[9][4];  // field f of lane k: lane[f][k], the pairs' memory image
  std::int8_t* base[4];
  auto load = [&](int k) {
    if (next < todo.size()) {
      const Ray2D& r = todo[next++];
      const double v[9] = {r.t0,
                           r.t1,
                           r.dt0,
                           r.dt1,
                           static_cast<double>(r.s0 - r.s1),
                           static_cast<double>(r.s1),
                           static_cast<double>(r.idx),
                           static_cast<double>(r.l0),
                           static_cast<double>(r.l1)};
      for (int f = 0; f < 9; ++f) lane[f][k] = v[f];
      base[k] = cells;
      return true;
    }
    const double v[9] = {kInf, kInf, 0.0, 0.0, 0.0, 0.0, 0.0, 0x1p60, 0.0};
    for (int f = 0; f < 9; ++f) lane[f][k] = v[f];
    base[k] = &idle_cell;
    return false;
  };
  int busy = 0;
  for (int k = 0; k < 4; ++k) busy += load(k);
  RayPair pair[2];
  auto to_registers = [&] {
    for (int h = 0; h < 2; ++h) {
      __m128d* f = &pair[h].t0;
      for (int i = 0; i < 9; ++i) f[i] = _mm_load_pd(&lane[i][2 * h]);
    }
  };
  auto to_memory = [&] {
    for (int h = 0; h < 2; ++h) {
      const __m128d* f = &pair[h].t0;
      for (int i = 0; i < 9; ++i) _mm_store_pd(&lane[i][2 * h], f[i]);
    }
  };
  to_registers();
  const __m128d zero = _mm_setzero_pd();
  while (busy > 0) {
    const __m128i a = StepPair(&pair[0]);
    const __m128i b = StepPair(&pair[1]);
    FreeCell(base[0] + _mm_cvtsi128_si32(a));
    FreeCell(base[1] + _mm_cvtsi128_si32(_mm_shuffle_epi32(a, 1)));
    FreeCell(base[2] + _mm_cvtsi128_si32(b));
    FreeCell(base[3] + _mm_cvtsi128_si32(_mm_shuffle_epi32(b, 1)));
    const int done = _mm_movemask_pd(_mm_cmpeq_pd(_mm_add_pd(pair[0].l0, pair[0].l1), zero)) |
                     _mm_movemask_pd(_mm_cmpeq_pd(_mm_add_pd(pair[1].l0, pair[1].l1), zero)) << 2;
    if (done == 0) continue;
    to_memory();
    for (int k = 0; k < 4; ++k) {
      if ((done >> k) & 1) busy += load(k) ? 0 : -1;
    }
    to_registers();
  }
#else
  (void)lanes;
  for (const Ray2D& r : todo) TraceRay2D(cells, r);
#endif
}

}  // namespace

void InsertScan(OccupancyGrid* grid, const Eigen::Vector3d& from_W,
                const std::vector<ScanRay>& rays) {
  if (grid->dim() == 2) {
    InsertScan2D(grid, from_W, rays, /*lanes=*/true);
    return;
  }
  for (const ScanRay& r : rays) InsertRay(grid, from_W, r.end_W, r.hit);
}

void InsertScanOneRayAtATime(OccupancyGrid* grid, const Eigen::Vector3d& from_W,
                             const std::vector<ScanRay>& rays) {
  if (grid->dim() == 2) {
    InsertScan2D(grid, from_W, rays, /*lanes=*/false);
    return;
  }
  for (const ScanRay& r : rays) InsertRay(grid, from_W, r.end_W, r.hit);
}

}  // namespace quadloop::planner
