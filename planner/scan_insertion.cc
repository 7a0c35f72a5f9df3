#include "planner/scan_insertion.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>

#include "config/check.h"

namespace quadloop::planner {

namespace {

// The start of the voxel traversal shared by RayCells and the insertion: the segment in grid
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

// The traversal from the segment's grid coordinates: start a, direction d (the end is a + d),
// nd axes of a grid of `size` cells.
bool StartTraversal(const double* a, const double* d, int nd, const Eigen::Vector3i& size,
                    RayTraversal* r) {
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

bool SetupTraversal(const OccupancyGrid& grid, const Eigen::Vector3d& from_W,
                    const Eigen::Vector3d& to_W, RayTraversal* r) {
  const int nd = grid.dim();
  if (nd != 2 && nd != 3) return false;
  if (!from_W.allFinite() || !to_W.allFinite()) return false;
  // Grid coordinates: cell c covers [c, c+1) per axis.
  const Eigen::Vector3d a = (from_W - grid.origin()) / grid.resolution();
  const Eigen::Vector3d b = (to_W - grid.origin()) / grid.resolution();
  const Eigen::Vector3d d = b - a;
  return StartTraversal(a.data(), d.data(), nd, grid.size(), r);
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

namespace {

// The cells a scan's rays can mark: per axis the range of their first and last cells (each
// axis moves monotonically along a ray, so every cell of a ray lies between them).
struct ScanBox {
  int lo[3] = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
               std::numeric_limits<int>::max()};
  int hi[3] = {-1, -1, -1};
};

// The policy on the marked cells of `box`: marked cells become kFree unless kOccupied; the
// marks are cleared. Branch-free over rows, which the compiler vectorises.
void ApplyMarks(const OccupancyGrid& grid, const ScanBox& box, std::int8_t* cells,
                std::int8_t* marks) {
  if (box.hi[0] < box.lo[0]) return;
  const long nx = grid.size().x(), ny = grid.size().y();
  const int z1 = grid.dim() == 3 ? box.hi[2] : 0;
  for (int z = grid.dim() == 3 ? box.lo[2] : 0; z <= z1; ++z) {
    for (int y = box.lo[1]; y <= box.hi[1]; ++y) {
      const long row = (z * ny + y) * nx;
      std::int8_t* c = cells + row;
      std::int8_t* m = marks + row;
      for (int x = box.lo[0]; x <= box.hi[0]; ++x) {
        const std::int8_t v = c[x];
        c[x] = m[x] != 0 && v != kOccupied ? kFree : v;
        m[x] = 0;
      }
    }
  }
}

// One ray of a scan, set up for the insertion's loop on an ND-dimensional grid: the first cell, per
// axis the parameter of the next boundary (+inf once the axis has reached its end cell), the
// parameter per cell, the index step and the steps left.
template <int ND>
struct RayND {
  long idx = 0;
  double t[ND], dt[ND];
  long s[ND];
  int l[ND];
};

// The insertion marks the cells its rays pass through in a separate byte array (`marks`, one per
// grid cell, 0 between scans) with plain stores, and then applies the policy to the marked cells
// in one sweep over the scan's bounding box (ApplyMarks). Applying it per step instead puts a
// load and a compare on every step, whose loads miss the cache in a 3-D window (2.3 MB): the 3-D
// loop's insertion took 6 % less time this way, the 2-D one the same within the noise.
// A mark is nonzero: kPassed from a traversal; kClaimed (with FreeRays::kOnePerEndCell, set
// before any ray is traced) on the last cell of a ray that is traced.
constexpr std::int8_t kPassed = 1, kClaimed = 2;
inline void MarkCell(std::int8_t* p) { *p = kPassed; }

// The insertion's loops for one set-up ray, RayCells' stepping rule: the axis of the smallest t,
// the lower axis on ties, never an axis that has reached its end cell (there t = +inf). In
// locals (an axis-indexed array puts a store and a load on every step's critical path).
inline void TraceRay(std::int8_t* marks, const RayND<2>& r) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  long idx = r.idx;
  double t0 = r.t[0], t1 = r.t[1];
  int l0 = r.l[0], l1 = r.l[1];
  for (int n = l0 + l1; n > 0; --n) {
    if (t0 <= t1) {
      idx += r.s[0];
      t0 = --l0 == 0 ? kInf : t0 + r.dt[0];
    } else {
      idx += r.s[1];
      t1 = --l1 == 0 ? kInf : t1 + r.dt[1];
    }
    MarkCell(marks + idx);
  }
}

inline void TraceRay(std::int8_t* marks, const RayND<3>& r) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  long idx = r.idx;
  double t0 = r.t[0], t1 = r.t[1], t2 = r.t[2];
  const double dt0 = r.dt[0], dt1 = r.dt[1], dt2 = r.dt[2];
  int l0 = r.l[0], l1 = r.l[1], l2 = r.l[2];
  const long d0 = r.s[0], d1 = r.s[1], d2 = r.s[2];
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
    MarkCell(marks + idx);
  }
}

// Sets up the ray from the sensor (grid coordinates a, once per scan) to `to` as SetupTraversal
// does (StartTraversal on the same doubles) and marks its end cell occupied if it is a hit inside
// the grid (CellOf(to) is in bounds iff 0 <= b < n per axis, b the end's grid coordinates). Sets
// *end_idx to the index of its last cell (the end cell, or where it leaves the grid). False if
// the segment misses the grid.
template <int ND>
bool SetUpRay(const OccupancyGrid& grid, const double a[3], const ScanRay& ray, std::int8_t* cells,
              ScanBox* box, RayND<ND>* out, long* end_idx) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d& to = ray.end_W;
  if (!to.allFinite()) return false;
  const double res = grid.resolution();
  const Eigen::Vector3d& o = grid.origin();
  const Eigen::Vector3i& size = grid.size();
  double b[3] = {0.0, 0.0, 0.0}, d[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < ND; ++i) {
    b[i] = (to[i] - o[i]) / res;
    d[i] = b[i] - a[i];
  }
  RayTraversal t;
  if (!StartTraversal(a, d, ND, size, &t)) return false;
  const long stride[3] = {1, size.x(), static_cast<long>(size.x()) * size.y()};
  RayND<ND>& r = *out;
  r.idx = 0;
  bool end_inside = true;
  long last = 0;
  for (int i = 0; i < ND; ++i) {
    r.idx += t.c[i] * stride[i];
    r.s[i] = t.step[i] * stride[i];
    r.l[i] = std::abs(t.end[i] - t.c[i]);
    r.t[i] = r.l[i] > 0 ? t.t_max[i] : kInf;
    r.dt[i] = t.t_delta[i];
    last += r.l[i] * r.s[i];  // exactly l[i] steps along each axis
    end_inside = end_inside && b[i] >= 0.0 && b[i] < size[i];
    box->lo[i] = std::min({box->lo[i], t.c[i], t.end[i]});
    box->hi[i] = std::max({box->hi[i], t.c[i], t.end[i]});
  }
  *end_idx = r.idx + last;
  if (ray.hit && end_inside) cells[*end_idx] = kOccupied;
  return true;
}

// If the end point `to` lies inside the grid, sets *idx to the index of its cell as SetUpRay
// finds it (the same doubles: there the slab clipping gives t1 = 1 exactly, since fl(b - a) lies
// between the box's bounds minus a, and the end cell is floor(a + 1 * d)) and returns true.
template <int ND>
bool EndCellInside(const OccupancyGrid& grid, const double a[3], const Eigen::Vector3d& to,
                   long* idx) {
  if (!to.allFinite()) return false;
  const double res = grid.resolution(), t1 = 1.0;
  const Eigen::Vector3d& o = grid.origin();
  const Eigen::Vector3i& size = grid.size();
  long index = 0, stride = 1;
  for (int i = 0; i < ND; ++i) {
    const double b = (to[i] - o[i]) / res;
    if (!(b >= 0.0 && b < size[i])) return false;
    const double d = b - a[i];
    index += std::clamp(static_cast<int>(std::floor(a[i] + t1 * d)), 0, size[i] - 1) * stride;
    stride *= size[i];
  }
  *idx = index;
  return true;
}

#if defined(__SSE2__)
// Two rays side by side in SSE2 registers (one per 64-bit half), stepped without a branch: one
// ray's steps form a chain of dependent choices that follow its slope, which the branch
// predictor cannot learn; the choices of independent rays overlap. Per half, RayND's fields as
// doubles (exact), the index steps as s[ND-1] plus the differences ds[i] = s[i] - s[ND-1].
template <int ND>
struct RayPair {
  __m128d t[ND], dt[ND], ds[ND - 1], s_last, idx, l[ND];
};
template <int ND>
constexpr int kPairFields = 4 * ND + 1;

// One step of both rays (the next cell of each, InsertRay's rule: axis 0 iff t0 <= t1); returns the
// two cell indices (low 32 bits of each half).
template <int ND>
inline __m128i StepPair(RayPair<ND>* p) {
  const __m128d inf = _mm_set1_pd(std::numeric_limits<double>::infinity());
  const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();
  static_assert(ND == 2, "lanes are for 2-D grids (3-D: one ray at a time, InsertScan)");
  __m128d m[ND];  // all ones in a half: the step is along that axis
  m[0] = _mm_cmple_pd(p->t[0], p->t[1]);
  m[1] = _mm_andnot_pd(m[0], _mm_cmpeq_pd(one, one));
  __m128d idx = _mm_add_pd(p->idx, p->s_last);
  for (int i = 0; i + 1 < ND; ++i) idx = _mm_add_pd(idx, _mm_and_pd(m[i], p->ds[i]));
  p->idx = idx;
  // t += dt on the stepped axis, then + inf once that axis has no steps left (exact: x + 0 = x,
  // and an axis at +inf stays there).
  for (int i = 0; i < ND; ++i) {
    p->l[i] = _mm_sub_pd(p->l[i], _mm_and_pd(m[i], one));
    p->t[i] = _mm_add_pd(p->t[i], _mm_and_pd(m[i], p->dt[i]));
    p->t[i] = _mm_add_pd(p->t[i], _mm_and_pd(_mm_cmpeq_pd(p->l[i], zero), inf));
  }
  return _mm_cvttpd_epi32(p->idx);
}

// Four lanes in two pairs over the set-up rays, in order. A lane without a ray steps on a private
// cell with no steps left to count down to (its l[0] is 2^60, which stays 2^60 under - 1 in
// double, and its t are +inf).
template <int ND, int kPairs>
void TraceLanes(std::int8_t* marks, const std::vector<RayND<ND>>& todo) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr int kFields = kPairFields<ND>;
  constexpr int kLanes = 2 * kPairs;
  std::int8_t idle_cell = 0;
  alignas(16) double lane[kFields][kLanes];  // field f of lane k: lane[f][k], the pairs' image
  std::int8_t* base[kLanes];
  std::size_t next = 0;
  auto load = [&](int k) {
    double v[kFields];
    double* f = v;
    if (next < todo.size()) {
      const RayND<ND>& r = todo[next++];
      for (int i = 0; i < ND; ++i) *f++ = r.t[i];
      for (int i = 0; i < ND; ++i) *f++ = r.dt[i];
      for (int i = 0; i + 1 < ND; ++i) *f++ = static_cast<double>(r.s[i] - r.s[ND - 1]);
      *f++ = static_cast<double>(r.s[ND - 1]);
      *f++ = static_cast<double>(r.idx);
      for (int i = 0; i < ND; ++i) *f++ = r.l[i];
      base[k] = marks;
    } else {
      for (int i = 0; i < ND; ++i) *f++ = kInf;
      for (int i = 0; i < 3 * ND + 1; ++i) *f++ = 0.0;
      v[3 * ND + 1] = 0x1p60;  // l[0]
      base[k] = &idle_cell;
    }
    for (int i = 0; i < kFields; ++i) lane[i][k] = v[i];
    return base[k] == marks;
  };
  int busy = 0;
  for (int k = 0; k < kLanes; ++k) busy += load(k);
  RayPair<ND> pair[kPairs];
  auto to_registers = [&] {
    for (int h = 0; h < kPairs; ++h) {
      __m128d* f = &pair[h].t[0];
      for (int i = 0; i < kFields; ++i) f[i] = _mm_load_pd(&lane[i][2 * h]);
    }
  };
  auto to_memory = [&] {
    for (int h = 0; h < kPairs; ++h) {
      const __m128d* f = &pair[h].t[0];
      for (int i = 0; i < kFields; ++i) _mm_store_pd(&lane[i][2 * h], f[i]);
    }
  };
  static_assert(sizeof(RayPair<ND>) == kFields * sizeof(__m128d), "RayPair: packed fields");
  to_registers();
  const __m128d zero = _mm_setzero_pd();
  while (busy > 0) {
    int done = 0;
    for (int h = 0; h < kPairs; ++h) {
      const __m128i c = StepPair(&pair[h]);
      MarkCell(base[2 * h] + _mm_cvtsi128_si32(c));
      MarkCell(base[2 * h + 1] + _mm_cvtsi128_si32(_mm_shuffle_epi32(c, 1)));
      __m128d left = pair[h].l[0];
      for (int i = 1; i < ND; ++i) left = _mm_add_pd(left, pair[h].l[i]);
      done |= _mm_movemask_pd(_mm_cmpeq_pd(left, zero)) << (2 * h);
    }
    if (done == 0) continue;
    to_memory();
    for (int k = 0; k < kLanes; ++k) {
      if ((done >> k) & 1) busy += load(k) ? 0 : -1;
    }
    to_registers();
  }
}
#endif

// One scan of InsertScansND's batch, by reference.
struct ScanView {
  const Eigen::Vector3d* from_W;
  const std::vector<ScanRay>* rays;
  // Optional: per ray the index of its end cell if the end lies in the grid, else -1 (what
  // EndCellInside finds); null: computed here.
  const std::vector<long>* end_cells = nullptr;
};

// How InsertScansND chooses the rays that free cells.
enum class Tracing {
  kEveryRay,        // every ray of every scan (FreeRays::kEveryBeam)
  kOnePerLastCell,  // the first ray per last cell over the batch (FreeRays::kOnePerEndCell)
  kNewestEveryRay,  // the newest scan's every ray, then one per last cell (InsertScanBatch)
};

// InsertScan and InsertScanBatch on a 2-D or 3-D grid (ND = its dim). The result does not depend
// on the order of the rays that are traced (policy in the header), so the hit cells are marked
// first, then every traced ray's cells, four rays at a time (lanes) or one at a time, then the
// policy once over the box of them all. The scans are visited newest first (scans[n - 1]); with
// claims, a ray whose last cell an earlier-visited ray claimed is not traced.
template <int ND>
long InsertScansND(OccupancyGrid* grid, const ScanView* scans, std::size_t n, Tracing tracing,
                   bool lanes, std::vector<ScanRay>* skipped) {
  std::int8_t* cells = grid->mutable_data().data();
  thread_local std::vector<RayND<ND>> todo;           // the rays to trace, reused between calls
  thread_local std::vector<std::int8_t> mark_buffer;  // all 0 between calls
  todo.clear();
  if (skipped != nullptr) skipped->clear();
  if (mark_buffer.size() < grid->data().size()) mark_buffer.assign(grid->data().size(), 0);
  std::int8_t* marks = mark_buffer.data();
  ScanBox box;
  long traced = 0;
  for (std::size_t k = n; k-- > 0;) {
    const Eigen::Vector3d& from_W = *scans[k].from_W;
    if (!from_W.allFinite()) continue;
    // The sensor's grid coordinates, once per scan (SetupTraversal's a).
    double a[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < ND; ++i) a[i] = (from_W[i] - grid->origin()[i]) / grid->resolution();
    // Claims: rays whose last cell is claimed are not traced; `trace_all` rays claim their last
    // cells but are traced whatever.
    const bool claims = tracing != Tracing::kEveryRay;
    const bool trace_all =
        tracing == Tracing::kEveryRay || (tracing == Tracing::kNewestEveryRay && k + 1 == n);
    RayND<ND> r;
    long end_idx = 0;
    const std::vector<ScanRay>& scan_rays = *scans[k].rays;
    const long* known_ends = scans[k].end_cells != nullptr ? scans[k].end_cells->data() : nullptr;
    for (std::size_t i = 0; i < scan_rays.size(); ++i) {
      const ScanRay& ray = scan_rays[i];
      const bool check = claims && !trace_all;
      const bool end_inside =
          check && (known_ends != nullptr ? (end_idx = known_ends[i]) >= 0
                                          : EndCellInside<ND>(*grid, a, ray.end_W, &end_idx));
      if (end_inside && (marks[end_idx] & kClaimed)) {
        // The end cell is claimed: only the hit to mark, without the traversal's set-up.
        if (ray.hit) cells[end_idx] = kOccupied;
        if (skipped != nullptr) skipped->push_back(ray);
        continue;
      }
      if (!SetUpRay<ND>(*grid, a, ray, cells, &box, &r, &end_idx)) continue;
      if (claims) {
        // Before any ray is traced the marks hold only the first cells (bit 0) and the claims
        // (bit 1): a ray whose last cell an earlier ray claimed is not traced (its hit is marked).
        if (!trace_all && (marks[end_idx] & kClaimed)) {
          if (skipped != nullptr) skipped->push_back(ray);
          continue;
        }
        marks[end_idx] |= kClaimed;
      }
      marks[r.idx] |= kPassed;  // the first cell
      ++traced;
      int steps = 0;
      for (int i = 0; i < ND; ++i) steps += r.l[i];
      if (steps > 0) todo.push_back(r);
    }
  }
#if defined(__SSE2__)
  if constexpr (ND == 2) {
    // The lanes carry cell indices as 32-bit integers.
    if (lanes && grid->num_cells() <= std::numeric_limits<std::int32_t>::max()) {
      TraceLanes<ND, 2>(marks, todo);
      ApplyMarks(*grid, box, cells, marks);
      return traced;
    }
  }
#endif
  (void)lanes;
  for (const RayND<ND>& t : todo) TraceRay(marks, t);
  ApplyMarks(*grid, box, cells, marks);
  return traced;
}

Tracing TracingOf(FreeRays free_rays) {
  return free_rays == FreeRays::kOnePerEndCell ? Tracing::kOnePerLastCell : Tracing::kEveryRay;
}

long InsertScans(OccupancyGrid* grid, const ScanView* scans, std::size_t n, Tracing tracing,
                 bool lanes, std::vector<ScanRay>* skipped) {
  // 3-D: one ray at a time (lanes measured slower there: the cells of a 3-D window lie far apart
  // in memory, and stepping is not what bounds the traversal).
  if (grid->dim() == 2) return InsertScansND<2>(grid, scans, n, tracing, lanes, skipped);
  if (grid->dim() == 3) return InsertScansND<3>(grid, scans, n, tracing, false, skipped);
  return 0;
}

}  // namespace

void InsertScan(OccupancyGrid* grid, const Eigen::Vector3d& from_W,
                const std::vector<ScanRay>& rays, FreeRays free_rays,
                std::vector<ScanRay>* skipped) {
  const ScanView scan{&from_W, &rays};
  InsertScans(grid, &scan, 1, TracingOf(free_rays), true, skipped);
}

void InsertScanOneRayAtATime(OccupancyGrid* grid, const Eigen::Vector3d& from_W,
                             const std::vector<ScanRay>& rays, FreeRays free_rays,
                             std::vector<ScanRay>* skipped) {
  const ScanView scan{&from_W, &rays};
  InsertScans(grid, &scan, 1, TracingOf(free_rays), false, skipped);
}

long InsertScanBatch(OccupancyGrid* grid, const std::vector<SensorScan>& scans, std::size_t n) {
  QUADLOOP_CHECK(n <= scans.size(), "InsertScanBatch: n beyond the scans");
  thread_local std::vector<ScanView> views;
  views.clear();
  for (std::size_t k = 0; k < n; ++k) {
    const SensorScan& scan = scans[k];
    const bool ends = scan.end_cells.size() == scan.rays.size();
    views.push_back({&scan.from_W, &scan.rays, ends ? &scan.end_cells : nullptr});
  }
  return InsertScans(grid, views.data(), n, Tracing::kNewestEveryRay, true, nullptr);
}

void MarkHits(OccupancyGrid* grid, const Eigen::Vector3d& from_W, const std::vector<ScanRay>& rays,
              std::vector<long>* end_cells) {
  if (end_cells != nullptr) end_cells->assign(rays.size(), -1);
  if (!from_W.allFinite()) return;
  const int nd = grid->dim();
  double a[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < nd; ++i) a[i] = (from_W[i] - grid->origin()[i]) / grid->resolution();
  std::int8_t* cells = grid->mutable_data().data();
  long idx = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const ScanRay& ray = rays[i];
    if (!ray.hit && end_cells == nullptr) continue;
    const bool inside = nd == 2 ? EndCellInside<2>(*grid, a, ray.end_W, &idx)
                                : EndCellInside<3>(*grid, a, ray.end_W, &idx);
    if (!inside) continue;
    if (ray.hit) cells[idx] = kOccupied;
    if (end_cells != nullptr) (*end_cells)[i] = idx;
  }
}

void InsertRay(OccupancyGrid* grid, const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W,
               bool hit) {
  InsertScanOneRayAtATime(grid, from_W, {ScanRay{to_W, hit}}, FreeRays::kEveryBeam);
}

}  // namespace quadloop::planner
