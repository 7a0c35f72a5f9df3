// OccupancyGrid geometry and ray insertion (planner/occupancy_grid.h, planner/scan_insertion.h).
#include "planner/occupancy_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>

#include "planner/scan_insertion.h"

namespace quadloop::planner {
namespace {

TEST(OccupancyGridTest, IndexAndCellRoundTrip3d) {
  const OccupancyGrid g(3, Eigen::Vector3d(-1.0, 2.0, 0.5), Eigen::Vector3i(7, 5, 3), 0.25);
  EXPECT_EQ(g.num_cells(), 7 * 5 * 3);
  for (std::int64_t i = 0; i < g.num_cells(); ++i) {
    const Eigen::Vector3i c = g.CellOfIndex(i);
    ASSERT_TRUE(g.InBounds(c));
    ASSERT_EQ(g.Index(c), i);
    ASSERT_EQ(c.x() + 7 * c.y() + 35 * c.z(), i);
    // The centre of a cell lies in that cell, half a cell from its min corner.
    ASSERT_EQ(g.CellOf(g.CenterOf(c)), c);
    const Eigen::Vector3d corner = g.origin() + c.cast<double>() * 0.25;
    ASSERT_TRUE((g.CenterOf(c) - corner - Eigen::Vector3d::Constant(0.125)).norm() < 1e-12);
  }
  EXPECT_EQ(g.CellOf(Eigen::Vector3d(-1.0, 2.0, 0.5)), Eigen::Vector3i(0, 0, 0));
  EXPECT_EQ(g.CellOf(Eigen::Vector3d(-1.01, 2.0, 0.5)), Eigen::Vector3i(-1, 0, 0));  // floor
  EXPECT_FALSE(g.InBounds(Eigen::Vector3i(7, 0, 0)));
  EXPECT_FALSE(g.InBounds(Eigen::Vector3i(0, 0, -1)));
}

TEST(OccupancyGridTest, TwoDimensionalIgnoresZ) {
  OccupancyGrid g(2, Eigen::Vector3d(0, -5, 0), Eigen::Vector3i(10, 4, 1), 0.5);
  EXPECT_EQ(g.dim(), 2);
  EXPECT_EQ(g.CellOf(Eigen::Vector3d(1.2, -4.1, 123.0)), Eigen::Vector3i(2, 1, 0));
  EXPECT_EQ(g.CenterOf(Eigen::Vector3i(2, 1, 0)), Eigen::Vector3d(1.25, -4.25, 0.0));
  g.Set(Eigen::Vector3i(2, 1, 0), kOccupied);
  EXPECT_EQ(g.At(g.CellOf(Eigen::Vector3d(1.2, -4.1, -7.0))), kOccupied);
}

TEST(OccupancyGridTest, OutOfBoundsIsOccupiedAndSetIgnored) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(3, 3, 1), 1.0, kUnknown);
  EXPECT_EQ(g.At(Eigen::Vector3i(1, 1, 0)), kUnknown);
  EXPECT_EQ(g.At(Eigen::Vector3i(3, 1, 0)), kOccupied);
  EXPECT_EQ(g.At(Eigen::Vector3i(-1, 1, 0)), kOccupied);
  g.Set(Eigen::Vector3i(5, 5, 0), kFree);  // must not write anywhere
  EXPECT_EQ(std::count(g.data().begin(), g.data().end(), kUnknown), 9);
  // Very far points map to (clamped) out-of-bounds cells instead of overflowing.
  EXPECT_FALSE(g.InBounds(g.CellOf(Eigen::Vector3d(1e30, -1e30, 0))));
  EXPECT_FALSE(g.InBounds(g.CellOf(Eigen::Vector3d(NAN, 0, 0))));
}

TEST(OccupancyGridTest, RejectsBadGeometry) {
  EXPECT_THROW(OccupancyGrid(4, Eigen::Vector3d::Zero(), Eigen::Vector3i(1, 1, 1), 1.0),
               std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(1, 1, 2), 1.0),
               std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(3, Eigen::Vector3d::Zero(), Eigen::Vector3i(1, 0, 2), 1.0),
               std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(3, Eigen::Vector3d::Zero(), Eigen::Vector3i(1, 1, 1), 0.0),
               std::invalid_argument);
}

// Brute-force reference for RayCells: every cell whose box the segment's interior crosses,
// found by dense sampling. Traversal must visit a superset of the densely sampled cells,
// face-connected, in order, starting and ending at the end cells.
TEST(ScanInsertionTest, RayCellsMatchDenseSampling) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 11.0);
  const OccupancyGrid g(3, Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 9, 8), 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const std::vector<Eigen::Vector3i> cells = RayCells(g, a, b);
    for (std::size_t i = 1; i < cells.size(); ++i) {
      ASSERT_EQ((cells[i] - cells[i - 1]).cwiseAbs().sum(), 1) << "trial " << trial;
    }
    for (const Eigen::Vector3i& c : cells) ASSERT_TRUE(g.InBounds(c));
    if (g.InBounds(g.CellOf(a))) {
      ASSERT_FALSE(cells.empty());
      EXPECT_EQ(cells.front(), g.CellOf(a));
    }
    if (g.InBounds(g.CellOf(b))) {
      ASSERT_FALSE(cells.empty());
      EXPECT_EQ(cells.back(), g.CellOf(b));
    }
    // Samples that fall clearly inside a cell (not within 1e-6 of a face) must be on the list.
    for (int k = 0; k <= 4000; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 4000.0);
      const Eigen::Vector3d frac = p - p.array().floor().matrix();
      if ((frac.array() < 1e-6).any() || (frac.array() > 1 - 1e-6).any()) continue;
      const Eigen::Vector3i c = g.CellOf(p);
      if (!g.InBounds(c)) continue;
      ASSERT_NE(std::find(cells.begin(), cells.end(), c), cells.end())
          << "trial " << trial << " missed cell " << c.transpose();
    }
    // A straight segment crosses at most |dx|+|dy|+|dz|+1 cells: no detours.
    if (g.InBounds(g.CellOf(a)) && g.InBounds(g.CellOf(b))) {
      EXPECT_EQ(static_cast<int>(cells.size()), (g.CellOf(b) - g.CellOf(a)).cwiseAbs().sum() + 1);
    }
  }
}

TEST(ScanInsertionTest, IncludeTouchedAddsCellsAtExactCorners) {
  const OccupancyGrid g(3, Eigen::Vector3d::Zero(), Eigen::Vector3i(4, 4, 4), 1.0);
  // Diagonal through the shared edge of (0,0,0) (1,0,0) (0,1,0) (1,1,0) at z = 0.5.
  const std::vector<Eigen::Vector3i> plain = RayCells(g, {0.5, 0.5, 0.5}, {1.5, 1.5, 0.5});
  const std::vector<Eigen::Vector3i> touched =
      RayCells(g, {0.5, 0.5, 0.5}, {1.5, 1.5, 0.5}, /*include_touched=*/true);
  EXPECT_EQ(plain.size(), 3u);
  EXPECT_EQ(touched.size(), 4u);
  for (const Eigen::Vector3i& c : {Eigen::Vector3i(1, 0, 0), Eigen::Vector3i(0, 1, 0)}) {
    EXPECT_NE(std::find(touched.begin(), touched.end(), c), touched.end());
  }
  // Through a vertex: all 8 cells around it.
  const std::vector<Eigen::Vector3i> vertex =
      RayCells(g, {0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}, /*include_touched=*/true);
  std::vector<Eigen::Vector3i> unique;
  for (const Eigen::Vector3i& c : vertex) {
    if (std::find(unique.begin(), unique.end(), c) == unique.end()) unique.push_back(c);
  }
  EXPECT_EQ(unique.size(), 8u);
  // Off the corner nothing changes.
  EXPECT_EQ(RayCells(g, {0.5, 0.5, 0.5}, {1.5, 1.7, 0.5}, true),
            RayCells(g, {0.5, 0.5, 0.5}, {1.5, 1.7, 0.5}, false));
}

TEST(ScanInsertionTest, HitMarksEndOccupiedAndPathFree) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 10, 1), 1.0, kUnknown);
  InsertRay(&g, Eigen::Vector3d(0.5, 0.5, 0), Eigen::Vector3d(6.5, 0.5, 0), true);
  for (int x = 0; x < 6; ++x) EXPECT_EQ(g.At(Eigen::Vector3i(x, 0, 0)), kFree) << x;
  EXPECT_EQ(g.At(Eigen::Vector3i(6, 0, 0)), kOccupied);
  EXPECT_EQ(g.At(Eigen::Vector3i(7, 0, 0)), kUnknown);
  EXPECT_EQ(g.At(Eigen::Vector3i(0, 1, 0)), kUnknown);
  // Occupied cells are kept by rays passing through them.
  InsertRay(&g, Eigen::Vector3d(0.5, 0.5, 0), Eigen::Vector3d(9.5, 0.5, 0), false);
  EXPECT_EQ(g.At(Eigen::Vector3i(6, 0, 0)), kOccupied);
  EXPECT_EQ(g.At(Eigen::Vector3i(9, 0, 0)), kFree);  // no-hit end cell is freed
}

TEST(ScanInsertionTest, OutOfGridPartsIgnored) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(5, 5, 1), 1.0, kUnknown);
  // Ray from outside through the grid to an end outside: the crossed cells become free, no hit.
  InsertRay(&g, Eigen::Vector3d(-3.0, 2.5, 0), Eigen::Vector3d(8.0, 2.5, 0), true);
  for (int x = 0; x < 5; ++x) EXPECT_EQ(g.At(Eigen::Vector3i(x, 2, 0)), kFree);
  EXPECT_EQ(std::count(g.data().begin(), g.data().end(), kOccupied), 0);
  // Ray that misses the grid entirely changes nothing.
  const std::vector<std::int8_t> before = g.data();
  InsertRay(&g, Eigen::Vector3d(-3.0, -1.0, 0), Eigen::Vector3d(8.0, -0.5, 0), true);
  EXPECT_EQ(g.data(), before);
}

TEST(ScanInsertionTest, ScanResultIndependentOfRayOrder) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 22.0);
  std::vector<ScanRay> rays;
  for (int i = 0; i < 200; ++i)
    rays.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)), i % 3 != 0});
  const Eigen::Vector3d from(10.2, 9.7, 3.3);
  OccupancyGrid a(3, Eigen::Vector3d::Zero(), Eigen::Vector3i(20, 20, 8), 1.0, kUnknown);
  OccupancyGrid b = a;
  InsertScan(&a, from, rays);
  std::shuffle(rays.begin(), rays.end(), rng);
  InsertScan(&b, from, rays);
  EXPECT_EQ(a.data(), b.data());
  EXPECT_GT(std::count(a.data().begin(), a.data().end(), kOccupied), 20);
  EXPECT_GT(std::count(a.data().begin(), a.data().end(), kFree), 200);
  // Every in-grid hit end is occupied.
  for (const ScanRay& r : rays) {
    if (r.hit && a.InBounds(a.CellOf(r.end_W))) {
      EXPECT_EQ(a.At(a.CellOf(r.end_W)), kOccupied);
    }
  }
}

// Sets n random cells of `grid` occupied or free (the cells of earlier scans).
void ScatterCells(OccupancyGrid* grid, int n, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3i c = Eigen::Vector3i::Zero();
    for (int a = 0; a < grid->dim(); ++a) c[a] = static_cast<int>(u(*rng) * grid->size()[a]);
    grid->Set(c, u(*rng) < 0.5 ? kOccupied : kFree);
  }
}

// The insertion policy written on RayCells' cell lists (its own stepping loop): every cell of a
// ray free unless occupied, and the ray's last cell occupied if it is a hit whose end lies in the
// grid.
OccupancyGrid InsertWithRayCells(OccupancyGrid grid, const Eigen::Vector3d& from,
                                 const std::vector<ScanRay>& rays) {
  for (const ScanRay& r : rays) {
    const std::vector<Eigen::Vector3i> cells = RayCells(grid, from, r.end_W);
    for (const Eigen::Vector3i& c : cells) {
      if (grid.At(c) != kOccupied) grid.Set(c, kFree);
    }
    if (r.hit && !cells.empty() && grid.InBounds(grid.CellOf(r.end_W))) {
      grid.Set(cells.back(), kOccupied);
    }
  }
  return grid;
}

// Inserts a scan four ways into copies of `grid`: by RayCells' lists, InsertRay per ray,
// InsertScan, and InsertScanOneRayAtATime. All must give the same cells. Adds to *changed the
// cells the scan changed.
void ExpectScanEqualsRayByRay(const OccupancyGrid& grid, const Eigen::Vector3d& from,
                              const std::vector<ScanRay>& rays, int trial, long* changed) {
  const OccupancyGrid reference = InsertWithRayCells(grid, from, rays);
  OccupancyGrid ray_by_ray = grid, scanned = grid, one_at_a_time = grid;
  for (const ScanRay& r : rays) InsertRay(&ray_by_ray, from, r.end_W, r.hit);
  InsertScan(&scanned, from, rays);
  InsertScanOneRayAtATime(&one_at_a_time, from, rays);
  EXPECT_EQ(ray_by_ray.data(), reference.data()) << "trial " << trial;
  EXPECT_EQ(scanned.data(), reference.data()) << "trial " << trial;
  EXPECT_EQ(one_at_a_time.data(), reference.data()) << "trial " << trial;
  for (std::size_t i = 0; i < grid.data().size(); ++i) {
    *changed += grid.data()[i] != scanned.data()[i];
  }
}

// InsertScan on 2-D grids steps four rays side by side (scan_insertion.cc), and its path without
// SSE2 sets each ray up on its own: both must mark exactly the cells of RayCells per ray: scans of
// 1081 rays from inside, on and outside the grid, with ends on cell boundaries, axis-parallel and
// diagonal rays, rays leaving the grid, zero-length and non-finite rays, on grids that already hold
// occupied and free cells.
TEST(ScanInsertionTest, TwoDimensionalScanEqualsRayByRay) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d origin(-12.0, -12.0, 1.0);
  long changed = 0;
  for (int trial = 0; trial < 60; ++trial) {
    OccupancyGrid grid(2, origin, Eigen::Vector3i(240, 200, 1), 0.1, kUnknown);
    ScatterCells(&grid, 2000, &rng);  // occupied and free cells of earlier scans
    Eigen::Vector3d from(-12.0 + 24.0 * u(rng), -12.0 + 20.0 * u(rng), 1.0);
    if (trial % 10 == 1) from.x() = 13.5;                       // outside the grid
    if (trial % 10 == 2) from = Eigen::Vector3d(0.3, -2.0, 1);  // on cell boundaries
    if (trial % 10 == 3) from.x() = -12.0;                      // on the grid's edge
    std::vector<ScanRay> rays;
    for (int i = 0; i < 1081; ++i) {
      const double angle = -2.356 + 4.712 * i / 1080.0 + 0.1 * trial;
      double range = 0.2 + 18.0 * u(rng);
      if (i % 7 == 0) range = std::round(range * 10.0) / 10.0;  // ends near cell boundaries
      Eigen::Vector3d end = from + range * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.3);
      if (i % 97 == 0) end = from + Eigen::Vector3d(range, 0.0, 0.0);    // along x
      if (i % 89 == 0) end = from + Eigen::Vector3d(0.0, -range, 0.0);   // along y
      if (i % 83 == 0) end = from + Eigen::Vector3d(range, range, 0.0);  // diagonal
      if (i % 211 == 0) end = from;                                      // zero length
      if (i % 307 == 0) end.x() = std::nan("");
      rays.push_back({end, u(rng) < 0.7});
    }
    ExpectScanEqualsRayByRay(grid, from, rays, trial, &changed);
    if (HasFailure()) break;
  }
  EXPECT_GT(changed, 100000);  // the scans did mark cells
}

// The same in 3-D (the VLP-16 scans of 3-D flight): 16 channels over +-15 deg, from inside, on
// and outside the grid, with ends near cell boundaries, axis-parallel and diagonal rays.
TEST(ScanInsertionTest, ThreeDimensionalScanEqualsRayByRay) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d origin(-6.0, -6.0, 0.0);
  long changed = 0;
  for (int trial = 0; trial < 12; ++trial) {
    OccupancyGrid grid(3, origin, Eigen::Vector3i(120, 100, 40), 0.1, kUnknown);
    ScatterCells(&grid, 20000, &rng);
    Eigen::Vector3d from(-6.0 + 12.0 * u(rng), -6.0 + 10.0 * u(rng), 4.0 * u(rng));
    if (trial % 4 == 1) from.z() = 4.5;                          // above the grid
    if (trial % 4 == 2) from = Eigen::Vector3d(0.3, -2.0, 1.2);  // on cell boundaries
    std::vector<ScanRay> rays;
    for (int ch = 0; ch < 16; ++ch) {
      const double el = (-15.0 + 2.0 * ch) * 3.14159265358979 / 180.0;
      for (int j = 0; j < 360; ++j) {
        const double az = j * 2.0 * 3.14159265358979 / 360.0 + 0.05 * trial;
        double range = 0.2 + 9.0 * u(rng);
        if (j % 7 == 0) range = std::round(range * 10.0) / 10.0;
        const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                  std::sin(el));
        Eigen::Vector3d end = from + range * dir;
        if (j % 97 == 0) end = from + Eigen::Vector3d(0.0, 0.0, -range);     // along z
        if (j % 89 == 0) end = from + Eigen::Vector3d(range, range, range);  // diagonal
        if (j % 83 == 0) end = from + Eigen::Vector3d(range, 0.0, 0.0);      // along x
        if (j % 211 == 0) end = from;                                        // zero length
        rays.push_back({end, u(rng) < 0.7});
      }
    }
    ExpectScanEqualsRayByRay(grid, from, rays, trial, &changed);
    if (HasFailure()) break;
  }
  EXPECT_GT(changed, 100000);
}

// FreeRays::kOnePerEndCell written on RayCells' lists: a ray frees its cells only if no earlier
// ray's last cell in the grid (RayCells' last: the end cell, or where the ray leaves the grid) is
// its own; a hit is marked either way. Sets *traced to the number of rays that freed cells.
OccupancyGrid InsertOnePerEndCellWithRayCells(OccupancyGrid grid, const Eigen::Vector3d& from,
                                              const std::vector<ScanRay>& rays, int* traced) {
  std::set<std::array<int, 3>> claimed;
  *traced = 0;
  for (const ScanRay& r : rays) {
    const std::vector<Eigen::Vector3i> cells = RayCells(grid, from, r.end_W);
    if (cells.empty()) continue;
    const Eigen::Vector3i& last = cells.back();
    if (claimed.insert({last.x(), last.y(), last.z()}).second) {
      ++*traced;
      for (const Eigen::Vector3i& c : cells) {
        if (grid.At(c) != kOccupied) grid.Set(c, kFree);
      }
    }
    if (r.hit && grid.InBounds(grid.CellOf(r.end_W))) grid.Set(last, kOccupied);
  }
  return grid;
}

// A scan of `rays` inserted with FreeRays::kOnePerEndCell (lanes and one ray at a time) gives the
// cells of the reference above; against FreeRays::kEveryBeam the same occupied cells, and free
// cells that are a subset of its free cells; its skipped rays inserted afterwards with
// kEveryBeam complete it to kEveryBeam's cells. Adds to the counters: rays, rays traced, and the
// free cells each rule added.
struct OnePerEndCellCounts {
  long rays = 0, traced = 0, free_every = 0, free_one = 0;
};
void ExpectOnePerEndCell(const OccupancyGrid& grid, const Eigen::Vector3d& from,
                         const std::vector<ScanRay>& rays, int trial, OnePerEndCellCounts* n) {
  int traced = 0, n_missing = 0;
  const OccupancyGrid reference = InsertOnePerEndCellWithRayCells(grid, from, rays, &traced);
  for (const ScanRay& r : rays) n_missing += RayCells(grid, from, r.end_W).empty();
  OccupancyGrid scanned = grid, one_at_a_time = grid, every = grid;
  std::vector<ScanRay> skipped, skipped_one_at_a_time;
  InsertScan(&scanned, from, rays, FreeRays::kOnePerEndCell, &skipped);
  InsertScanOneRayAtATime(&one_at_a_time, from, rays, FreeRays::kOnePerEndCell,
                          &skipped_one_at_a_time);
  InsertScan(&every, from, rays, FreeRays::kEveryBeam);
  EXPECT_EQ(scanned.data(), reference.data()) << "trial " << trial;
  EXPECT_EQ(one_at_a_time.data(), reference.data()) << "trial " << trial;
  // The skipped rays: every ray that was not traced; inserted afterwards, every beam's cells.
  EXPECT_EQ(static_cast<int>(skipped.size()), static_cast<int>(rays.size()) - traced - n_missing)
      << "trial " << trial;
  EXPECT_EQ(skipped.size(), skipped_one_at_a_time.size()) << "trial " << trial;
  OccupancyGrid completed = scanned;
  InsertScan(&completed, from, skipped, FreeRays::kEveryBeam);
  EXPECT_EQ(completed.data(), every.data()) << "trial " << trial;
  for (std::size_t i = 0; i < grid.data().size(); ++i) {
    const std::int8_t one = scanned.data()[i], all = every.data()[i];
    ASSERT_EQ(one == kOccupied, all == kOccupied) << "trial " << trial << " cell " << i;
    if (one == kFree) {
      ASSERT_EQ(all, kFree) << "trial " << trial << " cell " << i;
    }
    const bool was_free = grid.data()[i] == kFree;
    n->free_every += all == kFree && !was_free;
    n->free_one += one == kFree && !was_free;
  }
  n->rays += static_cast<long>(rays.size());
  n->traced += traced;
}

// Most beams share their last cell with an earlier one; the rays traced free nearly every cell.
void ExpectFewTracedNearlyAllFreed(const OnePerEndCellCounts& n) {
  EXPECT_LT(n.traced, n.rays / 2);
  EXPECT_GT(n.free_one, 100000);
  EXPECT_GT(n.free_one, 0.95 * n.free_every);
}

// Ranges of a scan in a room: the distance from `from` along `dir` to the nearest face of the box
// [lo, hi] (from inside it), capped at range_max (then a miss).
ScanRay RoomReturn(const Eigen::Vector3d& from, const Eigen::Vector3d& dir,
                   const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int nd, double range_max) {
  double t = range_max;
  for (int a = 0; a < nd; ++a) {
    if (dir[a] > 0) t = std::min(t, (hi[a] - from[a]) / dir[a]);
    if (dir[a] < 0) t = std::min(t, (lo[a] - from[a]) / dir[a]);
  }
  return {from + t * dir, t < range_max};
}

// Planar scans of 1081 beams over 270 deg in rooms (walls 1 to 9 m away, some beyond the grid,
// which leave it: misses), from cells' corners and anywhere, on grids that hold earlier cells:
// neighbouring beams end in one cell, and only the first of them frees cells.
TEST(ScanInsertionTest, OnePerEndCellTracesTheFirstRayOfEachLastCell2d) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d origin(-12.0, -12.0, 1.0);
  OnePerEndCellCounts n;
  for (int trial = 0; trial < 30; ++trial) {
    OccupancyGrid grid(2, origin, Eigen::Vector3i(240, 200, 1), 0.1, kUnknown);
    ScatterCells(&grid, 2000, &rng);
    Eigen::Vector3d from(-6.0 + 12.0 * u(rng), -6.0 + 8.0 * u(rng), 1.0);
    if (trial % 5 == 2) from = Eigen::Vector3d(0.3, -2.0, 1);  // on cell boundaries
    const Eigen::Vector3d lo = from - Eigen::Vector3d(1.0 + 8.0 * u(rng), 1.0 + 8.0 * u(rng), 1);
    Eigen::Vector3d hi = from + Eigen::Vector3d(1.0 + 8.0 * u(rng), 1.0 + 8.0 * u(rng), 1);
    if (trial % 3 == 0) hi.x() = 40.0;  // no wall inside the grid in +x
    std::vector<ScanRay> rays;
    for (int i = 0; i < 1081; ++i) {
      const double angle = -2.356 + 4.712 * i / 1080.0 + 0.1 * trial;
      const Eigen::Vector3d dir(std::cos(angle), std::sin(angle), 0.0);
      rays.push_back(RoomReturn(from, dir, lo, hi, 2, 30.0));
      if (i % 211 == 0) rays.back().end_W = from;  // zero length
      if (i % 307 == 0) rays.back().end_W.x() = std::nan("");
    }
    ExpectOnePerEndCell(grid, from, rays, trial, &n);
    if (HasFailure()) break;
  }
  ExpectFewTracedNearlyAllFreed(n);
}

// The same in 3-D: VLP-16-like scans (16 channels over +-15 deg, 0.4 deg in azimuth) in rooms
// with floor and ceiling, from inside and from cell boundaries.
TEST(ScanInsertionTest, OnePerEndCellTracesTheFirstRayOfEachLastCell3d) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d origin(-6.0, -6.0, 0.0);
  OnePerEndCellCounts n;
  for (int trial = 0; trial < 6; ++trial) {
    OccupancyGrid grid(3, origin, Eigen::Vector3i(120, 100, 40), 0.1, kUnknown);
    ScatterCells(&grid, 20000, &rng);
    Eigen::Vector3d from(-2.0 + 4.0 * u(rng), -2.0 + 3.0 * u(rng), 1.0 + 2.0 * u(rng));
    if (trial % 3 == 1) from = Eigen::Vector3d(0.3, -2.0, 1.2);  // on cell boundaries
    const Eigen::Vector3d lo(from.x() - 1.0 - 3.0 * u(rng), from.y() - 1.0 - 3.0 * u(rng), 0.05);
    const Eigen::Vector3d hi(from.x() + 1.0 + 6.0 * u(rng), from.y() + 1.0 + 3.0 * u(rng), 3.9);
    std::vector<ScanRay> rays;
    for (int ch = 0; ch < 16; ++ch) {
      const double el = (-15.0 + 2.0 * ch) * 3.14159265358979 / 180.0;
      for (int j = 0; j < 900; ++j) {
        const double az = j * 2.0 * 3.14159265358979 / 900.0 + 0.05 * trial;
        const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                  std::sin(el));
        rays.push_back(RoomReturn(from, dir, lo, hi, 3, 100.0));
      }
    }
    ExpectOnePerEndCell(grid, from, rays, trial, &n);
    if (HasFailure()) break;
  }
  ExpectFewTracedNearlyAllFreed(n);
}

// InsertScanBatch written on RayCells' lists: the scans newest first; every ray of the newest scan
// frees its cells and claims its last cell; a ray of an older scan frees its cells only if its
// last cell is not claimed yet (then claims it); hits are marked either way. Sets *traced.
OccupancyGrid InsertBatchWithRayCells(OccupancyGrid grid, const std::vector<SensorScan>& scans,
                                      long* traced) {
  std::set<std::array<int, 3>> claimed;
  *traced = 0;
  for (std::size_t k = scans.size(); k-- > 0;) {
    for (const ScanRay& r : scans[k].rays) {
      const std::vector<Eigen::Vector3i> cells = RayCells(grid, scans[k].from_W, r.end_W);
      if (cells.empty()) continue;
      const Eigen::Vector3i& last = cells.back();
      const bool fresh = claimed.insert({last.x(), last.y(), last.z()}).second;
      if (fresh || k + 1 == scans.size()) {
        ++*traced;
        for (const Eigen::Vector3i& c : cells) {
          if (grid.At(c) != kOccupied) grid.Set(c, kFree);
        }
      }
      if (r.hit && grid.InBounds(grid.CellOf(r.end_W))) grid.Set(last, kOccupied);
    }
  }
  return grid;
}

// A batch of scans taken along a path inserted at once: the cells of the reference above; the
// same occupied cells as every scan inserted with every beam, free cells between the newest
// scan's every-beam cells and every scan's; MarkHits marks exactly the occupied cells, and the
// batch on top of it gives the same cells, with the end cells MarkHits found or without. Adds
// rays, rays traced and rays that end outside the grid to the counters.
void ExpectBatch(const OccupancyGrid& grid, const std::vector<SensorScan>& scans, int trial,
                 long* rays, long* traced, long* outside) {
  long want_traced = 0;
  const OccupancyGrid reference = InsertBatchWithRayCells(grid, scans, &want_traced);
  OccupancyGrid batch = grid, newest = grid, every = grid, hits = grid;
  EXPECT_EQ(InsertScanBatch(&batch, scans, scans.size()), want_traced) << "trial " << trial;
  EXPECT_EQ(batch.data(), reference.data()) << "trial " << trial;
  InsertScan(&newest, scans.back().from_W, scans.back().rays, FreeRays::kEveryBeam);
  std::vector<SensorScan> with_ends = scans;  // the end cells as MarkHits finds them
  OccupancyGrid hits_too = grid;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const SensorScan& scan = scans[k];
    InsertScan(&every, scan.from_W, scan.rays, FreeRays::kEveryBeam);
    MarkHits(&hits, scan.from_W, scan.rays);
    MarkHits(&hits_too, scan.from_W, scan.rays, &with_ends[k].end_cells);
    ASSERT_EQ(with_ends[k].end_cells.size(), scan.rays.size());
    *rays += static_cast<long>(scan.rays.size());
  }
  EXPECT_EQ(hits_too.data(), hits.data()) << "trial " << trial;
  *traced += want_traced;
  long newest_free = 0;
  for (std::size_t i = 0; i < grid.data().size(); ++i) {
    const std::int8_t b = batch.data()[i];
    ASSERT_EQ(b == kOccupied, every.data()[i] == kOccupied) << "trial " << trial << " cell " << i;
    ASSERT_EQ(hits.data()[i] == kOccupied, b == kOccupied) << "trial " << trial << " cell " << i;
    if (hits.data()[i] != kOccupied) {
      ASSERT_EQ(hits.data()[i], grid.data()[i]) << "trial " << trial << " cell " << i;
    }
    if (b == kFree) {
      ASSERT_EQ(every.data()[i], kFree) << "trial " << trial << " cell " << i;
    }
    if (newest.data()[i] == kFree && b != kOccupied) {
      ASSERT_EQ(b, kFree) << "trial " << trial << " cell " << i;
      ++newest_free;
    }
  }
  EXPECT_GT(newest_free, 1000) << "trial " << trial;
  OccupancyGrid after_hits = hits, with_known_ends = hits;
  InsertScanBatch(&after_hits, scans, scans.size());
  EXPECT_EQ(after_hits.data(), batch.data()) << "trial " << trial;
  EXPECT_EQ(InsertScanBatch(&with_known_ends, with_ends, with_ends.size()), want_traced)
      << "trial " << trial;
  EXPECT_EQ(with_known_ends.data(), batch.data()) << "trial " << trial;
  for (const SensorScan& scan : with_ends) {
    for (long e : scan.end_cells) *outside += e < 0;
  }
  // n < scans.size(): only the first n scans.
  OccupancyGrid first_two = grid, first_two_ref = grid;
  InsertScanBatch(&first_two, scans, 2);
  const std::vector<SensorScan> two(scans.begin(), scans.begin() + 2);
  InsertScanBatch(&first_two_ref, two, two.size());
  EXPECT_EQ(first_two.data(), first_two_ref.data()) << "trial " << trial;
}

// Thirteen planar scans (a re-plan period at 40 Hz), 7.5 cm apart along a line, in rooms: the
// older scans' beams mostly end in cells the newer ones claimed.
TEST(ScanInsertionTest, BatchTracesTheNewestScanAndOnePerNewLastCell2d) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d origin(-12.0, -12.0, 1.0);
  long rays = 0, traced = 0, outside = 0;
  for (int trial = 0; trial < 8; ++trial) {
    OccupancyGrid grid(2, origin, Eigen::Vector3i(240, 200, 1), 0.1, kUnknown);
    ScatterCells(&grid, 2000, &rng);
    const Eigen::Vector3d start(-6.0 + 6.0 * u(rng), -4.0 + 4.0 * u(rng), 1.0);
    const double heading = 6.283 * u(rng);
    const Eigen::Vector3d step = 0.075 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0);
    const Eigen::Vector3d lo = start - Eigen::Vector3d(2.0 + 5.0 * u(rng), 2.0 + 5.0 * u(rng), 1);
    Eigen::Vector3d hi = start + Eigen::Vector3d(2.0 + 5.0 * u(rng), 2.0 + 5.0 * u(rng), 1);
    if (trial % 3 == 0) hi.x() = 40.0;  // no wall inside the grid in +x: rays leave the grid
    std::vector<SensorScan> scans(13);
    for (int k = 0; k < 13; ++k) {
      scans[k].from_W = start + k * step;
      for (int i = 0; i < 1081; ++i) {
        const double angle = -2.356 + 4.712 * i / 1080.0 + heading + 0.01 * k;
        const Eigen::Vector3d dir(std::cos(angle), std::sin(angle), 0.0);
        scans[k].rays.push_back(RoomReturn(scans[k].from_W, dir, lo, hi, 2, 30.0));
        if (i % 307 == 0) scans[k].rays.back().end_W.x() = std::nan("");
      }
    }
    ExpectBatch(grid, scans, trial, &rays, &traced, &outside);
    if (HasFailure()) break;
  }
  // The newest scan's 1081 rays and few more of the other 12 scans'.
  EXPECT_LT(traced, rays / 4);
  EXPECT_GT(traced, 8 * 1081);
  EXPECT_GT(outside, 1000);  // rays that leave the grid (the walls beyond it)
}

// Three VLP-16-like scans (a re-plan period at 10 Hz), 0.3 m apart, in rooms with floor and
// ceiling.
TEST(ScanInsertionTest, BatchTracesTheNewestScanAndOnePerNewLastCell3d) {
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d origin(-6.0, -6.0, 0.0);
  long rays = 0, traced = 0, outside = 0;
  for (int trial = 0; trial < 3; ++trial) {
    OccupancyGrid grid(3, origin, Eigen::Vector3i(120, 100, 40), 0.1, kUnknown);
    ScatterCells(&grid, 20000, &rng);
    const Eigen::Vector3d start(-2.0 + 2.0 * u(rng), -2.0 + 2.0 * u(rng), 1.0 + 2.0 * u(rng));
    const Eigen::Vector3d lo(start.x() - 1.0 - 3.0 * u(rng), start.y() - 1.0 - 3.0 * u(rng), 0.05);
    const Eigen::Vector3d hi(start.x() + 2.0 + 5.0 * u(rng), start.y() + 1.0 + 3.0 * u(rng), 3.9);
    std::vector<SensorScan> scans(3);
    for (int k = 0; k < 3; ++k) {
      scans[k].from_W = start + Eigen::Vector3d(0.3 * k, 0.05 * k, 0.0);
      for (int ch = 0; ch < 16; ++ch) {
        const double el = (-15.0 + 2.0 * ch) * 3.14159265358979 / 180.0;
        for (int j = 0; j < 900; ++j) {
          const double az = j * 2.0 * 3.14159265358979 / 900.0 + 0.05 * trial + 0.001 * k;
          const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                    std::sin(el));
          scans[k].rays.push_back(RoomReturn(scans[k].from_W, dir, lo, hi, 3, 100.0));
        }
      }
    }
    ExpectBatch(grid, scans, trial, &rays, &traced, &outside);
    if (HasFailure()) break;
  }
  EXPECT_LT(traced, rays / 2);
  EXPECT_GT(traced, 3 * 16 * 900);
}

}  // namespace
}  // namespace quadloop::planner
