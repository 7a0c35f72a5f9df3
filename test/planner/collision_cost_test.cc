// Planning with motion uncertainty: the collision-cost plan keeps at least the nominal clearance
// and still passes a gap that inflating every obstacle by d_thr would close.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/planner.h"
#include "planner/search_planner.h"

namespace quadloop::planner {
namespace {

PlannerConfig Config(PlannerVariant variant) {
  PlannerConfig c;
  c.variant = variant;
  c.control = ControlOrder::kAcc;
  c.u_max = 1.0;
  c.dt = 0.5;
  c.v_max = 1.5;
  c.a_max = 1.5;
  c.rho = 10.0;
  c.goal_tolerance = 0.3;
  c.robot_radius = 0.0;
  c.heuristic = HeuristicKind::kLqmt;
  c.max_time_ms = 60000;
  c.max_expansions = 5000000;
  c.collision_cost.f_max = 1.0;
  c.collision_cost.d_thr = 0.5;
  c.collision_cost.k = 2.0;
  c.collision_cost.rho_c = 20.0;
  c.collision_cost.tunnel_radius = 1.0;
  return c;
}

// 8 x 6 m, a wall at x in [3.9, 4.1) with a 0.6 m gap at y in [2.7, 3.3).
OccupancyGrid GapMap() {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(80, 60, 1), 0.1);
  for (int y = 0; y < 60; ++y) {
    if (y >= 27 && y < 33) continue;
    g.Set({39, y, 0}, kOccupied);
    g.Set({40, y, 0}, kOccupied);
  }
  return g;
}

TEST(CollisionCostTest, PassesAGapThatInflationByDthrWouldClose) {
  const OccupancyGrid grid = GapMap();
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(1.0, 1.0, 0.0);
  rq.goal_p = Eigen::Vector3d(7.0, 5.0, 0.0);
  const PlannerConfig cc = Config(PlannerVariant::kSearchCollisionCost);
  // Inflating every obstacle by d_thr closes the gap: no plan at all.
  {
    const PlanningMap blocked = BuildPlanningMap(grid, cc.collision_cost.d_thr, false);
    auto p = MakePlanner(Config(PlannerVariant::kSearch));
    EXPECT_FALSE(p->Plan(rq, blocked));
  }
  const PlanningMap map = BuildPlanningMap(grid, 0.0, false);
  auto nominal_planner = MakePlanner(Config(PlannerVariant::kSearch));
  auto cc_planner = MakePlanner(cc);
  const PlanResult nominal = nominal_planner->Plan(rq, map);
  const PlanResult safe = cc_planner->Plan(rq, map);
  ASSERT_TRUE(nominal);
  ASSERT_TRUE(safe);
  EXPECT_GE(safe.min_clearance_m, nominal.min_clearance_m - 1e-9);
  EXPECT_LE(safe.collision_cost, nominal.collision_cost + 1e-9);
  EXPECT_TRUE(CheckTrajectory(safe.trajectory, map, cc.v_max, cc.a_max, nullptr));
  // It crosses the wall line inside the gap.
  bool crossed = false;
  for (double t = 0.0; t < safe.trajectory.duration(); t += 0.01) {
    const Eigen::Vector3d p = safe.trajectory.Sample(t).p;
    if (p.x() > 3.9 && p.x() < 4.1) {
      EXPECT_GT(p.y(), 2.7);
      EXPECT_LT(p.y(), 3.3);
      crossed = true;
    }
  }
  EXPECT_TRUE(crossed);
  // The reported collision cost is Jc of the returned trajectory.
  EXPECT_NEAR(safe.collision_cost,
              TrajectoryCollisionCost(safe.trajectory, map, cc.collision_cost,
                                      LatticeSamplesPerPrimitive(cc.v_max, cc.dt, 0.1)),
              1e-9);
}

TEST(CollisionCostTest, KeepsAwayFromAnObstacleNearTheStraightLine) {
  // A block just below the straight line from start to goal.
  OccupancyGrid grid(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(80, 50, 1), 0.1);
  for (int x = 30; x < 50; ++x) {
    for (int y = 10; y < 24; ++y) grid.Set({x, y, 0}, kOccupied);
  }
  const PlanningMap map = BuildPlanningMap(grid, 0.0, false);
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(0.8, 2.5, 0.0);
  rq.goal_p = Eigen::Vector3d(7.2, 2.5, 0.0);
  const PlanResult nominal = MakePlanner(Config(PlannerVariant::kSearch))->Plan(rq, map);
  const PlanResult safe = MakePlanner(Config(PlannerVariant::kSearchCollisionCost))->Plan(rq, map);
  PlannerConfig global = Config(PlannerVariant::kSearchCollisionCost);
  global.collision_cost.tunnel_radius = 1e9;
  const PlanResult safe_global = MakePlanner(global)->Plan(rq, map);
  ASSERT_TRUE(nominal);
  ASSERT_TRUE(safe);
  ASSERT_TRUE(safe_global);
  EXPECT_GT(nominal.collision_cost, 0.0);
  EXPECT_GE(safe.min_clearance_m, nominal.min_clearance_m - 1e-9);
  EXPECT_LT(safe.collision_cost, nominal.collision_cost);
  // The global search optimises the same cost over a superset of the tunnel.
  EXPECT_LE(safe_global.cost, safe.cost + 1e-9);
  EXPECT_GE(safe_global.min_clearance_m, nominal.min_clearance_m - 1e-9);
  // The nominal cost is Jq + rho T only; the safe one adds rho_c Jc.
  EXPECT_GT(safe.cost, nominal.cost);
}

TEST(CollisionCostTest, TunnelMaskIsTheFreeBallSweep) {
  OccupancyGrid grid(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(50, 50, 1), 0.1);
  grid.Set({25, 30, 0}, kOccupied);
  const PlanningMap map = BuildPlanningMap(grid, 0.0, false);
  Trajectory line;
  PolySegment s;
  s.duration = 1.0;
  s.coeffs.resize(3, 2);
  s.coeffs.col(0) = Eigen::Vector3d(1.05, 2.55, 0);
  s.coeffs.col(1) = Eigen::Vector3d(3.0, 0.0, 0);
  line.Append(s);
  const std::vector<std::uint8_t> mask = TunnelMask(map, line, 0.5);
  EXPECT_TRUE(mask[grid.Index({25, 25, 0})]);   // on the line
  EXPECT_TRUE(mask[grid.Index({25, 29, 0})]);   // 0.4 m away
  EXPECT_FALSE(mask[grid.Index({25, 30, 0})]);  // occupied
  EXPECT_FALSE(mask[grid.Index({25, 31, 0})]);  // 0.6 m away
  EXPECT_FALSE(mask[grid.Index({2, 25, 0})]);   // behind the start
  const std::vector<std::uint8_t> all = TunnelMask(map, line, 1e9);
  int n = 0;
  for (std::uint8_t m : all) n += m;
  EXPECT_EQ(n, 50 * 50 - 1);
}

}  // namespace
}  // namespace quadloop::planner
