// LocalMap (sliding window) and the fast InsertRay against the cell list of RayCells.
#include "planner/local_map.h"

#include <gtest/gtest.h>

#include <random>

#include "planner/scan_insertion.h"

namespace quadloop::planner {
namespace {

// InsertRay's reference semantics written on RayCells' list.
void InsertRayByList(OccupancyGrid* g, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     bool hit) {
  const std::vector<Eigen::Vector3i> cells = RayCells(*g, a, b);
  if (cells.empty()) return;
  const bool end_inside = g->InBounds(g->CellOf(b));
  const size_t n_free = hit && end_inside ? cells.size() - 1 : cells.size();
  for (size_t i = 0; i < n_free; ++i) {
    if (g->At(cells[i]) != kOccupied) g->Set(cells[i], kFree);
  }
  if (hit && end_inside) g->Set(cells.back(), kOccupied);
}

TEST(LocalMapTest, FastInsertRayEqualsTheCellListOnRandomRays) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 9.0);
  for (int dim : {2, 3}) {
    OccupancyGrid fast(dim, Eigen::Vector3d(0.05, -0.1, 0.0),
                       Eigen::Vector3i(40, 30, dim == 3 ? 20 : 1), 0.15, kUnknown);
    for (std::int8_t& v : fast.mutable_data()) v = (rng() % 10 == 0) ? kOccupied : kUnknown;
    OccupancyGrid slow = fast;
    for (int i = 0; i < 3000; ++i) {
      const Eigen::Vector3d a(u(rng), u(rng) * 0.6, dim == 3 ? u(rng) * 0.4 : 0.0);
      const Eigen::Vector3d b(u(rng), u(rng) * 0.6, dim == 3 ? u(rng) * 0.4 : 0.0);
      const bool hit = rng() % 2;
      InsertRay(&fast, a, b, hit);
      InsertRayByList(&slow, a, b, hit);
    }
    EXPECT_EQ(fast.data(), slow.data()) << "dim " << dim;
  }
}

// Rays between points of a lattice of half cells (resolution 0.25 m, origin 0, so grid
// coordinates are exact): the traversal meets exact ties between axes (edges and corners, diagonals
// along two and three axes) at almost every step, where only the tie rule decides the cells.
TEST(LocalMapTest, FastInsertRayEqualsTheCellListAtExactTies) {
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<int> h(-4, 36);  // half cells: -1 to 9 m, beyond the grid too
  for (int dim : {2, 3}) {
    OccupancyGrid fast(dim, Eigen::Vector3d::Zero(), Eigen::Vector3i(32, 24, dim == 3 ? 16 : 1),
                       0.25, kUnknown);
    for (std::int8_t& v : fast.mutable_data()) v = (rng() % 10 == 0) ? kOccupied : kUnknown;
    OccupancyGrid slow = fast;
    for (int i = 0; i < 4000; ++i) {
      Eigen::Vector3d a(0.125 * h(rng), 0.125 * h(rng), dim == 3 ? 0.125 * h(rng) : 0.0);
      Eigen::Vector3d b = a;
      // Half the rays along exact diagonals (equal steps on two or three axes).
      if (i % 2 == 0) {
        const double k = 0.125 * h(rng);
        for (int ax = 0; ax < dim; ++ax) b[ax] += (rng() % 3 == 0 ? 0.0 : 1.0) * k;
      } else {
        b = Eigen::Vector3d(0.125 * h(rng), 0.125 * h(rng), dim == 3 ? 0.125 * h(rng) : 0.0);
      }
      const bool hit = rng() % 2;
      InsertRay(&fast, a, b, hit);
      InsertRayByList(&slow, a, b, hit);
    }
    EXPECT_EQ(fast.data(), slow.data()) << "dim " << dim;
  }
}

TEST(LocalMapTest, RecenterKeepsTheOverlapAndShiftsByWholeCells) {
  LocalMap map(2, 0.1, 4.0, 2.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
  const Eigen::Vector3d obstacle(0.55, 0.35, 1.5);
  map.Insert(Eigen::Vector3d(0, 0, 1.5), {ScanRay{obstacle, true}});
  ASSERT_EQ(map.grid().At(map.grid().CellOf(obstacle)), kOccupied);
  const long known = map.KnownCells();
  EXPECT_GT(known, 3);
  // Move 1.2 m: less than a quarter of 4 m is not enough to shift...
  EXPECT_FALSE(map.Follow(Eigen::Vector3d(0.9, 0, 1.5)));
  // ... 1.2 m is; the obstacle keeps its world cell and value.
  EXPECT_TRUE(map.Follow(Eigen::Vector3d(1.2, 0.0, 1.5)));
  EXPECT_NEAR(map.center().x(), 1.2, 0.051);
  EXPECT_EQ(map.grid().At(map.grid().CellOf(obstacle)), kOccupied);
  EXPECT_EQ(map.KnownCells(), known);
  // Far away everything known leaves the window.
  map.Recenter(Eigen::Vector3d(50, 50, 1.5));
  EXPECT_EQ(map.KnownCells(), 0);
  // Origins stay on the lattice of the resolution.
  const double r = map.grid().resolution();
  EXPECT_NEAR(std::remainder(map.grid().origin().x(), r), 0.0, 1e-9);
}

}  // namespace
}  // namespace quadloop::planner
