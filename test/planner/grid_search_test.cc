// Grid A* and shortcutting (planner/grid_search.h) against brute-force Dijkstra.
#include "planner/grid_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include "planner/scan_insertion.h"

namespace quadloop::planner {
namespace {

PlanningMap RandomMap(int dim, const Eigen::Vector3i& size, double p_occ, std::uint64_t seed) {
  OccupancyGrid g(dim, Eigen::Vector3d(-1.0, 0.5, 0.0), size, 0.2);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& v : g.mutable_data()) v = u(rng) < p_occ ? kOccupied : kFree;
  return BuildPlanningMap(g, 0.0, false);
}

// Dijkstra by repeated relaxation (Bellman-Ford style, obviously correct), in metres.
std::vector<double> BruteForceDistances(const PlanningMap& map, const Eigen::Vector3i& start,
                                        int conn) {
  const OccupancyGrid& g = map.inflated;
  std::vector<double> d(g.num_cells(), std::numeric_limits<double>::infinity());
  d[g.Index(start)] = 0.0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::int64_t i = 0; i < g.num_cells(); ++i) {
      if (g.data()[i] != kFree || !std::isfinite(d[i])) continue;
      const Eigen::Vector3i c = g.CellOfIndex(i);
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3i step(dx, dy, dz);
            const int moved = step.cwiseAbs().sum();
            if (moved == 0 || (g.dim() == 2 && dz != 0)) continue;
            if ((conn == 4 || conn == 6) && moved > 1) continue;
            const Eigen::Vector3i n = c + step;
            if (!g.InBounds(n) || g.At(n) != kFree) continue;
            // No corner cutting: every cell of the move's bounding box must be free.
            bool box_free = true;
            for (int bz = std::min(0, dz); bz <= std::max(0, dz); ++bz) {
              for (int by = std::min(0, dy); by <= std::max(0, dy); ++by) {
                for (int bx = std::min(0, dx); bx <= std::max(0, dx); ++bx) {
                  box_free = box_free && g.At(c + Eigen::Vector3i(bx, by, bz)) == kFree;
                }
              }
            }
            if (!box_free) continue;
            const double nd = d[i] + std::sqrt(static_cast<double>(moved)) * g.resolution();
            if (nd < d[g.Index(n)] - 1e-12) {
              d[g.Index(n)] = nd;
              changed = true;
            }
          }
        }
      }
    }
  }
  return d;
}

TEST(GridSearchTest, AStarIsOptimalAgainstBruteForce) {
  std::mt19937_64 rng(42);
  int solved = 0, unsolvable = 0;
  for (int dim : {2, 3}) {
    for (int conn : dim == 2 ? std::vector<int>{4, 8} : std::vector<int>{6, 26}) {
      for (int trial = 0; trial < 25; ++trial) {
        const Eigen::Vector3i size =
            dim == 2 ? Eigen::Vector3i(18, 14, 1) : Eigen::Vector3i(8, 7, 6);
        const PlanningMap map = RandomMap(dim, size, dim == 2 ? 0.3 : 0.4, rng());
        const OccupancyGrid& g = map.inflated;
        std::vector<Eigen::Vector3i> free;
        for (std::int64_t i = 0; i < g.num_cells(); ++i) {
          if (g.data()[i] == kFree) free.push_back(g.CellOfIndex(i));
        }
        ASSERT_GE(free.size(), 2u);
        const Eigen::Vector3i s = free[rng() % free.size()], t = free[rng() % free.size()];
        const std::vector<double> d = BruteForceDistances(map, s, conn);
        GridSearchOptions options;
        options.connectivity = conn;
        const GridPath path = GridAStarCells(map, s, t, options);
        const double truth = d[g.Index(t)];
        if (!std::isfinite(truth)) {
          EXPECT_EQ(path.status, PlanStatus::kNoPath);
          ++unsolvable;
          continue;
        }
        ASSERT_TRUE(path) << "dim " << dim << " conn " << conn << " trial " << trial;
        ++solved;
        EXPECT_NEAR(path.length_m, truth, 1e-9);
        // The path is a chain of free neighbours from s to t whose length is length_m.
        ASSERT_EQ(path.cells.front(), s);
        ASSERT_EQ(path.cells.back(), t);
        ASSERT_EQ(path.cells.size(), path.points_W.size());
        double len = 0.0;
        for (std::size_t i = 0; i < path.cells.size(); ++i) {
          EXPECT_TRUE(map.IsFreeCell(path.cells[i]));
          EXPECT_EQ(path.points_W[i], g.CenterOf(path.cells[i]));
          if (i == 0) continue;
          const Eigen::Vector3i step = path.cells[i] - path.cells[i - 1];
          EXPECT_LE(step.cwiseAbs().maxCoeff(), 1);
          if (conn == 4 || conn == 6) {
            EXPECT_EQ(step.cwiseAbs().sum(), 1);
          }
          len += (path.points_W[i] - path.points_W[i - 1]).norm();
        }
        EXPECT_NEAR(len, path.length_m, 1e-9);
      }
    }
  }
  EXPECT_GT(solved, 60);
  EXPECT_GT(unsolvable, 0);  // the sample includes disconnected queries
}

TEST(GridSearchTest, InvalidEndsAndBudget) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(50, 50, 1), 0.1);
  for (int y = 0; y < 50; ++y) g.Set(Eigen::Vector3i(25, y, 0), kOccupied);  // full wall
  const PlanningMap map = BuildPlanningMap(g, 0.1, false);
  EXPECT_EQ(GridAStar(map, {2.55, 1, 0}, {4, 4, 0}).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(GridAStar(map, {-1, 1, 0}, {4, 4, 0}).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(GridAStar(map, {1, 1, 0}, {2.45, 4, 0}).status, PlanStatus::kInvalidGoal);
  const GridPath blocked = GridAStar(map, {1, 1, 0}, {4, 4, 0});
  EXPECT_EQ(blocked.status, PlanStatus::kNoPath);
  EXPECT_EQ(blocked.expanded, 24 * 50);  // every free cell left of the inflated wall
  GridSearchOptions budget;
  budget.max_expansions = 10;
  const GridPath cut = GridAStar(map, {1, 1, 0}, {2, 4, 0}, budget);
  EXPECT_EQ(cut.status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(cut.expanded, 10);
  EXPECT_THROW(EffectiveConnectivity(5, 2), std::invalid_argument);
  EXPECT_EQ(EffectiveConnectivity(26, 2), 8);
  EXPECT_EQ(EffectiveConnectivity(4, 3), 6);
}

// unknown_step_factor: a wall with two gaps, the nearer one behind unknown cells. Unweighted
// the path takes the near gap; with steps into unknown cells costing 3 times their length it
// takes the seen, longer way round (its length_m still the geometric length), and its cost
// is below the near path's (cost: length + 2 * length in unknown cells).
TEST(GridSearchTest, UnknownStepFactorPrefersSeenCells) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(40, 40, 1), 0.1);
  for (int y = 0; y < 40; ++y) {
    if ((y >= 18 && y <= 21) || (y >= 34 && y <= 37)) continue;  // gaps at y 1.8-2.2, 3.4-3.8
    g.Set(Eigen::Vector3i(20, y, 0), kOccupied);
  }
  for (int y = 12; y < 28; ++y)
    for (int x = 16; x < 25; ++x)
      if (g.At({x, y, 0}) == kFree) g.Set({x, y, 0}, kUnknown);  // around the near gap
  const PlanningMap map = BuildPlanningMap(g, 0.0, false);
  const Eigen::Vector3d a(0.55, 2.05, 0.0), b(3.95, 2.05, 0.0);
  const GridPath plain = GridAStar(map, a, b);
  ASSERT_TRUE(plain);
  GridSearchOptions weighted;
  weighted.unknown_step_factor = 3.0;
  const GridPath seen = GridAStar(map, a, b, weighted);
  ASSERT_TRUE(seen);
  auto max_y = [](const GridPath& p) {
    int m = 0;
    for (const Eigen::Vector3i& c : p.cells) m = std::max(m, c.y());
    return m;
  };
  EXPECT_LE(max_y(plain), 21);                     // through the near gap
  EXPECT_GE(max_y(seen), 34);                      // round by the far gap
  EXPECT_GT(seen.length_m, plain.length_m + 1.0);  // 4.56 m against 3.4 m
  // A path's length and its weighted cost (steps into unknown cells count 3 times), m.
  const auto length_and_cost = [&map](const GridPath& p) {
    double length = 0.0, cost = 0.0;
    for (std::size_t i = 1; i < p.cells.size(); ++i) {
      const double step = (p.cells[i] - p.cells[i - 1]).cast<double>().norm() * 0.1;
      length += step;
      cost += map.raw.At(p.cells[i]) == kUnknown ? 3.0 * step : step;
    }
    return std::make_pair(length, cost);
  };
  EXPECT_NEAR(seen.length_m, length_and_cost(seen).first, 1e-9);
  EXPECT_LT(length_and_cost(seen).second, length_and_cost(plain).second);
  weighted.unknown_step_factor = 0.5;
  EXPECT_THROW(GridAStar(map, a, b, weighted), std::invalid_argument);
}

TEST(GridSearchTest, ShortcutKeepsEndsAndOnlyFreeSegments) {
  std::mt19937_64 rng(9);
  int shortened = 0;
  for (int dim : {2, 3}) {
    for (int trial = 0; trial < 30; ++trial) {
      const Eigen::Vector3i size =
          dim == 2 ? Eigen::Vector3i(40, 30, 1) : Eigen::Vector3i(15, 15, 10);
      const PlanningMap map = RandomMap(dim, size, 0.15, rng());
      const OccupancyGrid& g = map.inflated;
      std::vector<Eigen::Vector3i> free;
      for (std::int64_t i = 0; i < g.num_cells(); ++i) {
        if (g.data()[i] == kFree) free.push_back(g.CellOfIndex(i));
      }
      GridSearchOptions options;
      options.connectivity = dim == 2 ? 8 : 26;
      const GridPath path =
          GridAStarCells(map, free[rng() % free.size()], free[rng() % free.size()], options);
      if (!path) continue;
      const std::vector<Eigen::Vector3d> sc = ShortcutPath(map, path.points_W);
      ASSERT_FALSE(sc.empty());
      EXPECT_EQ(sc.front(), path.points_W.front());
      EXPECT_EQ(sc.back(), path.points_W.back());
      // A subsequence of the input, whose segments are collision-free at every crossed cell.
      std::size_t k = 0;
      for (const Eigen::Vector3d& p : sc) {
        while (k < path.points_W.size() && path.points_W[k] != p) ++k;
        ASSERT_LT(k, path.points_W.size());
      }
      double len = 0.0;
      for (std::size_t i = 1; i < sc.size(); ++i) {
        EXPECT_TRUE(SegmentIsFree(map, sc[i - 1], sc[i]));
        for (const Eigen::Vector3i& c : RayCells(g, sc[i - 1], sc[i]))
          EXPECT_TRUE(map.IsFreeCell(c));
        // Dense sampling agrees.
        for (int s = 0; s <= 200; ++s)
          EXPECT_TRUE(map.IsFree(sc[i - 1] + (sc[i] - sc[i - 1]) * (s / 200.0)));
        len += (sc[i] - sc[i - 1]).norm();
      }
      EXPECT_LE(len, path.length_m + 1e-9);
      if (sc.size() < path.points_W.size()) ++shortened;
    }
  }
  EXPECT_GT(shortened, 10);
}

TEST(GridSearchTest, SegmentIsFreeDetectsThinWallAndBounds) {
  OccupancyGrid g(3, Eigen::Vector3d::Zero(), Eigen::Vector3i(20, 20, 20), 0.1);
  for (int y = 0; y < 20; ++y) {
    for (int z = 0; z < 20; ++z) g.Set(Eigen::Vector3i(10, y, z), kOccupied);
  }
  const PlanningMap map = BuildPlanningMap(g, 0.0, false);
  EXPECT_FALSE(SegmentIsFree(map, {0.55, 0.3, 0.3}, {1.55, 1.7, 1.9}));
  EXPECT_TRUE(SegmentIsFree(map, {0.05, 0.3, 0.3}, {0.95, 1.7, 1.9}));
  EXPECT_FALSE(SegmentIsFree(map, {0.05, 0.3, 0.3}, {0.95, 1.7, 2.1}));  // leaves the map
}

}  // namespace
}  // namespace quadloop::planner
