// GoalBoxReachable: never false where the lattice search finds a plan (it is a necessary
// condition), false where the goal is sealed off, and SearchPlanner answers such a goal with
// no_path before searching.
#include "planner/reachability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "planner/lattice_search.h"
#include "planner/planning_map.h"
#include "planner/search_planner.h"

namespace quadloop::planner {
namespace {

// Random boxes, and on odd seeds a one-cell-thick wall ring around the goal (sealed on seeds
// 1 mod 4, with a one-cell gap on seeds 3 mod 4).
OccupancyGrid Map(int dim, std::uint64_t seed, const Eigen::Vector3d& start,
                  const Eigen::Vector3d& goal) {
  const Eigen::Vector3i size = dim == 2 ? Eigen::Vector3i(40, 40, 1) : Eigen::Vector3i(20, 20, 12);
  OccupancyGrid g(dim, Eigen::Vector3d::Zero(), size, 0.1, kFree);
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution occ(0.15);
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        const Eigen::Vector3d p = g.CenterOf(c);
        double ds = 0.0, dg = 0.0;
        for (int i = 0; i < dim; ++i) {
          ds = std::max(ds, std::abs(p[i] - start[i]));
          dg = std::max(dg, std::abs(p[i] - goal[i]));
        }
        if (ds > 0.35 && dg > 0.55 && occ(rng)) g.Set(c, kOccupied);
        // The ring: cells 0.55 to 0.65 m from the goal (L-inf).
        if (seed % 2 == 1 && dg > 0.55 && dg < 0.65) {
          const bool gap = seed % 4 == 3 && std::abs(p.y() - goal.y()) < 0.05 && p.x() < goal.x();
          g.Set(c, gap ? kFree : kOccupied);
        }
      }
  return g;
}

TEST(ReachabilityTest, NeverFalseWhereTheSearchFindsAPlanAndFalseInsideASealedRing) {
  int sealed = 0, false_answers = 0, plans = 0;
  for (const int dim : {2, 3}) {
    {
      const bool sweep = true;  // the search's default; SearchPlanner checks only with it
      for (std::uint64_t seed = 1; seed <= (dim == 2 ? 24u : 8u); ++seed) {
        const Eigen::Vector3d start(0.35, 0.35, dim == 3 ? 0.35 : 0.0);
        const Eigen::Vector3d goal(dim == 2 ? 2.9 : 1.45, dim == 2 ? 2.8 : 1.45,
                                   dim == 3 ? 0.65 : 0.0);
        const OccupancyGrid grid = Map(dim, seed, start, goal);
        const double tol = 0.3;
        const bool reachable = GoalBoxReachable(grid, start, goal, tol + kGoalSlack);
        LatticeSearchOptions opt;
        opt.dim = dim;
        opt.order = ControlOrder::kAcc;
        opt.axis_controls = AxisControlValues(1.0, 1, 1e9);
        opt.dt = 0.5;
        opt.v_max = 1.0;
        opt.a_max = 1.0;
        opt.rho = 5.0;
        opt.goal_tolerance = tol;
        opt.sweep = sweep;
        opt.max_expansions = dim == 2 ? 400000 : 200000;
        opt.max_time_ms = 1e7;
        PrimitiveState st;
        st.p = start;
        LatticeSearch search;
        const LatticeSearchResult r = search.Search(st, goal, grid, opt);
        const std::string what = "dim " + std::to_string(dim) + " sweep " + std::to_string(sweep) +
                                 " seed " + std::to_string(seed);
        if (r.status == PlanStatus::kSuccess) {
          ++plans;
          EXPECT_TRUE(reachable) << what;
        }
        if (seed % 4 == 1) {
          ++sealed;
          EXPECT_FALSE(reachable) << what;
        }
        if (seed % 4 == 3) {
          EXPECT_TRUE(reachable) << what << " (the ring has a gap)";
        }
        false_answers += !reachable;
      }
    }
  }
  std::printf("reachability: %d plans found (all reachable), %d sealed goals, %d false answers\n",
              plans, sealed, false_answers);
  EXPECT_GE(plans, 15);
  EXPECT_GE(false_answers, sealed);
}

TEST(ReachabilityTest, TheGoalBoxIsOneCellWiderThanTheBox) {
  // A wall between the start and the goal box, the box 0.3 m from it: a gap cell right next to
  // the box's edge still counts, a free region two cells beyond the box does not join.
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(30, 10, 1), 0.1, kFree);
  for (int y = 0; y < 10; ++y) g.Set({15, y, 0}, kOccupied);  // wall at x in [1.5, 1.6)
  const Eigen::Vector3d start(0.55, 0.55, 0.0);
  // Box [1.8, 2.4] in x: cells 18..23, grown to 17..24; the wall at 15 keeps the start out.
  EXPECT_FALSE(GoalBoxReachable(g, start, Eigen::Vector3d(2.1, 0.55, 0), 0.3));
  // Box [1.3, 1.9]: meets the start's side of the wall (cells 13, 14).
  EXPECT_TRUE(GoalBoxReachable(g, start, Eigen::Vector3d(1.6, 0.55, 0), 0.3));
  // A goal box outside the grid.
  EXPECT_FALSE(GoalBoxReachable(g, start, Eigen::Vector3d(10.0, 0.55, 0), 0.3));
  // A start inside the wall: its free neighbours seed the fill.
  EXPECT_TRUE(
      GoalBoxReachable(g, Eigen::Vector3d(1.55, 0.55, 0), Eigen::Vector3d(2.1, 0.55, 0), 0.3));
}

TEST(ReachabilityTest, SearchPlannerAnswersASealedGoalWithNoPathWithoutExpanding) {
  const Eigen::Vector3d start(0.35, 0.35, 0.0), goal(2.9, 2.8, 0.0);
  const PlanningMap map = BuildPlanningMap(Map(2, 5, start, goal), 0.0, false);
  PlannerConfig c;
  c.control = ControlOrder::kJrk;
  c.robot_radius = 0.0;
  c.goal_tolerance = 0.3;  // the box, grown by a cell, stays inside the ring
  c.max_expansions = 200000;
  std::unique_ptr<Planner> planner = MakePlanner(c);
  PlanRequest rq;
  rq.start_p = start;
  rq.goal_p = goal;
  rq.goal_at_rest = true;
  const PlanResult r = planner->Plan(rq, map);
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_EQ(r.expanded, 0);
  // Without the check the search itself fails too, after expanding.
  LatticeSearchOptions opt = LatticeOptionsFromConfig(c, map);
  opt.max_expansions = 200000;
  PrimitiveState st;
  st.p = start;
  LatticeSearch search;
  const LatticeSearchResult s = search.Search(st, goal, map.inflated, opt);
  EXPECT_NE(s.status, PlanStatus::kSuccess);
  EXPECT_GT(s.expanded, 1000);
}

}  // namespace
}  // namespace quadloop::planner
