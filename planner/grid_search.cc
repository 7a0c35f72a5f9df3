#include "planner/grid_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include "planner/scan_insertion.h"

namespace quadloop::planner {
namespace {

struct Neighbour {
  Eigen::Vector3i d;
  std::int64_t offset;                // index difference
  double cost;                        // cells
  std::vector<std::int64_t> corners;  // index differences of the cells a diagonal move cuts
};

// Exact shortest distance, in cells, between cells differing by (dx, dy, dz) on an empty grid.
double FreeSpaceDistance(Eigen::Vector3i diff, int connectivity) {
  diff = diff.cwiseAbs();
  if (connectivity == 4 || connectivity == 6) return diff.sum();
  std::sort(diff.data(), diff.data() + 3);  // ascending: diff[0] <= diff[1] <= diff[2]
  constexpr double kS2 = 1.4142135623730951, kS3 = 1.7320508075688772;
  if (connectivity == 8) return kS2 * diff[1] + (diff[2] - diff[1]) + diff[0];  // diff[0] = 0
  return kS3 * diff[0] + kS2 * (diff[1] - diff[0]) + (diff[2] - diff[1]);
}

// Moves of the neighbourhood `conn` on grid g (dz = 0 on a 2-D grid), with the cells each
// diagonal move cuts (proper non-empty subsets of its moved axes), sorted and unique.
std::vector<Neighbour> MakeNeighbours(const OccupancyGrid& g, int conn) {
  std::vector<Neighbour> nbrs;
  const int zr = g.dim() == 3 ? 1 : 0;
  for (int dz = -zr; dz <= zr; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int moved = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (moved == 0 || ((conn == 4 || conn == 6) && moved > 1)) continue;
        const Eigen::Vector3i d(dx, dy, dz);
        Neighbour nb{d, g.Index(d), std::sqrt(static_cast<double>(moved)), {}};
        for (int mask = 1; mask < 7; ++mask) {
          Eigen::Vector3i sub = Eigen::Vector3i::Zero();
          for (int i = 0; i < 3; ++i) {
            if ((mask >> i) & 1) sub[i] = d[i];
          }
          const int sub_moved = sub.cwiseAbs().sum();
          if (sub_moved > 0 && sub_moved < moved) {
            nb.corners.push_back(g.Index(sub));
          }
        }
        std::sort(nb.corners.begin(), nb.corners.end());
        nb.corners.erase(std::unique(nb.corners.begin(), nb.corners.end()), nb.corners.end());
        nbrs.push_back(std::move(nb));
      }
    }
  }
  return nbrs;
}

// kSuccess if both end cells are free (in bounds and not inflated), else which one is not.
PlanStatus EndpointStatus(const PlanningMap& map, const Eigen::Vector3i& start,
                          const Eigen::Vector3i& goal) {
  if (!map.IsFreeCell(start)) return PlanStatus::kInvalidStart;
  if (!map.IsFreeCell(goal)) return PlanStatus::kInvalidGoal;
  return PlanStatus::kSuccess;
}

// Per-cell cost, parent and closed flag of A* queries, kept between the queries of one thread:
// a cell's entries are valid only if its stamp is the query's, so a query initialises only the
// cells it reaches (a fresh window-sized set per query cost more than the search in 3-D: page
// faults and zero fills of 40 MB).
struct GridAStarCellState {
  std::vector<double> cost;  // cells, from the start
  std::vector<std::int64_t> parent;
  std::vector<std::uint32_t> stamp;  // query of the entries; odd: open or reached, +1: closed
  std::uint32_t query = 0;           // current query's stamp (odd)

  void Begin(std::size_t n) {
    if (stamp.size() != n || query >= 0xfffffff0u) {
      cost.assign(n, 0.0);
      parent.assign(n, -1);
      stamp.assign(n, 0u);
      query = 1;
    } else {
      query += 2;
    }
  }
  double Cost(std::int64_t i) const {
    return stamp[i] - query <= 1u ? cost[i] : std::numeric_limits<double>::infinity();
  }
  bool Closed(std::int64_t i) const { return stamp[i] == query + 1; }
  void Reach(std::int64_t i, double c, std::int64_t p) {
    cost[i] = c;
    parent[i] = p;
    stamp[i] = query;
  }
  void Close(std::int64_t i) { stamp[i] = query + 1; }
};

GridAStarCellState& ThreadCellState() {
  thread_local GridAStarCellState state;
  return state;
}

// One A* query on a grid: the open list and the per-cell state.
class GridAStarQuery {
 public:
  GridAStarQuery(const OccupancyGrid& g, int conn, const Eigen::Vector3i& goal,
                 const OccupancyGrid* raw = nullptr, double unknown_factor = 1.0)
      : g_(g),
        raw_(raw),
        unknown_factor_(unknown_factor),
        conn_(conn),
        goal_(goal),
        goal_idx_(g.Index(goal)),
        size_(g.size()),
        nbrs_(MakeNeighbours(g, conn)),
        cells_(ThreadCellState()) {
    cells_.Begin(static_cast<std::size_t>(g.num_cells()));
  }

  // Expands from `start` until the goal cell is taken off the open list (kSuccess), the budget
  // (< 0: none) is spent (kBudgetExhausted) or the open list is empty (kNoPath).
  PlanStatus Run(const Eigen::Vector3i& start, std::int64_t max_expansions,
                 std::int64_t* expanded) {
    const std::int64_t s = g_.Index(start);
    cells_.Reach(s, 0.0, -1);
    open_.push({Heuristic(start), Heuristic(start), s});
    while (!open_.empty()) {
      const Entry e = open_.top();
      open_.pop();
      if (cells_.Closed(e.idx)) continue;
      cells_.Close(e.idx);
      ++*expanded;
      if (e.idx == goal_idx_) return PlanStatus::kSuccess;
      if (max_expansions >= 0 && *expanded >= max_expansions) {
        return PlanStatus::kBudgetExhausted;
      }
      Expand(e.idx);
    }
    return PlanStatus::kNoPath;
  }

  // The cells from start to goal, their centres and the path length (after Run's kSuccess).
  void TracePath(GridPath* out) const {
    for (std::int64_t i = goal_idx_; i >= 0; i = cells_.parent[i]) {
      out->cells.push_back(g_.CellOfIndex(i));
    }
    std::reverse(out->cells.begin(), out->cells.end());
    for (const Eigen::Vector3i& c : out->cells) out->points_W.push_back(g_.CenterOf(c));
    if (raw_ == nullptr) {
      out->length_m = cells_.Cost(goal_idx_) * g_.resolution();
      return;
    }
    double cells = 0.0;
    for (std::size_t i = 1; i < out->cells.size(); ++i) {
      cells += (out->cells[i] - out->cells[i - 1]).cast<double>().norm();
    }
    out->length_m = cells * g_.resolution();
  }

 private:
  struct Entry {
    double f, h;
    std::int64_t idx;
    // Min-heap on f; ties broken toward smaller h (deeper nodes), which expands fewer nodes.
    bool operator<(const Entry& o) const { return f != o.f ? f > o.f : h > o.h; }
  };

  double Heuristic(const Eigen::Vector3i& c) const { return FreeSpaceDistance(goal_ - c, conn_); }

  // Relaxes the free, open neighbours of cell idx reached without cutting a corner.
  void Expand(std::int64_t idx) {
    const std::vector<std::int8_t>& occ = g_.data();
    const Eigen::Vector3i& size = size_;
    const Eigen::Vector3i c = g_.CellOfIndex(idx);
    // Away from the border every neighbour is in bounds: the bounds test is skipped.
    const bool interior = c.x() > 0 && c.y() > 0 && c.x() < size.x() - 1 && c.y() < size.y() - 1 &&
                          (g_.dim() != 3 || (c.z() > 0 && c.z() < size.z() - 1));
    for (const Neighbour& nb : nbrs_) {
      if (!interior && !g_.InBounds(c + nb.d)) continue;
      const std::int64_t j = idx + nb.offset;
      if (occ[j] != kFree || cells_.Closed(j)) continue;
      bool cuts_corner = false;
      for (std::int64_t off : nb.corners) cuts_corner = cuts_corner || occ[idx + off] != kFree;
      if (cuts_corner) continue;
      const double step =
          raw_ != nullptr && raw_->data()[j] == kUnknown ? unknown_factor_ * nb.cost : nb.cost;
      const double cj = cells_.cost[idx] + step;  // idx is closed: its entry is this query's
      if (cj < cells_.Cost(j)) {
        cells_.Reach(j, cj, idx);
        const double h = Heuristic(c + nb.d);
        open_.push({cj + h, h, j});
      }
    }
  }

  const OccupancyGrid& g_;
  const OccupancyGrid* raw_;  // for unknown_factor_ (null: off)
  const double unknown_factor_;
  const int conn_;
  const Eigen::Vector3i goal_;
  const std::int64_t goal_idx_;
  const Eigen::Vector3i size_;
  const std::vector<Neighbour> nbrs_;
  GridAStarCellState& cells_;  // this thread's; one query at a time per thread
  std::priority_queue<Entry> open_;
};

}  // namespace

int EffectiveConnectivity(int connectivity, int dim) {
  if (connectivity != 4 && connectivity != 6 && connectivity != 8 && connectivity != 26) {
    throw std::invalid_argument("connectivity: " + std::to_string(connectivity) +
                                ": allowed 4, 8 (2-D), 6, 26 (3-D)");
  }
  if (dim == 2) return connectivity == 6 ? 4 : connectivity == 26 ? 8 : connectivity;
  return connectivity == 4 ? 6 : connectivity == 8 ? 26 : connectivity;
}

GridPath GridAStar(const PlanningMap& map, const Eigen::Vector3d& start_W,
                   const Eigen::Vector3d& goal_W, const GridSearchOptions& options) {
  return GridAStarCells(map, map.inflated.CellOf(start_W), map.inflated.CellOf(goal_W), options);
}

GridPath GridAStarCells(const PlanningMap& map, const Eigen::Vector3i& start,
                        const Eigen::Vector3i& goal, const GridSearchOptions& options) {
  GridPath out;
  const OccupancyGrid& g = map.inflated;
  // Checked first, so that a bad connectivity throws whatever the end points.
  const int conn = EffectiveConnectivity(options.connectivity, g.dim());
  out.status = EndpointStatus(map, start, goal);
  if (out.status != PlanStatus::kSuccess) return out;
  if (!(options.unknown_step_factor >= 1.0) || !std::isfinite(options.unknown_step_factor)) {
    throw std::invalid_argument(
        "unknown_step_factor: " + std::to_string(options.unknown_step_factor) + ": allowed >= 1");
  }
  const bool weighted = options.unknown_step_factor > 1.0;
  GridAStarQuery query(g, conn, goal, weighted ? &map.raw : nullptr, options.unknown_step_factor);
  out.status = query.Run(start, options.max_expansions, &out.expanded);
  // Cells, centres and length only for a path found.
  if (out.status == PlanStatus::kSuccess) query.TracePath(&out);
  return out;
}

bool SegmentIsFree(const PlanningMap& map, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) {
  const OccupancyGrid& g = map.inflated;
  if (!g.InBounds(g.CellOf(a_W)) || !g.InBounds(g.CellOf(b_W))) return false;
  for (const Eigen::Vector3i& c : RayCells(g, a_W, b_W, /*include_touched=*/true)) {
    if (g.At(c) != kFree) return false;
  }
  return true;
}

std::vector<Eigen::Vector3d> ShortcutPath(const PlanningMap& map,
                                          const std::vector<Eigen::Vector3d>& path_W) {
  if (path_W.size() <= 2) return path_W;
  std::vector<Eigen::Vector3d> out{path_W.front()};
  std::size_t anchor = 0;
  while (anchor + 1 < path_W.size()) {
    std::size_t j = anchor + 1;
    while (j + 1 < path_W.size() && SegmentIsFree(map, path_W[anchor], path_W[j + 1])) ++j;
    out.push_back(path_W[j]);
    anchor = j;
  }
  return out;
}

}  // namespace quadloop::planner
