#include "planner/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
                        std::vector<double>* out_ptr, TransformBox* box_out) {
  const int nx = grid.size().x(), ny = grid.size().y(), nz = grid.size().z();
  const std::int8_t* data = grid.data().data();
  std::vector<double>& out = *out_ptr;
  // The bounding box of the non-obstacle cells, from each row's first and last one (a
  // branch-free count first: most rows of a fenced window hold obstacles only).
  int lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      const std::int8_t* v = data + (static_cast<std::size_t>(z) * ny + y) * nx;
      int free_cells = 0;
      for (int x = 0; x < nx; ++x) free_cells += !IsObstacleValue(v[x], unknown_is_occupied);
      if (free_cells == 0) continue;
      int first = 0;
      while (IsObstacleValue(v[first], unknown_is_occupied)) ++first;
      int last = nx - 1;
      while (IsObstacleValue(v[last], unknown_is_occupied)) --last;
      lo[0] = std::min(lo[0], first);
      hi[0] = std::max(hi[0], last);
      lo[1] = std::min(lo[1], y);
      hi[1] = std::max(hi[1], y);
      lo[2] = std::min(lo[2], z);
      hi[2] = std::max(hi[2], z);
    }
  }
  if (hi[0] < 0) {  // obstacles only: all 0
    std::fill(out.begin(), out.end(), 0.0);
    return;
  }
  // The box grown by one cell (exact: see the 2-D path), and 0 outside it.
  const int n_axis[3] = {nx, ny, nz};
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, lo[a] - 1);
    hi[a] = std::min(n_axis[a] - 1, hi[a] + 1);
  }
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
        line[x] = d * d;
      }
    }
  }
  // y lines with the parabola envelope, in blocks of consecutive x (contiguous gathers).
  LineTransform transform;
  constexpr int kBlock = 16;
  const int n_max = std::max(bx, by);
  std::vector<double> f(static_cast<std::size_t>(n_max) * kBlock),
      d(static_cast<std::size_t>(n_max));
  for (int z = 0; z < bz; ++z) {
    float* plane = g + z * gz;
    for (int a0 = 0; a0 < bx; a0 += kBlock) {
      const int w = std::min(kBlock, bx - a0);
      for (int q = 0; q < by; ++q) {
        const float* src = plane + q * gy + a0;
        for (int a = 0; a < w; ++a) f[static_cast<std::size_t>(a) * by + q] = src[a];
      }
      for (int a = 0; a < w; ++a) {
        double* fa = f.data() + static_cast<std::size_t>(a) * by;
        transform.Run(fa, d.data(), by);
        std::copy(d.begin(), d.begin() + by, fa);
      }
      for (int q = 0; q < by; ++q) {
        float* dst = plane + q * gy + a0;
        for (int a = 0; a < w; ++a)
          dst[a] = static_cast<float>(f[static_cast<std::size_t>(a) * by + q]);
      }
    }
  }
  // x lines, into the output.
  for (int z = 0; z < bz; ++z) {
    for (int y = 0; y < by; ++y) {
      const float* src = g + z * gz + y * gy;
      for (int x = 0; x < bx; ++x) f[static_cast<std::size_t>(x)] = src[x];
      double* o =
          out.data() + (static_cast<std::size_t>(z + lo[2]) * ny + (y + lo[1])) * nx + lo[0];
      transform.Run(f.data(), o, bx);
    }
  }
  if (box_out != nullptr) {
    for (int a = 0; a < 3; ++a) {
      box_out->lo[a] = lo[a];
      box_out->hi[a] = hi[a];
    }
  }
}

}  // namespace

void SquaredDistanceTransformCells(const OccupancyGrid& grid, bool unknown_is_occupied,
                                   std::vector<double>* out_ptr, TransformBox* box_out) {
  const int nx = grid.size().x(), ny = grid.size().y(), nz = grid.size().z();
  const std::vector<std::int8_t>& data = grid.data();
  std::vector<double>& out = *out_ptr;
  out.resize(data.size());
  if (box_out != nullptr) *box_out = TransformBox{};
  if (data.empty()) return;
  if (grid.dim() == 3 && nz > 1)
    return SquaredTransform3d(grid, unknown_is_occupied, out_ptr, box_out);
  // 0 on obstacles, +inf elsewhere, and the bounding box of the non-obstacle cells. Per row:
  // the first and last non-obstacle cell on the bytes, then a fill or a branch-free select.
  int lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      const std::size_t row = (static_cast<std::size_t>(z) * ny + y) * nx;
      const std::int8_t* v = data.data() + row;
      double* o = out.data() + row;
      int first = 0;
      while (first < nx && IsObstacleValue(v[first], unknown_is_occupied)) ++first;
      if (first == nx) {
        std::fill(o, o + nx, 0.0);
        continue;
      }
      int last = nx - 1;
      while (IsObstacleValue(v[last], unknown_is_occupied)) --last;
      for (int x = 0; x < nx; ++x) o[x] = IsObstacleValue(v[x], unknown_is_occupied) ? 0.0 : kInf;
      lo[0] = std::min(lo[0], first);
      hi[0] = std::max(hi[0], last);
      lo[1] = std::min(lo[1], y);
      hi[1] = std::max(hi[1], y);
      lo[2] = std::min(lo[2], z);
      hi[2] = std::max(hi[2], z);
    }
  }
  if (hi[0] < 0) return;  // obstacles only: all 0
  // Every cell outside the box is an obstacle (distance 0). For a cell inside it, an obstacle
  // beyond the box is never nearer than the obstacle cell of the one-cell shell that lies between
  // (per axis that cell's index is between the two, or equal to the other's): so the transform
  // restricted to the box grown by one cell (clipped to the grid) is exact. With a fence (cells
  // outside the world's bounds occupied) that box is the flight volume, not the whole window.
  const int n_axis[3] = {nx, ny, nz};
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, lo[a] - 1);
    hi[a] = std::min(n_axis[a] - 1, hi[a] + 1);
  }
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
        line[q] = d * d;
      }
    }
  }
  // y and z lines with the parabola envelope. Lines are processed in blocks of consecutive x,
  // so the gathers and scatters read contiguous memory.
  LineTransform line;
  constexpr int kBlock = 16;
  const int max_n = std::max(ny, nz);
  std::vector<double> f(static_cast<std::size_t>(max_n) * kBlock), d(max_n);
  // Lines along an axis of the given stride over [q0, q1], one per x in [lo0, hi0] and per index
  // b in [b0, b1] of the remaining axis (stride2).
  auto pass = [&](int q0, int q1, std::int64_t stride, int b0, int b1, std::int64_t stride2) {
    const int n = q1 - q0 + 1;
    for (int b = b0; b <= b1; ++b) {
      for (int a0 = lo[0]; a0 <= hi[0]; a0 += kBlock) {
        const int w = std::min(kBlock, hi[0] + 1 - a0);
        double* base = out.data() + a0 + b * stride2 + q0 * stride;
        for (int q = 0; q < n; ++q) {
          const double* src = base + q * stride;
          for (int a = 0; a < w; ++a) f[static_cast<std::size_t>(a) * n + q] = src[a];
        }
        for (int a = 0; a < w; ++a) {
          double* fa = f.data() + static_cast<std::size_t>(a) * n;
          line.Run(fa, d.data(), n);
          std::copy(d.begin(), d.begin() + n, fa);
        }
        for (int q = 0; q < n; ++q) {
          double* dst = base + q * stride;
          for (int a = 0; a < w; ++a) dst[a] = f[static_cast<std::size_t>(a) * n + q];
        }
      }
    }
  };
  const std::int64_t sy = nx, sz = static_cast<std::int64_t>(nx) * ny;
  pass(lo[1], hi[1], sy, lo[2], hi[2], sz);
  if (grid.dim() == 3 && nz > 1) pass(lo[2], hi[2], sz, lo[1], hi[1], sy);
  if (box_out != nullptr) {
    for (int a = 0; a < 3; ++a) {
      box_out->lo[a] = lo[a];
      box_out->hi[a] = hi[a];
    }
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
