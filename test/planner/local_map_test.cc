// LocalMap (sliding window) and the fast InsertRay against the cell list of RayCells.
#include "planner/local_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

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

// KeepZWithin: a 4 m window in a flight volume 4.5 m tall (z -0.5 to 4, windows.xml) covers
// [-0.5, 3.5] to [0, 4] wherever the vehicle is, so the floor (or the top) stays in view; it still
// moves toward the vehicle in whole cells; in a volume shorter than the window it is centred on
// the volume; without limits it follows the vehicle by a quarter of its height as before.
TEST(LocalMapTest, KeepZWithinHoldsTheWindowInsideTheFlightVolume) {
  auto z_range = [](const LocalMap& m) {
    const double lo = m.grid().origin().z();
    return Eigen::Vector2d(lo, lo + m.grid().size().z() * m.grid().resolution());
  };
  {
    LocalMap free_map(3, 0.1, 8.0, 4.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
    EXPECT_TRUE(free_map.Follow(Eigen::Vector3d(0, 0, 2.81)));
    EXPECT_NEAR(z_range(free_map)(0), 0.8, 1e-9);  // the floor gap at z < 0.8 out of view
  }
  LocalMap map(3, 0.1, 8.0, 4.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
  map.KeepZWithin(-0.5, 4.0);
  map.Recenter(Eigen::Vector3d(0, 0, 1.5));
  EXPECT_NEAR(z_range(map)(0), -0.5, 1e-9);
  EXPECT_FALSE(map.Follow(Eigen::Vector3d(0, 0, 1.7)));  // 0.2 m: within the room of 0.25 m
  for (double z : {2.81, 3.9, 4.0}) {
    map.Follow(Eigen::Vector3d(0, 0, z));
    EXPECT_NEAR(z_range(map)(0), 0.0, 1e-9) << z;
    EXPECT_NEAR(z_range(map)(1), 4.0, 1e-9) << z;
  }
  EXPECT_TRUE(map.Follow(Eigen::Vector3d(0, 0, 0.2)));
  EXPECT_NEAR(z_range(map)(0), -0.5, 1e-9);
  // A volume shorter than the window: centred on it.
  LocalMap low(3, 0.1, 8.0, 4.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
  low.KeepZWithin(0.0, 3.0);
  low.Recenter(Eigen::Vector3d(0, 0, 2.9));
  EXPECT_NEAR(z_range(low)(0), -0.5, 1e-9);
  EXPECT_THROW(low.KeepZWithin(1.0, 0.0), std::invalid_argument);
  // 2-D: the slice stays where it is.
  LocalMap slice(2, 0.1, 8.0, 4.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
  slice.KeepZWithin(3.0, 4.0);
  slice.Recenter(Eigen::Vector3d(0, 0, 1.5));
  EXPECT_NEAR(slice.grid().origin().z(), 1.5, 1e-12);
}

// MarkBodyFree against a reference over every cell of the window (the implementation visits only
// the parts' bounding ranges): a cell is freed iff it was unknown and its closed box meets a part
// (cylinder: the nearest point of the cell's square to the axis within the radius and the z
// ranges overlapping; box: the ranges overlap on every axis); occupied and free cells never
// change.
TEST(LocalMapTest, MarkBodyFreeFreesExactlyTheUnknownCellsTheBodyMeets) {
  const std::vector<BodyPart> parts = {
      {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.35, 0.35, 0.04), true},  // the Pelican's hull
      {Eigen::Vector3d(0, 0, 0.08), Eigen::Vector3d(0.03, 0.03, 0.04), false}};  // lidar case
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 20; ++trial) {
    LocalMap map(3, 0.1, 4.0, 2.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
    const Eigen::Vector3d p(u(rng), u(rng), 1.5 + u(rng));
    // Known cells inside the body's reach: a ray frees a few and ends on an occupied one.
    const Eigen::Vector3d hit = p + Eigen::Vector3d(0.1, 0.0, 0.0);
    map.Insert(p + Eigen::Vector3d(-0.3, 0.05, 0.0), {ScanRay{hit, true}});
    const Eigen::Vector3i occupied = map.grid().CellOf(hit);
    ASSERT_EQ(map.grid().At(occupied), kOccupied);
    const OccupancyGrid before = map.grid();
    const long changed = map.MarkBodyFree(p, parts);
    const OccupancyGrid& g = map.grid();
    const double r = g.resolution();
    long expected_changed = 0;
    for (int z = 0; z < g.size().z(); ++z) {
      for (int y = 0; y < g.size().y(); ++y) {
        for (int x = 0; x < g.size().x(); ++x) {
          const Eigen::Vector3i c(x, y, z);
          const Eigen::Vector3d lo = g.origin() + r * c.cast<double>();
          bool meets = false;
          for (const BodyPart& part : parts) {
            const Eigen::Vector3d q = p + part.offset_m;
            const Eigen::Vector3d h = part.half_extents_m;
            const bool z_overlap = lo.z() <= q.z() + h.z() && lo.z() + r >= q.z() - h.z();
            if (part.round) {
              const double dx = std::clamp(q.x(), lo.x(), lo.x() + r) - q.x();
              const double dy = std::clamp(q.y(), lo.y(), lo.y() + r) - q.y();
              meets = meets || (z_overlap && dx * dx + dy * dy <= h.x() * h.x());
            } else {
              meets =
                  meets || (z_overlap && lo.x() <= q.x() + h.x() && lo.x() + r >= q.x() - h.x() &&
                            lo.y() <= q.y() + h.y() && lo.y() + r >= q.y() - h.y());
            }
          }
          const std::int8_t was = before.At(c);
          const std::int8_t want = was == kUnknown && meets ? kFree : was;
          ASSERT_EQ(g.At(c), want) << "trial " << trial << " cell " << c.transpose();
          expected_changed += want != was;
        }
      }
    }
    EXPECT_EQ(changed, expected_changed);
    // The hull covers a disk of radius 0.35 m at 0.1 m cells: at least the 7 x 7 cells around
    // the centre, on one or two layers.
    EXPECT_GE(changed, 37);
    EXPECT_EQ(g.At(occupied), kOccupied);
  }
}

// 2-D: the slice is marked only where a part reaches the slice's height.
TEST(LocalMapTest, MarkBodyFreeIn2DNeedsThePartAtTheSliceHeight) {
  const std::vector<BodyPart> hull = {
      {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.35, 0.35, 0.04), true}};
  LocalMap map(2, 0.1, 4.0, 2.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
  EXPECT_EQ(map.MarkBodyFree(Eigen::Vector3d(0, 0, 1.6), hull), 0);
  EXPECT_GT(map.MarkBodyFree(Eigen::Vector3d(0, 0, 1.52), hull), 0);
  EXPECT_EQ(map.grid().At(map.grid().CellOf(Eigen::Vector3d(0.3, 0, 1.5))), kFree);
  EXPECT_EQ(map.grid().At(map.grid().CellOf(Eigen::Vector3d(0.45, 0, 1.5))), kUnknown);
}

// MarkOutsideOccupied against the cell-by-cell rule (a cell whose box is not inside the closed
// bounds box becomes occupied, whatever it held; every other cell keeps its value), in 3-D and
// 2-D, with boxes that cut the window, touch cell faces exactly, contain it, or miss it.
TEST(LocalMapTest, MarkOutsideOccupiedOccupiesExactlyTheCellsNotInsideTheBounds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int dim : {2, 3}) {
    for (int trial = 0; trial < 24; ++trial) {
      LocalMap map(dim, 0.1, 4.0, 2.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
      map.Insert(Eigen::Vector3d(-1.0, 0.05, 1.5), {ScanRay{Eigen::Vector3d(1.0, 0.3, 1.5), true}});
      Eigen::Vector3d lo(u(rng), u(rng), 1.5 + 0.5 * u(rng));
      Eigen::Vector3d hi =
          lo + Eigen::Vector3d(std::abs(u(rng)), std::abs(u(rng)), 0.5 * std::abs(u(rng)));
      if (trial % 3 == 0) {  // on cell faces exactly
        lo = (10.0 * lo).array().round() / 10.0;
        hi = (10.0 * hi).array().round() / 10.0;
      }
      if (trial == 1) {  // the whole window inside: nothing changes
        lo = Eigen::Vector3d(-2.0, -2.0, 0.5);
        hi = Eigen::Vector3d(2.0, 2.0, 2.5);
      }
      const OccupancyGrid before = map.grid();
      const long changed = map.MarkOutsideOccupied(lo, hi);
      const OccupancyGrid& g = map.grid();
      const double r = g.resolution();
      long expected_changed = 0;
      for (int z = 0; z < g.size().z(); ++z) {
        for (int y = 0; y < g.size().y(); ++y) {
          for (int x = 0; x < g.size().x(); ++x) {
            const Eigen::Vector3i c(x, y, z);
            const Eigen::Vector3d cmin = g.origin() + r * c.cast<double>();
            bool inside = true;
            for (int a = 0; a < dim; ++a) {
              inside = inside && cmin[a] >= lo[a] - 1e-9 && cmin[a] + r <= hi[a] + 1e-9;
            }
            const std::int8_t was = before.At(c);
            const std::int8_t want = inside ? was : kOccupied;
            ASSERT_EQ(g.At(c), want)
                << "dim " << dim << " trial " << trial << " cell " << c.transpose();
            expected_changed += want != was;
          }
        }
      }
      EXPECT_EQ(changed, expected_changed);
      if (trial == 1) {
        EXPECT_EQ(changed, 0);
      }
    }
  }
}

// The closed loop fences only after the window moved (sim/loop/closed_loop.cc, Scan): once the
// cells outside the bounds are occupied, scans (every insertion rule), hits and the body's cells
// leave them so, and a second fence changes nothing until the window moves.
TEST(LocalMapTest, FenceChangesNothingUntilTheWindowMoves) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<BodyPart> hull = {
      {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.45, 0.45, 0.1), true}};
  const Eigen::Vector3d lo(-1.5, -1.2, 0.6), hi(1.3, 1.4, 2.4);  // cuts the window
  for (int dim : {2, 3}) {
    LocalMap map(dim, 0.1, 4.0, 2.0, 1.5, Eigen::Vector3d(0, 0, 1.5));
    long first = map.MarkOutsideOccupied(lo, hi);
    EXPECT_GT(first, 100) << "dim " << dim;
    Eigen::Vector3d p(0, 0, 1.5);
    int moves = 0;
    for (int scan = 0; scan < 40; ++scan) {
      p += Eigen::Vector3d(0.1, 0.02, 0.0);  // 4 m along x: the window moves
      // Scans whose rays cross the bounds and end beyond the window, hits among them.
      std::vector<ScanRay> rays;
      for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d d(std::cos(0.0314 * i), std::sin(0.0314 * i), 0.3 * u(rng));
        rays.push_back({p + (0.5 + 3.0 * std::abs(u(rng))) * d, i % 3 == 0});
      }
      const bool moved = map.WouldMove(p);
      EXPECT_EQ(map.Follow(p), moved);
      moves += moved;
      std::vector<SensorScan> batch(1);
      batch[0].from_W = p;
      batch[0].rays = rays;
      switch (scan % 3) {
        case 0:
          map.Insert(p, rays, FreeRays::kEveryBeam);
          break;
        case 1:
          map.Insert(p, rays, FreeRays::kOnePerEndCell);
          break;
        default:
          map.MarkScanHits(p, rays, &batch[0].end_cells);
          map.InsertBatch(batch, 1);
      }
      map.MarkBodyFree(p, hull);
      const long changed = map.MarkOutsideOccupied(lo, hi);
      if (moved) {
        EXPECT_GT(changed, 0) << "dim " << dim << " scan " << scan;
      } else {
        EXPECT_EQ(changed, 0) << "dim " << dim << " scan " << scan;
      }
    }
    EXPECT_GE(moves, 2) << "dim " << dim;
  }
}

}  // namespace
}  // namespace quadloop::planner
