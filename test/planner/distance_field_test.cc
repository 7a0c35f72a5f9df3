// Exact EDT, inflation, collision potential and PlanningMap (planner/distance_field.h,
// planner/planning_map.h), checked against brute force.
#include "planner/distance_field.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <random>

#include "planner/map_file.h"
#include "planner/planning_map.h"

namespace quadloop::planner {
namespace {

OccupancyGrid RandomGrid(int dim, const Eigen::Vector3i& size, double p_occ, double p_unknown,
                         std::uint64_t seed) {
  OccupancyGrid g(dim, Eigen::Vector3d(0.3, -1.0, 0.2), size, 0.1);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& v : g.mutable_data()) {
    const double x = u(rng);
    v = x < p_occ ? kOccupied : x < p_occ + p_unknown ? kUnknown : kFree;
  }
  return g;
}

// Squared cell distance to the nearest obstacle by exhaustive search.
std::vector<double> BruteForceSquared(const OccupancyGrid& g, bool unknown_is_occupied) {
  std::vector<Eigen::Vector3i> obstacles;
  for (std::int64_t i = 0; i < g.num_cells(); ++i) {
    if (IsObstacleValue(g.data()[i], unknown_is_occupied)) obstacles.push_back(g.CellOfIndex(i));
  }
  std::vector<double> out(g.data().size(), std::numeric_limits<double>::infinity());
  for (std::int64_t i = 0; i < g.num_cells(); ++i) {
    const Eigen::Vector3i c = g.CellOfIndex(i);
    for (const Eigen::Vector3i& o : obstacles) {
      out[i] = std::min(out[i], static_cast<double>((c - o).squaredNorm()));
    }
  }
  return out;
}

TEST(DistanceFieldTest, SquaredEdtEqualsBruteForce) {
  int trial = 0;
  for (int dim : {2, 3}) {
    for (double p : {0.002, 0.02, 0.2, 0.6}) {
      for (int rep = 0; rep < 3; ++rep, ++trial) {
        const Eigen::Vector3i size =
            dim == 2 ? Eigen::Vector3i(23, 17, 1) : Eigen::Vector3i(11, 9, 7);
        const OccupancyGrid g = RandomGrid(dim, size, p, 0.1, 100 + trial);
        for (bool unknown_occ : {false, true}) {
          const std::vector<double> fast = SquaredDistanceTransformCells(g, unknown_occ);
          const std::vector<double> slow = BruteForceSquared(g, unknown_occ);
          ASSERT_EQ(fast.size(), slow.size());
          for (std::size_t i = 0; i < fast.size(); ++i) {
            ASSERT_EQ(fast[i], slow[i]) << "dim " << dim << " p " << p << " cell " << i;
          }
        }
      }
    }
  }
}

// Grids whose cells outside an inner box are all obstacles (a fenced flight volume, where the
// transform runs on the box grown by one cell only): boxes in the middle, touching faces of the
// grid, one cell, none (all obstacles), the whole grid; against the exhaustive search.
TEST(DistanceFieldTest, SquaredEdtEqualsBruteForceOnFencedGrids) {
  std::mt19937_64 rng(31);
  int trial = 0, fenced = 0;
  for (int dim : {2, 3}) {
    const Eigen::Vector3i size = dim == 2 ? Eigen::Vector3i(23, 17, 1) : Eigen::Vector3i(13, 9, 8);
    for (int rep = 0; rep < 40; ++rep, ++trial) {
      OccupancyGrid g = RandomGrid(dim, size, rep % 2 == 0 ? 0.01 : 0.1, 0.1, 300 + trial);
      Eigen::Vector3i lo(0, 0, 0), hi(size.x() - 1, size.y() - 1, size.z() - 1);
      const int kind = rep % 5;  // 0..2 random box, 3 one cell, 4 no free box at all
      for (int a = 0; a < dim; ++a) {
        std::uniform_int_distribution<int> u(0, size[a] - 1);
        int x = u(rng), y = u(rng);
        if (kind == 3) y = x;
        lo[a] = std::min(x, y);
        hi[a] = std::max(x, y);
      }
      for (std::int64_t i = 0; i < g.num_cells(); ++i) {
        const Eigen::Vector3i c = g.CellOfIndex(i);
        bool inside = kind != 4;
        for (int a = 0; a < dim; ++a) inside = inside && c[a] >= lo[a] && c[a] <= hi[a];
        if (!inside) g.mutable_data()[static_cast<std::size_t>(i)] = kOccupied;
        fenced += !inside;
      }
      for (bool unknown_occ : {false, true}) {
        const std::vector<double> fast = SquaredDistanceTransformCells(g, unknown_occ);
        const std::vector<double> slow = BruteForceSquared(g, unknown_occ);
        ASSERT_EQ(fast.size(), slow.size());
        for (std::size_t i = 0; i < fast.size(); ++i) {
          ASSERT_EQ(fast[i], slow[i]) << "dim " << dim << " rep " << rep << " cell " << i;
        }
        // The planning map's per-cell passes over the same box: metres and the ball inflation.
        const PlanningMap m = BuildPlanningMap(g, 0.25, unknown_occ);
        for (std::size_t i = 0; i < fast.size(); ++i) {
          ASSERT_EQ(m.raw_distance_m[i], std::sqrt(slow[i]) * g.resolution()) << "cell " << i;
          ASSERT_EQ(m.inflated.data()[i], slow[i] <= 2.5 * 2.5 + 1e-9 ? kOccupied : kFree)
              << "cell " << i;
        }
      }
    }
  }
  EXPECT_GT(fenced, 1000);
}

// 3-D grids wider than the transform's blocks of 16 x (several blocks, a partial last one),
// fenced to random boxes, transformed into one reused output vector (so values of the previous,
// larger or smaller, box must not survive), against the exhaustive search.
TEST(DistanceFieldTest, SquaredEdtEqualsBruteForceOn3dGridsIntoOneVector) {
  std::mt19937_64 rng(47);
  const Eigen::Vector3i size(37, 21, 6);
  std::vector<double> out;
  TransformBox box;
  int compared = 0;
  for (int rep = 0; rep < 12; ++rep) {
    OccupancyGrid g = RandomGrid(3, size, rep % 3 == 0 ? 0.003 : 0.03, 0.2, 700 + rep);
    Eigen::Vector3i lo(0, 0, 0), hi(size.x() - 1, size.y() - 1, size.z() - 1);
    if (rep % 4 != 3) {  // every fourth grid unfenced
      for (int a = 0; a < 3; ++a) {
        std::uniform_int_distribution<int> u(0, size[a] - 1);
        const int x = u(rng), y = u(rng);
        lo[a] = std::min(x, y);
        hi[a] = std::max(x, y);
      }
    }
    for (std::int64_t i = 0; i < g.num_cells(); ++i) {
      const Eigen::Vector3i c = g.CellOfIndex(i);
      if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) {
        g.mutable_data()[static_cast<std::size_t>(i)] = kOccupied;
      }
    }
    for (bool unknown_occ : {false, true}) {
      SquaredDistanceTransformCells(g, unknown_occ, &out, &box);
      const std::vector<double> slow = BruteForceSquared(g, unknown_occ);
      ASSERT_EQ(out.size(), slow.size());
      for (std::size_t i = 0; i < out.size(); ++i) {
        ASSERT_EQ(out[i], slow[i]) << "rep " << rep << " cell " << i;
        ++compared;
      }
      // Outside the returned box every cell is an obstacle.
      for (std::int64_t i = 0; i < g.num_cells(); ++i) {
        const Eigen::Vector3i c = g.CellOfIndex(i);
        bool inside = !box.empty();
        for (int a = 0; a < 3; ++a) inside = inside && c[a] >= box.lo[a] && c[a] <= box.hi[a];
        if (!inside) {
          ASSERT_TRUE(IsObstacleValue(g.data()[static_cast<std::size_t>(i)], unknown_occ));
        }
      }
    }
  }
  EXPECT_EQ(compared, 24 * size.prod());
}

// The capped transform is the exact one capped, cell for cell, through the min-plus filter (caps
// up to 24 cells, smaller than the grid's diagonal) and through the exact path (caps above);
// sparse grids, so that many cells lie beyond the cap, and a fenced box, so that the filter runs
// on part of the grid.
TEST(DistanceFieldTest, CappedEdtIsTheExactOneCapped) {
  std::mt19937_64 rng(42);
  std::vector<double> out;
  TransformBox box, exact_box;
  long capped_cells = 0, below_cap = 0;
  int rep = 0;
  for (int dim : {2, 3}) {
    const Eigen::Vector3i size = dim == 2 ? Eigen::Vector3i(61, 47, 1) : Eigen::Vector3i(41, 33, 9);
    for (double p : {0.0005, 0.004, 0.05}) {
      for (int fenced = 0; fenced < 2; ++fenced, ++rep) {
        OccupancyGrid g = RandomGrid(dim, size, p, 0.05, 900 + rep);
        if (fenced) {
          for (std::int64_t i = 0; i < g.num_cells(); ++i) {
            const Eigen::Vector3i c = g.CellOfIndex(i);
            if (c.x() < 3 || c.y() > size.y() - 5) g.mutable_data()[i] = kOccupied;
          }
        }
        for (bool unknown_occ : {false, true}) {
          const std::vector<double> slow = BruteForceSquared(g, unknown_occ);
          SquaredDistanceTransformCells(g, unknown_occ, &out, &exact_box);
          for (int cap : {1, 2, 5, 9, 24, 25, 100}) {
            SquaredDistanceTransformCells(g, unknown_occ, &out, &box, cap);
            ASSERT_EQ(out.size(), slow.size());
            const double c2 = static_cast<double>(cap) * cap;
            for (std::size_t i = 0; i < out.size(); ++i) {
              ASSERT_EQ(out[i], std::min(slow[i], c2)) << "dim " << dim << " p " << p << " fenced "
                                                       << fenced << " cap " << cap << " cell " << i;
              capped_cells += slow[i] > c2;
              below_cap += slow[i] > 0.0 && slow[i] < c2;
            }
            for (int a = 0; a < 3; ++a) {
              EXPECT_EQ(box.lo[a], exact_box.lo[a]);
              EXPECT_EQ(box.hi[a], exact_box.hi[a]);
            }
          }
        }
      }
    }
  }
  // Both kinds of cells occur often: the check compares capped and uncapped values.
  EXPECT_GT(capped_cells, 100000);
  EXPECT_GT(below_cap, 100000);
}

TEST(DistanceFieldTest, MetricFieldAndEmptyGrid) {
  OccupancyGrid g(3, Eigen::Vector3d::Zero(), Eigen::Vector3i(5, 4, 3), 0.2);
  const std::vector<double> empty = EuclideanDistanceField(g, true);
  for (double d : empty) EXPECT_EQ(d, std::numeric_limits<double>::infinity());
  g.Set(Eigen::Vector3i(0, 0, 0), kOccupied);
  const std::vector<double> d = EuclideanDistanceField(g, false);
  EXPECT_EQ(d[0], 0.0);
  EXPECT_NEAR(d[g.Index(Eigen::Vector3i(4, 3, 2))], 0.2 * std::sqrt(16 + 9 + 4), 1e-12);
}

TEST(DistanceFieldTest, InflationEqualsBruteForceBall) {
  for (int dim : {2, 3}) {
    const Eigen::Vector3i size = dim == 2 ? Eigen::Vector3i(25, 19, 1) : Eigen::Vector3i(12, 10, 8);
    const OccupancyGrid g = RandomGrid(dim, size, 0.03, 0.05, 7 + dim);
    for (double r : {0.0, 0.1, 0.15, 0.3, 0.35}) {  // resolution 0.1: includes exact multiples
      for (bool unknown_occ : {false, true}) {
        const OccupancyGrid inflated = InflateGrid(g, r, unknown_occ);
        for (std::int64_t i = 0; i < g.num_cells(); ++i) {
          const Eigen::Vector3d ci = g.CenterOf(g.CellOfIndex(i));
          bool near = false;
          for (std::int64_t j = 0; j < g.num_cells() && !near; ++j) {
            near = IsObstacleValue(g.data()[j], unknown_occ) &&
                   (g.CenterOf(g.CellOfIndex(j)) - ci).norm() <= r + 1e-9;
          }
          ASSERT_EQ(inflated.data()[i], near ? kOccupied : kFree)
              << "dim " << dim << " r " << r << " cell " << i;
        }
      }
    }
  }
}

TEST(DistanceFieldTest, CollisionPotentialShape) {
  EXPECT_DOUBLE_EQ(CollisionPotential(0.0, 2.0, 1.0, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(CollisionPotential(-0.5, 2.0, 1.0, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(CollisionPotential(0.5, 2.0, 1.0, 2.0), 2.0 * 0.25);
  EXPECT_DOUBLE_EQ(CollisionPotential(0.25, 1.0, 0.5, 3.0), 0.125);
  EXPECT_EQ(CollisionPotential(1.0, 2.0, 1.0, 2.0), 0.0);
  EXPECT_EQ(CollisionPotential(5.0, 2.0, 1.0, 2.0), 0.0);
  EXPECT_EQ(CollisionPotential(std::numeric_limits<double>::infinity(), 2.0, 1.0, 2.0), 0.0);
  // Monotone non-increasing in d.
  double prev = CollisionPotential(0.0, 1.0, 1.0, 2.0);
  for (double d = 0.01; d < 1.5; d += 0.01) {
    const double u = CollisionPotential(d, 1.0, 1.0, 2.0);
    EXPECT_LE(u, prev);
    prev = u;
  }
}

TEST(PlanningMapTest, QueriesMatchComponents) {
  const OccupancyGrid g = RandomGrid(2, Eigen::Vector3i(30, 20, 1), 0.03, 0.2, 99);
  for (bool unknown_occ : {false, true}) {
    const PlanningMap m = BuildPlanningMap(g, 0.25, unknown_occ);
    const OccupancyGrid inflated = InflateGrid(g, 0.25, unknown_occ);
    EXPECT_EQ(m.inflated.data(), inflated.data());
    const std::vector<double> raw_d = EuclideanDistanceField(g, unknown_occ);
    const std::vector<double> infl_d = EuclideanDistanceField(inflated, false);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> ux(0.3 - 0.5, 0.3 + 3.5), uy(-1.5, 1.5);
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d p(ux(rng), uy(rng), 17.0);  // z ignored in 2-D
      const Eigen::Vector3i c = g.CellOf(p);
      if (!g.InBounds(c)) {
        EXPECT_FALSE(m.IsFree(p));
        EXPECT_EQ(m.Clearance(p), 0.0);
        EXPECT_EQ(m.InflatedDistance(p), 0.0);
        continue;
      }
      EXPECT_EQ(m.IsFree(p), inflated.At(c) == kFree);
      EXPECT_EQ(m.Clearance(p), raw_d[g.Index(c)]);
      EXPECT_EQ(m.InflatedDistance(p), infl_d[g.Index(c)]);
      // Inflated distance is the surface clearance: at most raw clearance minus about r.
      if (m.IsFree(p)) {
        EXPECT_LE(m.InflatedDistance(p), m.Clearance(p) - 0.25 + 0.1 + 1e-9);
      }
      // Interpolated clearance is between the min and max of the neighbouring cells' values.
      const double ic = m.InterpolatedClearance(p);
      EXPECT_GE(ic, 0.0);
      EXPECT_LE(std::fabs(ic - m.Clearance(p)), 0.1 * std::sqrt(2.0) + 1e-9);
    }
  }
  EXPECT_THROW(BuildPlanningMap(OccupancyGrid(), 0.1, false), std::invalid_argument);
  EXPECT_THROW(BuildPlanningMap(g, -0.1, false), std::invalid_argument);
}

// Without the inflated field (PlanningMapFields), the collision cost's bounded query gives the
// field's values below its limit and +infinity from it on; the raw field less InflationReach()
// never exceeds the inflated distance (the search's shortcut bound).
TEST(PlanningMapTest, InflatedDistanceBelowEqualsTheFieldBelowItsLimit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = 0, below = 0, above = 0, by_bound = 0;
  for (const Eigen::Vector3i& size : {Eigen::Vector3i(40, 30, 1), Eigen::Vector3i(24, 20, 12)}) {
    const int dim = size.z() == 1 ? 2 : 3;
    for (double p_occ : {0.002, 0.02}) {
      const OccupancyGrid g = RandomGrid(dim, size, p_occ, 0.1, 700 + k++);
      for (bool unknown_occ : {false, true}) {
        for (double r : {0.0, 0.25}) {
          SCOPED_TRACE("dim " + std::to_string(dim) + " p_occ " + std::to_string(p_occ) +
                       " unknown_occ " + std::to_string(unknown_occ) + " r " + std::to_string(r));
          const PlanningMap full = BuildPlanningMap(g, r, unknown_occ);
          PlanningMapFields lean_fields;
          lean_fields.inflated_distance = false;
          const PlanningMap lean = BuildPlanningMap(g, r, unknown_occ, lean_fields);
          ASSERT_TRUE(full.has_inflated_distance());
          ASSERT_FALSE(lean.has_inflated_distance());
          EXPECT_EQ(lean.inflated.data(), full.inflated.data());
          EXPECT_EQ(lean.raw_distance_m, full.raw_distance_m);
          const double reach = lean.InflationReach();
          for (int z = 0; z < size.z(); ++z) {
            for (int y = 0; y < size.y(); ++y) {
              for (int x = 0; x < size.x(); ++x) {
                const Eigen::Vector3i c(x, y, z);
                const std::size_t i = static_cast<std::size_t>(g.Index(c));
                const double d = full.inflated_distance_m[i];
                EXPECT_LE(full.raw_distance_m[i] - reach, d) << c.transpose();
                const Eigen::Vector3d p = g.CenterOf(c) + Eigen::Vector3d(0.02, -0.03, 0.01);
                for (double limit : {0.0, 0.1, 0.35, 1.0, 2.5}) {
                  const double want = d < limit ? d : kInf;
                  EXPECT_EQ(lean.InflatedDistanceBelow(p, limit), want)
                      << c.transpose() << " limit " << limit;
                  EXPECT_EQ(full.InflatedDistanceBelow(p, limit), want);
                  below += d < limit && d > 0.0;
                  above += std::isfinite(d) && d >= limit;
                  by_bound += lean.raw_distance_m[i] - reach >= limit;
                }
              }
            }
          }
          // Outside the grid: 0, as InflatedDistance.
          const Eigen::Vector3d out = g.origin() - Eigen::Vector3d::Constant(0.5);
          EXPECT_EQ(lean.InflatedDistanceBelow(out, 1.0), 0.0);
          EXPECT_EQ(lean.InflatedDistanceBelow(out, 0.0), kInf);
        }
      }
    }
  }
  // Every branch was taken: distances below the limit, above it, and cut by the raw bound.
  EXPECT_GT(below, 1000);
  EXPECT_GT(above, 1000);
  EXPECT_GT(by_bound, 100);
}

// The known-space map: the optimistic map's inflated obstacles plus every unknown cell (not
// inflated), its raw field the distance to the nearest occupied or unknown cell, and the search's
// shortcut bound (raw field less InflationReach) below the distance to its obstacles.
TEST(PlanningMapTest, KnownSpaceMapBlocksUnknownCellsAndKeepsTheShortcutBound) {
  int k = 0, unknown_cells = 0, tight = 0;
  for (const Eigen::Vector3i& size : {Eigen::Vector3i(40, 30, 1), Eigen::Vector3i(20, 18, 10)}) {
    const int dim = size.z() == 1 ? 2 : 3;
    for (double p_unknown : {0.02, 0.3}) {
      const OccupancyGrid g = RandomGrid(dim, size, 0.01, p_unknown, 900 + k++);
      for (double r : {0.0, 0.25}) {
        for (bool with_field : {false, true}) {
          SCOPED_TRACE("dim " + std::to_string(dim) + " p_unknown " + std::to_string(p_unknown) +
                       " r " + std::to_string(r) + " field " + std::to_string(with_field));
          PlanningMapFields fields;
          fields.inflated_distance = with_field;
          const PlanningMap optimistic = BuildPlanningMap(g, r, false, fields);
          PlanningMap known;
          BuildKnownSpaceMap(optimistic, &known, fields);
          EXPECT_TRUE(known.unknown_is_occupied);
          EXPECT_EQ(known.raw.data(), g.data());
          EXPECT_EQ(known.has_inflated_distance(), with_field);
          const std::vector<double> both = EuclideanDistanceField(g, true);
          EXPECT_EQ(known.raw_distance_m, both);
          const std::vector<double> obstacle_d = EuclideanDistanceField(known.inflated, false);
          if (with_field) {
            EXPECT_EQ(known.inflated_distance_m, obstacle_d);
          }
          const double reach = known.InflationReach();
          for (std::size_t i = 0; i < g.data().size(); ++i) {
            const bool unknown = g.data()[i] == kUnknown;
            const std::int8_t want = unknown ? kOccupied : optimistic.inflated.data()[i];
            ASSERT_EQ(known.inflated.data()[i], want) << "cell " << i;
            unknown_cells += unknown;
            ASSERT_LE(known.raw_distance_m[i] - reach, obstacle_d[i]) << "cell " << i;
            tight += std::isfinite(obstacle_d[i]) && obstacle_d[i] > 0.0 &&
                     obstacle_d[i] - (known.raw_distance_m[i] - reach) < 0.2;
          }
        }
      }
      PlanningMap known;
      EXPECT_THROW(BuildKnownSpaceMap(BuildPlanningMap(g, 0.1, true), &known),
                   std::invalid_argument);
    }
  }
  EXPECT_GT(unknown_cells, 1000);
  EXPECT_GT(tight, 1000);  // the bound is close, not vacuous
}

// A capped planning map (PlanningMapFields::distance_cap_m): the inflated grid is the exact map's
// whatever the cap (raised to the inflation radius + one cell), its fields are the exact ones
// capped at whole cells, and InflatedDistanceBelow below the inflated field's cap, the escape
// check's Clearance < radius and the known-space map agree with the exact map's.
TEST(PlanningMapTest, CappedFieldsAreTheExactOnesCappedAndInflateTheSame) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = 0;
  long capped = 0, compared = 0;
  for (const Eigen::Vector3i& size : {Eigen::Vector3i(60, 45, 1), Eigen::Vector3i(36, 30, 12)}) {
    const int dim = size.z() == 1 ? 2 : 3;
    const OccupancyGrid g = RandomGrid(dim, size, 0.004, 0.05, 1300 + k++);
    for (double r : {0.0, 0.25, 0.4}) {
      for (double cap_m : {0.05, 0.3, 0.55, 1.0}) {
        SCOPED_TRACE("dim " + std::to_string(dim) + " r " + std::to_string(r) + " cap " +
                     std::to_string(cap_m));
        const PlanningMap exact = BuildPlanningMap(g, r, false);
        PlanningMapFields fields;
        fields.distance_cap_m = cap_m;
        fields.inflated_distance_cap_m = cap_m + 0.1;
        const PlanningMap map = BuildPlanningMap(g, r, false, fields);
        EXPECT_EQ(map.inflated.data(), exact.inflated.data());
        // Whole cells, at least the inflation radius + one cell.
        const double want_cap =
            0.1 * std::max(std::ceil(cap_m / 0.1 - 1e-9), std::floor(r / 0.1 + 1e-9) + 1.0);
        EXPECT_NEAR(map.distance_cap_m, want_cap, 1e-12);
        EXPECT_NEAR(map.inflated_distance_cap_m, 0.1 * std::ceil((cap_m + 0.1) / 0.1 - 1e-9),
                    1e-12);
        const double limit = cap_m;  // below the inflated field's cap
        for (std::size_t i = 0; i < g.data().size(); ++i) {
          ASSERT_EQ(map.raw_distance_m[i], std::min(exact.raw_distance_m[i], map.distance_cap_m))
              << "cell " << i;
          ASSERT_EQ(map.inflated_distance_m[i],
                    std::min(exact.inflated_distance_m[i], map.inflated_distance_cap_m))
              << "cell " << i;
          capped += exact.raw_distance_m[i] > map.distance_cap_m;
          ++compared;
          const Eigen::Vector3d p = g.CenterOf(g.CellOfIndex(static_cast<std::int64_t>(i)));
          ASSERT_EQ(map.InflatedDistanceBelow(p, limit), exact.InflatedDistanceBelow(p, limit));
          ASSERT_EQ(map.Clearance(p) < r, exact.Clearance(p) < r);
        }
        PlanningMap known, known_exact;
        BuildKnownSpaceMap(map, &known, fields);
        BuildKnownSpaceMap(exact, &known_exact);
        EXPECT_EQ(known.inflated.data(), known_exact.inflated.data());
        for (std::size_t i = 0; i < g.data().size(); ++i) {
          ASSERT_EQ(known.raw_distance_m[i],
                    std::min(known_exact.raw_distance_m[i], known.distance_cap_m));
        }
      }
    }
  }
  EXPECT_GT(capped, compared / 4);  // most of a sparse grid lies beyond the caps
  EXPECT_EQ(BuildPlanningMap(RandomGrid(2, Eigen::Vector3i(9, 9, 1), 0.1, 0.0, 5), 0.2, false)
                .distance_cap_m,
            kInf);
}

TEST(PlanningMapTest, RebuildIntoExistingMapEqualsFreshBuild) {
  PlanningMap reused;
  int k = 0;
  for (const Eigen::Vector3i& size : {Eigen::Vector3i(30, 20, 1), Eigen::Vector3i(30, 20, 1),
                                      Eigen::Vector3i(12, 40, 1), Eigen::Vector3i(8, 9, 10)}) {
    const OccupancyGrid g = RandomGrid(size.z() == 1 ? 2 : 3, size, 0.05, 0.1, 500 + k++);
    for (double r : {0.0, 0.2}) {
      BuildPlanningMap(g, r, true, &reused);
      const PlanningMap fresh = BuildPlanningMap(g, r, true);
      EXPECT_EQ(reused.inflated.size(), size);
      EXPECT_EQ(reused.inflated.data(), fresh.inflated.data());
      EXPECT_EQ(reused.raw.data(), g.data());
      EXPECT_EQ(reused.raw_distance_m, fresh.raw_distance_m);
      EXPECT_EQ(reused.inflated_distance_m, fresh.inflated_distance_m);
      EXPECT_EQ(reused.robot_radius_m, r);
    }
  }
}

TEST(PlanningMapTest, UnknownPolicy) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 10, 1), 1.0, kUnknown);
  const PlanningMap as_free = BuildPlanningMap(g, 0.0, false);
  const PlanningMap as_occ = BuildPlanningMap(g, 0.0, true);
  EXPECT_TRUE(as_free.IsFree(Eigen::Vector3d(5, 5, 0)));
  EXPECT_FALSE(as_occ.IsFree(Eigen::Vector3d(5, 5, 0)));
  EXPECT_EQ(as_occ.Clearance(Eigen::Vector3d(5, 5, 0)), 0.0);
}

// Builds the planning maps of the shared benchmark maps and prints the build time (informative;
// speed is not asserted). Run: build-maps/planner_distance_field_test
// --gtest_filter='*BenchmarkMaps*'
TEST(PlanningMapTest, BenchmarkMapsBuild) {
  for (const char* name : {"corridor.yaml", "skir.yaml"}) {
    const MapFile f = LoadMapFile(std::string(QUADLOOP_MAPS_DIR) + "/" + name);
    auto t0 = std::chrono::steady_clock::now();
    PlanningMap m = BuildPlanningMap(f.grid, 0.25, false);
    const double fresh_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // Wall time suffers on a shared machine; process CPU time (std::clock) less so.
    double best_ms = 1e9, best_cpu_ms = 1e9;
    for (int rep = 0; rep < 10; ++rep) {
      t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      BuildPlanningMap(f.grid, 0.25, false, &m);
      best_cpu_ms = std::min(best_cpu_ms, 1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC);
      best_ms = std::min(
          best_ms,
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf(
        "BuildPlanningMap(%s, r=0.25): %lld cells, first (fresh buffers) %.2f ms wall; "
        "rebuild into the same map, min of 10: %.2f ms wall, %.2f ms CPU\n",
        name, static_cast<long long>(f.grid.num_cells()), fresh_ms, best_ms, best_cpu_ms);
    EXPECT_TRUE(m.IsFree(f.start)) << name;
    EXPECT_TRUE(m.IsFree(f.goal)) << name;
    EXPECT_GT(m.Clearance(f.start), 0.25);
  }
}

}  // namespace
}  // namespace quadloop::planner
