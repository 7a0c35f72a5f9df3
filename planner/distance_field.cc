#include "planner/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "config/check.h"

namespace quadloop::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 1-D squared distance transform of sampled function f (lower envelope of parabolas rooted at
// the finite samples; Felzenszwalb & Huttenlocher 2012). Infinite samples are skipped, so no
// large-number arithmetic is involved; an all-infinite line stays infinite.
class LineTransform {
 public:
  void Run(const double* f, double* d, int n) {
    v_.resize(n);
    z_.resize(n + 1);
    int k = -1;
    for (int q = 0; q < n; ++q) {
      if (f[q] == kInf) continue;
      if (k < 0) {
        k = 0;
        v_[0] = q;
        z_[0] = -kInf;
        z_[1] = kInf;
        continue;
      }
      double s = Intersect(f, q, v_[k]);
      while (s <= z_[k]) {
        --k;
        s = Intersect(f, q, v_[k]);
      }
      ++k;
      v_[k] = q;
      z_[k] = s;
      z_[k + 1] = kInf;
    }
    if (k < 0) {
      for (int q = 0; q < n; ++q) d[q] = kInf;
      return;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
      while (z_[k + 1] < q) ++k;
      const double dq = q - v_[k];
      d[q] = dq * dq + f[v_[k]];
    }
  }

 private:
  static double Intersect(const double* f, int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p);
  }
  std::vector<int> v_;
  std::vector<double> z_;
};

// The first and last non-obstacle cell of a row of n cells; false if it has none (a branch-free
// count first: most rows of a fenced window hold obstacles only).
bool RowSpan(const std::int8_t* v, int n, bool unknown_is_occupied, int* first, int* last) {
  int free_cells = 0;
  for (int x = 0; x < n; ++x) free_cells += !IsObstacleValue(v[x], unknown_is_occupied);
  if (free_cells == 0) return false;
  int f = 0;
  while (IsObstacleValue(v[f], unknown_is_occupied)) ++f;
  int l = n - 1;
  while (IsObstacleValue(v[l], unknown_is_occupied)) --l;
  *first = f;
  *last = l;
  return true;
}

// The box [lo, hi] of non-obstacle cells, grown by the row (y, z) with cells [first, last].
void GrowBox(int first, int last, int y, int z, int lo[3], int hi[3]) {
  lo[0] = std::min(lo[0], first);
  hi[0] = std::max(hi[0], last);
  lo[1] = std::min(lo[1], y);
  hi[1] = std::max(hi[1], y);
  lo[2] = std::min(lo[2], z);
  hi[2] = std::max(hi[2], z);
}

// Every cell outside the box is an obstacle (distance 0). For a cell inside it, an obstacle beyond
// the box is never nearer than the obstacle cell of the one-cell shell that lies between (per axis
// that cell's index is between the two, or equal to the other's): so the transform restricted to
// the box grown by one cell (clipped to the grid) is exact. With a fence (cells outside the world's
// bounds occupied) that box is the flight volume, not the whole window.
void GrowByOneCell(const Eigen::Vector3i& size, int lo[3], int hi[3]) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, lo[a] - 1);
    hi[a] = std::min(size[a] - 1, hi[a] + 1);
  }
}

void SetBox(const int lo[3], const int hi[3], TransformBox* box) {
  if (box == nullptr) return;
  for (int a = 0; a < 3; ++a) {
    box->lo[a] = lo[a];
    box->hi[a] = hi[a];
  }
}

// The parabola envelope along the lines of n samples `stride` apart that start at base + a + b *
// stride2, for a in [0, width) and b in [0, count), in place. Lines are taken in blocks of
// consecutive a, so that the gathers and scatters read contiguous memory. T: double or float
// (exact integers or +inf); the envelope computes in double.
template <typename T>
void EnvelopeLines(T* base, int n, std::int64_t stride, int width, int count, std::int64_t stride2,
                   LineTransform* line) {
  constexpr int kBlock = 16;
  thread_local std::vector<double> f, d;
  f.resize(static_cast<std::size_t>(n) * kBlock);
  d.resize(static_cast<std::size_t>(n));
  for (int b = 0; b < count; ++b) {
    for (int a0 = 0; a0 < width; a0 += kBlock) {
      const int w = std::min(kBlock, width - a0);
      T* block = base + a0 + b * stride2;
      for (int q = 0; q < n; ++q) {
        const T* src = block + q * stride;
        for (int a = 0; a < w; ++a) f[static_cast<std::size_t>(a) * n + q] = src[a];
      }
      for (int a = 0; a < w; ++a) {
        double* fa = f.data() + static_cast<std::size_t>(a) * n;
        line->Run(fa, d.data(), n);
        std::copy(d.begin(), d.begin() + n, fa);
      }
      for (int q = 0; q < n; ++q) {
        T* dst = block + q * stride;
        for (int a = 0; a < w; ++a) dst[a] = static_cast<T>(f[static_cast<std::size_t>(a) * n + q]);
      }
    }
  }
}

// Above this cap the parabola envelope is taken. The distance-field stage of `quadloop bench sim
// --set loop.planning_dim=3` (60 re-plans of the 3-D corridor window) took 1.00 s exact, 0.44 s
// capped at 6 cells, 0.50 s at 10, 0.60 s at 15: the filter's cost grows with the cap.
constexpr int kMinPlusCapLimit = 24;

// min over |k| < cap of in[x + k] + k^2 for the n values at `in`, into out: the 1-D capped
// transform of values that are at most cap^2 each (a term with |k| >= cap is >= cap^2 >= in[x],
// so it never wins). T: float or double, exact on these integers.
template <typename T>
void MinPlusLine(const T* in, T* out, int n, int cap) {
  std::copy(in, in + n, out);
  for (int k = 1; k < cap && k < n; ++k) {
    const T kk = static_cast<T>(k) * static_cast<T>(k);
    for (int x = k; x < n; ++x) out[x] = std::min(out[x], in[x - k] + kk);
    for (int x = 0; x + k < n; ++x) out[x] = std::min(out[x], in[x + k] + kk);
  }
}

// The 2-D path's y pass with a cap: rows lo[1]..hi[1] of the box, columns lo[0]..hi[0], of the
// grid of rows nx long at `d`, each row the min over |k| < cap rows away of that row + k^2.
void MinPlusRows2d(const int lo[3], const int hi[3], int nx, int cap, double* d) {
  const int bx = hi[0] - lo[0] + 1, by = hi[1] - lo[1] + 1;
  thread_local std::vector<double> copy;
  copy.resize(static_cast<std::size_t>(bx) * by);
  for (int y = 0; y < by; ++y) {
    const double* src = d + static_cast<std::size_t>(y + lo[1]) * nx + lo[0];
    std::copy(src, src + bx, copy.begin() + static_cast<std::size_t>(y) * bx);
  }
  for (int y = 0; y < by; ++y) {
    double* o = d + static_cast<std::size_t>(y + lo[1]) * nx + lo[0];
    for (int k = 1; k < cap; ++k) {
      const double kk = static_cast<double>(k) * k;
      if (y - k >= 0) {
        const double* s = copy.data() + static_cast<std::size_t>(y - k) * bx;
        for (int x = 0; x < bx; ++x) o[x] = std::min(o[x], s[x] + kk);
      }
      if (y + k < by) {
        const double* s = copy.data() + static_cast<std::size_t>(y + k) * bx;
        for (int x = 0; x < bx; ++x) o[x] = std::min(o[x], s[x] + kk);
      }
    }
  }
}

}  // namespace

std::vector<double> SquaredDistanceTransformCells(const OccupancyGrid& grid,
                                                  bool unknown_is_occupied) {
  std::vector<double> out;
  SquaredDistanceTransformCells(grid, unknown_is_occupied, &out);
  return out;
}

namespace {

// The 3-D transform (grids with nz > 1). The same box and the same values as the 2-D path below
// (the transform is separable, so the order of the axes does not change it), in an order that
// keeps the work in cache: z lines first, by two sweeps on the cell bytes for all x of a y at
// once; then y lines and x lines with the parabola envelope, on a float copy of the box (the
// values are integers below 2^24 or +inf, exact in float; the envelope computes in double), the
// x lines written into the output. A 3-D window is 2.3 M cells (18 MB of doubles); the 2-D path's
// order reads and writes it whole three times.
void SquaredTransform3d(const OccupancyGrid& grid, bool unknown_is_occupied,
                        std::vector<double>* out_ptr, TransformBox* box_out, int cap) {
  const int nx = grid.size().x(), ny = grid.size().y(), nz = grid.size().z();
  const std::int8_t* data = grid.data().data();
  std::vector<double>& out = *out_ptr;
  int lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      int first = 0, last = 0;
      const std::int8_t* v = data + (static_cast<std::size_t>(z) * ny + y) * nx;
      if (RowSpan(v, nx, unknown_is_occupied, &first, &last)) GrowBox(first, last, y, z, lo, hi);
    }
  }
  if (hi[0] < 0) {  // obstacles only: all 0
    std::fill(out.begin(), out.end(), 0.0);
    return;
  }
  GrowByOneCell(grid.size(), lo, hi);
  // 0 outside the box.
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      double* o = out.data() + (static_cast<std::size_t>(z) * ny + y) * nx;
      if (z < lo[2] || z > hi[2] || y < lo[1] || y > hi[1]) {
        std::fill(o, o + nx, 0.0);
        continue;
      }
      std::fill(o, o + lo[0], 0.0);
      std::fill(o + hi[0] + 1, o + nx, 0.0);
    }
  }
  const int bx = hi[0] - lo[0] + 1, by = hi[1] - lo[1] + 1, bz = hi[2] - lo[2] + 1;
  thread_local std::vector<float> box_buffer, last_buffer;
  box_buffer.resize(static_cast<std::size_t>(bx) * by * bz);
  last_buffer.resize(static_cast<std::size_t>(bx));
  float* g = box_buffer.data();
  float* last = last_buffer.data();
  const std::size_t gy = static_cast<std::size_t>(bx), gz = static_cast<std::size_t>(bx) * by;
  const float finf = std::numeric_limits<float>::infinity();
  const float cap2 = cap > 0 ? static_cast<float>(cap) * static_cast<float>(cap) : finf;
  // z lines: 0 on obstacles, +inf elsewhere, so two sweeps give the 1-D distance.
  for (int y = 0; y < by; ++y) {
    auto row = [&](int z) {
      return data + (static_cast<std::size_t>(z + lo[2]) * ny + (y + lo[1])) * nx + lo[0];
    };
    std::fill(last, last + bx, -finf);  // z of the last obstacle seen
    for (int z = 0; z < bz; ++z) {
      const std::int8_t* v = row(z);
      float* line = g + z * gz + y * gy;
      const float fz = static_cast<float>(z);
      for (int x = 0; x < bx; ++x) {
        last[x] = IsObstacleValue(v[x], unknown_is_occupied) ? fz : last[x];
        line[x] = fz - last[x];
      }
    }
    std::fill(last, last + bx, finf);
    for (int z = bz - 1; z >= 0; --z) {
      const std::int8_t* v = row(z);
      float* line = g + z * gz + y * gy;
      const float fz = static_cast<float>(z);
      for (int x = 0; x < bx; ++x) {
        last[x] = IsObstacleValue(v[x], unknown_is_occupied) ? fz : last[x];
        const float d = std::min(line[x], last[x] - fz);
        line[x] = std::min(d * d, cap2);
      }
    }
  }
  // y lines, then x lines into the output.
  LineTransform transform;
  if (cap > 0) {
    thread_local std::vector<float> slab_buffer;
    slab_buffer.resize(gz);
    float* slab = slab_buffer.data();
    for (int z = 0; z < bz; ++z) {
      float* s0 = g + z * gz;
      std::copy(s0, s0 + gz, slab);
      for (int y = 0; y < by; ++y) {
        float* o = s0 + y * gy;
        for (int k = 1; k < cap; ++k) {
          const float kk = static_cast<float>(k * k);
          if (y - k >= 0) {
            const float* s = slab + (y - k) * gy;
            for (int x = 0; x < bx; ++x) o[x] = std::min(o[x], s[x] + kk);
          }
          if (y + k < by) {
            const float* s = slab + (y + k) * gy;
            for (int x = 0; x < bx; ++x) o[x] = std::min(o[x], s[x] + kk);
          }
        }
      }
    }
  } else {
    EnvelopeLines(g, by, static_cast<std::int64_t>(gy), bx, bz, static_cast<std::int64_t>(gz),
                  &transform);
  }
  std::vector<double> f(static_cast<std::size_t>(bx));
  std::vector<float> row_buffer(static_cast<std::size_t>(bx));
  for (int z = 0; z < bz; ++z) {
    for (int y = 0; y < by; ++y) {
      const float* src = g + z * gz + y * gy;
      double* o =
          out.data() + (static_cast<std::size_t>(z + lo[2]) * ny + (y + lo[1])) * nx + lo[0];
      if (cap > 0) {
        float* r = row_buffer.data();
        MinPlusLine(src, r, bx, cap);
        for (int x = 0; x < bx; ++x) o[x] = r[x];
        continue;
      }
      std::copy(src, src + bx, f.begin());
      transform.Run(f.data(), o, bx);
    }
  }
  SetBox(lo, hi, box_out);
}

}  // namespace

namespace {

void ExactOrCapped(const OccupancyGrid& grid, bool unknown_is_occupied,
                   std::vector<double>* out_ptr, TransformBox* box_out, int cap) {
  const int nx = grid.size().x(), ny = grid.size().y(), nz = grid.size().z();
  const std::vector<std::int8_t>& data = grid.data();
  std::vector<double>& out = *out_ptr;
  out.resize(data.size());
  if (box_out != nullptr) *box_out = TransformBox{};
  if (data.empty()) return;
  if (grid.dim() == 3 && nz > 1)
    return SquaredTransform3d(grid, unknown_is_occupied, out_ptr, box_out, cap);
  // 0 on obstacles, +inf elsewhere, and the bounding box of the non-obstacle cells. Per row:
  // the first and last non-obstacle cell on the bytes, then a fill or a branch-free select.
  int lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      const std::size_t row = (static_cast<std::size_t>(z) * ny + y) * nx;
      const std::int8_t* v = data.data() + row;
      double* o = out.data() + row;
      int first = 0, last = 0;
      if (!RowSpan(v, nx, unknown_is_occupied, &first, &last)) {
        std::fill(o, o + nx, 0.0);
        continue;
      }
      for (int x = 0; x < nx; ++x) o[x] = IsObstacleValue(v[x], unknown_is_occupied) ? 0.0 : kInf;
      GrowBox(first, last, y, z, lo, hi);
    }
  }
  if (hi[0] < 0) return;  // obstacles only: all 0
  GrowByOneCell(grid.size(), lo, hi);
  const double cap2 = cap > 0 ? static_cast<double>(cap) * cap : kInf;
  // x lines: f is 0 on obstacles and +inf elsewhere, so two sweeps give the 1-D distance.
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      double* line = out.data() + (static_cast<std::int64_t>(z) * ny + y) * nx;
      double last = -kInf;  // position of the last obstacle seen
      for (int q = lo[0]; q <= hi[0]; ++q) {
        if (line[q] == 0.0) last = q;
        line[q] = q - last;  // +inf before the first obstacle
      }
      last = kInf;
      for (int q = hi[0]; q >= lo[0]; --q) {
        if (line[q] == 0.0) last = q;
        const double d = std::min(line[q], last - q);
        line[q] = std::min(d * d, cap2);
      }
    }
  }
  // y lines (nz is 1 here: 3-D grids take SquaredTransform3d): with a cap, min-plus over the
  // cap's rows on the capped x distances; else the parabola envelope.
  if (cap > 0) {
    MinPlusRows2d(lo, hi, nx, cap, out.data());
    return SetBox(lo, hi, box_out);
  }
  LineTransform line;
  const std::int64_t sy = nx, sz = static_cast<std::int64_t>(nx) * ny;
  EnvelopeLines(out.data() + lo[0] + lo[1] * sy + lo[2] * sz, hi[1] - lo[1] + 1, sy,
                hi[0] - lo[0] + 1, hi[2] - lo[2] + 1, sz, &line);
  SetBox(lo, hi, box_out);
}

}  // namespace

void SquaredDistanceTransformCells(const OccupancyGrid& grid, bool unknown_is_occupied,
                                   std::vector<double>* out_ptr, TransformBox* box_out,
                                   int cap_cells) {
  QUADLOOP_CHECK(cap_cells >= 0, "SquaredDistanceTransformCells: a negative cap");
  // A cap the envelope computes faster, or that no distance in the grid reaches, is applied to
  // the exact values instead (the same values).
  const Eigen::Vector3i& size = grid.size();
  const double diagonal2 = static_cast<double>(size.x()) * size.x() +
                           static_cast<double>(size.y()) * size.y() +
                           static_cast<double>(size.z()) * size.z();
  const int cap = cap_cells > 0 && cap_cells <= kMinPlusCapLimit &&
                          static_cast<double>(cap_cells) * cap_cells < diagonal2
                      ? cap_cells
                      : 0;
  ExactOrCapped(grid, unknown_is_occupied, out_ptr, box_out, cap);
  if (cap == 0 && cap_cells > 0) {
    const double c2 = static_cast<double>(cap_cells) * cap_cells;
    for (double& v : *out_ptr) v = std::min(v, c2);
  }
}

std::vector<double> EuclideanDistanceField(const OccupancyGrid& grid, bool unknown_is_occupied) {
  std::vector<double> out = SquaredDistanceTransformCells(grid, unknown_is_occupied);
  const double res = grid.resolution();
  for (double& v : out) v = std::sqrt(v) * res;
  return out;
}

OccupancyGrid InflateGrid(const OccupancyGrid& grid, double radius_m, bool unknown_is_occupied) {
  OccupancyGrid out(grid.dim(), grid.origin(), grid.size(), grid.resolution(), kFree);
  std::vector<std::int8_t>& o = out.mutable_data();
  const std::vector<std::int8_t>& in = grid.data();
  if (radius_m <= 0.0) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      o[i] = IsObstacleValue(in[i], unknown_is_occupied) ? kOccupied : kFree;
    }
    return out;
  }
  const double r_cells = radius_m / grid.resolution();
  // Squared cell distances are integers: a small slack makes r an inclusive bound.
  const double r2 = r_cells * r_cells + 1e-9;
  const std::vector<double> sq = SquaredDistanceTransformCells(grid, unknown_is_occupied);
  for (std::size_t i = 0; i < sq.size(); ++i) o[i] = sq[i] <= r2 ? kOccupied : kFree;
  return out;
}

double CollisionPotential(double d, double f_max, double d_thr, double k) {
  if (!(d_thr > 0.0) || d >= d_thr) return 0.0;
  if (d <= 0.0) return f_max;
  return f_max * std::pow(1.0 - d / d_thr, k);
}

}  // namespace quadloop::planner
