#include "planner/reachability.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <utility>
#include <vector>

namespace quadloop::planner {

namespace {

// Per-thread visit stamps: a cell is visited in the current query iff its stamp equals `query`.
struct ReachState {
  std::vector<std::uint32_t> stamp;
  std::uint32_t query = 0;
  std::vector<std::pair<int, std::int64_t>> heap;  // (cells to the box, index), min-heap
};

}  // namespace

bool GoalBoxReachable(const OccupancyGrid& grid, const Eigen::Vector3d& from_W,
                      const Eigen::Vector3d& goal_W, double tol) {
  const int dim = grid.dim();
  if (dim != 2 && dim != 3) return false;
  const Eigen::Vector3i& size = grid.size();
  // The goal cells: every cell meeting the box, grown by one per axis, clipped to the grid.
  int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int i = 0; i < dim; ++i) {
    const double a = (goal_W[i] - tol - grid.origin()[i]) / grid.resolution();
    const double b = (goal_W[i] + tol - grid.origin()[i]) / grid.resolution();
    if (!std::isfinite(a) || !std::isfinite(b)) return false;
    lo[i] = static_cast<int>(std::max(-1.0, std::floor(a) - 1.0));
    hi[i] = static_cast<int>(std::min(static_cast<double>(size[i]), std::floor(b) + 1.0));
    lo[i] = std::max(lo[i], 0);
    hi[i] = std::min(hi[i], size[i] - 1);
    if (lo[i] > hi[i]) return false;  // the box lies outside the grid
  }
  const Eigen::Vector3i c0 = grid.CellOf(from_W);
  auto to_box = [&](int x, int y, int z) {
    const int c[3] = {x, y, z};
    int d = 0;
    for (int i = 0; i < dim; ++i) d = std::max(d, std::max(lo[i] - c[i], c[i] - hi[i]));
    return std::max(d, 0);
  };
  thread_local ReachState st;
  const std::size_t n = static_cast<std::size_t>(grid.num_cells());
  if (st.stamp.size() != n) {
    st.stamp.assign(n, 0);
    st.query = 0;
  }
  if (++st.query == 0) {  // wrapped: clear the stamps once every 2^32 queries
    std::fill(st.stamp.begin(), st.stamp.end(), 0);
    st.query = 1;
  }
  const std::vector<std::int8_t>& data = grid.data();
  const std::int64_t sx = size.x(), sxy = static_cast<std::int64_t>(size.x()) * size.y();
  const int nz = dim == 3 ? 1 : 0;
  auto& heap = st.heap;
  heap.clear();
  auto cmp = [](const std::pair<int, std::int64_t>& a, const std::pair<int, std::int64_t>& b) {
    return a.first > b.first || (a.first == b.first && a.second > b.second);
  };
  auto visit = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= size.x() || y >= size.y() || z >= size.z()) return;
    const std::int64_t idx = x + y * sx + z * sxy;
    std::uint32_t& s = st.stamp[static_cast<std::size_t>(idx)];
    if (s == st.query) return;
    s = st.query;
    if (data[static_cast<std::size_t>(idx)] != kFree) return;
    heap.emplace_back(to_box(x, y, z), idx);
    std::push_heap(heap.begin(), heap.end(), cmp);
  };
  for (int dz = -nz; dz <= nz; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) visit(c0.x() + dx, c0.y() + dy, c0.z() + dz);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), cmp);
    const auto [d, idx] = heap.back();
    heap.pop_back();
    if (d == 0) return true;
    const int z = static_cast<int>(idx / sxy);
    const int y = static_cast<int>((idx - z * sxy) / sx);
    const int x = static_cast<int>(idx - z * sxy - y * sx);
    for (int dz = -nz; dz <= nz; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx != 0 || dy != 0 || dz != 0) visit(x + dx, y + dy, z + dz);
        }
  }
  return false;
}

}  // namespace quadloop::planner
