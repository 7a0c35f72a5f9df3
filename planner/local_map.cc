#include "planner/local_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace quadloop::planner {

LocalMap::LocalMap(int dim, double resolution_m, double window_size_m, double height_m,
                   double z_center_m, const Eigen::Vector3d& center_W)
    : z_center_m_(z_center_m) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("LocalMap: dim must be 2 or 3");
  if (!(resolution_m > 0.0) || !(window_size_m > resolution_m) || !(height_m > 0.0)) {
    throw std::invalid_argument("LocalMap: resolution, window size and height must be positive");
  }
  const int n = static_cast<int>(std::ceil(window_size_m / resolution_m));
  const int nz = dim == 3 ? static_cast<int>(std::ceil(height_m / resolution_m)) : 1;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  origin.z() = dim == 3 ? z_center_m - 0.5 * nz * resolution_m : z_center_m;
  grid_ = OccupancyGrid(dim, origin, Eigen::Vector3i(n, n, nz), resolution_m, kUnknown);
  Recenter(center_W);
}

Eigen::Vector3d LocalMap::center() const {
  Eigen::Vector3d c = grid_.origin() + 0.5 * grid_.resolution() * grid_.size().cast<double>();
  if (grid_.dim() == 2) c.z() = z_center_m_;
  return c;
}

void LocalMap::KeepZWithin(double lo_m, double hi_m) {
  if (!std::isfinite(lo_m) || !std::isfinite(hi_m) || lo_m > hi_m) {
    throw std::invalid_argument("LocalMap::KeepZWithin: need finite lo <= hi");
  }
  z_lo_m_ = lo_m;
  z_hi_m_ = hi_m;
}

double LocalMap::CenterZFor(double z) const {
  const double half = 0.5 * grid_.size().z() * grid_.resolution();
  if (z_hi_m_ - z_lo_m_ < 2.0 * half) return 0.5 * (z_lo_m_ + z_hi_m_);
  return std::clamp(z, z_lo_m_ + half, z_hi_m_ - half);
}

bool LocalMap::Follow(const Eigen::Vector3d& p_W) {
  const bool far = WouldMove(p_W);
  if (far) Recenter(p_W);
  return far;
}

bool LocalMap::WouldMove(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3d d = p_W - center();
  if (grid_.dim() == 3) d.z() = CenterZFor(p_W.z()) - center().z();
  const double r = grid_.resolution();
  const double quarter = 0.25 * grid_.size().x() * r;
  // In z a quarter of the height, or less where KeepZWithin leaves the window less room to move
  // (then it still moves in steps of at least a cell).
  const double height = grid_.size().z() * r;
  const double room = 0.5 * (z_hi_m_ - z_lo_m_ - height);
  const double quarter_z = std::min(0.25 * height, std::max(r, room));
  return std::abs(d.x()) > quarter || std::abs(d.y()) > quarter ||
         (grid_.dim() == 3 && std::abs(d.z()) > quarter_z);
}

void LocalMap::Recenter(const Eigen::Vector3d& p_W) {
  const double r = grid_.resolution();
  const Eigen::Vector3i size = grid_.size();
  // New origin on the lattice of cell corners: origin = k r, so old and new cells coincide.
  Eigen::Vector3d origin = grid_.origin();
  Eigen::Vector3d c = p_W;
  if (grid_.dim() == 3) c.z() = CenterZFor(p_W.z());
  for (int a = 0; a < grid_.dim(); ++a) {
    origin[a] = std::round((c[a] - 0.5 * size[a] * r) / r) * r;
  }
  if (grid_.dim() == 2) origin.z() = grid_.origin().z();
  const Eigen::Vector3i shift = ((origin - grid_.origin()) / r).array().round().cast<int>();
  if (shift.isZero()) {
    return;
  }
  OccupancyGrid next(grid_.dim(), origin, size, r, kUnknown);
  const std::vector<std::int8_t>& old = grid_.data();
  std::vector<std::int8_t>& out = next.mutable_data();
  for (int z = 0; z < size.z(); ++z) {
    const int oz = z + shift.z();
    if (oz < 0 || oz >= size.z()) continue;
    for (int y = 0; y < size.y(); ++y) {
      const int oy = y + shift.y();
      if (oy < 0 || oy >= size.y()) continue;
      const int x0 = std::max(0, -shift.x()), x1 = std::min(size.x(), size.x() - shift.x());
      if (x0 >= x1) continue;
      const long dst = x0 + static_cast<long>(size.x()) * (y + static_cast<long>(size.y()) * z);
      const long src =
          dst + shift.x() +
          static_cast<long>(size.x()) * (shift.y() + static_cast<long>(size.y()) * shift.z());
      std::copy(old.begin() + src, old.begin() + src + (x1 - x0), out.begin() + dst);
    }
  }
  grid_ = std::move(next);
}

void LocalMap::Insert(const Eigen::Vector3d& from_W, const std::vector<ScanRay>& rays,
                      FreeRays free_rays, std::vector<ScanRay>* skipped) {
  InsertScan(&grid_, from_W, rays, free_rays, skipped);
}

long LocalMap::MarkOutsideOccupied(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W) {
  const OccupancyGrid& g = grid_;
  const double r = g.resolution();
  constexpr double kSlack = 1e-9;
  // Per axis, the index range [first, last] of cells whose [min, min + r] lies in [lo, hi].
  Eigen::Vector3i first = Eigen::Vector3i::Zero(), last = Eigen::Vector3i::Zero();
  for (int a = 0; a < g.dim(); ++a) {
    const double f = std::ceil((lo_W[a] - g.origin()[a]) / r - kSlack);
    const double l = std::floor((hi_W[a] - g.origin()[a]) / r + kSlack) - 1.0;
    // Clamped in double first: the box may lie far outside the window.
    first[a] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(g.size()[a])));
    last[a] = static_cast<int>(std::clamp(l, -1.0, static_cast<double>(g.size()[a] - 1)));
  }
  // Row spans on the raw cells (a branch-free loop the compiler vectorises): at every scan this
  // rewrites the cells outside the bounds, most of a 3-D window.
  long changed = 0;
  std::int8_t* cells = grid_.mutable_data().data();
  const int nx = g.size().x(), ny = g.size().y();
  auto occupy = [&](std::int8_t* row, int x0, int x1) {
    long n = 0;
    for (int x = x0; x < x1; ++x) {
      n += row[x] != kOccupied;
      row[x] = kOccupied;
    }
    changed += n;
  };
  for (int z = 0; z < g.size().z(); ++z) {
    const bool z_out = g.dim() == 3 && (z < first.z() || z > last.z());
    for (int y = 0; y < ny; ++y) {
      std::int8_t* row = cells + (static_cast<std::int64_t>(z) * ny + y) * nx;
      if (z_out || y < first.y() || y > last.y()) {
        occupy(row, 0, nx);
        continue;
      }
      occupy(row, 0, std::min(first.x(), nx));
      occupy(row, std::max(last.x() + 1, 0), nx);
    }
  }
  return changed;
}

long LocalMap::MarkBodyFree(const Eigen::Vector3d& p_W, const std::vector<BodyPart>& parts) {
  const OccupancyGrid& g = grid_;
  const double r = g.resolution();
  const int dim = g.dim();
  long changed = 0;
  for (const BodyPart& part : parts) {
    const Eigen::Vector3d c = p_W + part.offset_m;
    const Eigen::Vector3d h = part.half_extents_m.cwiseMax(0.0);
    // 2-D: the slice's cells intersect the part iff the slice height is within its z range.
    if (dim == 2 && std::abs(g.origin().z() - c.z()) > h.z()) continue;
    Eigen::Vector3i lo = Eigen::Vector3i::Zero(), hi = Eigen::Vector3i::Zero();
    bool inside = true;
    for (int a = 0; a < dim; ++a) {
      const double half = a < 2 && part.round ? h.x() : h[a];
      lo[a] = std::max(0, static_cast<int>(std::floor((c[a] - half - g.origin()[a]) / r)));
      hi[a] = std::min(g.size()[a] - 1,
                       static_cast<int>(std::floor((c[a] + half - g.origin()[a]) / r)));
      inside = inside && lo[a] <= hi[a];
    }
    if (!inside) continue;
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i cell(x, y, z);
          if (part.round) {
            // Nearest point of the cell's x-y square to the axis.
            double d2 = 0.0;
            for (int a = 0; a < 2; ++a) {
              const double cmin = g.origin()[a] + cell[a] * r;
              const double q = std::clamp(c[a], cmin, cmin + r);
              d2 += (q - c[a]) * (q - c[a]);
            }
            if (d2 > h.x() * h.x()) continue;
          }
          if (grid_.At(cell) == kUnknown) {
            grid_.Set(cell, kFree);
            ++changed;
          }
        }
      }
    }
  }
  return changed;
}

long LocalMap::KnownCells() const {
  long n = 0;
  for (std::int8_t v : grid_.data()) n += v != kUnknown;
  return n;
}

}  // namespace quadloop::planner
