// Eq. 5.7, the velocity term of the collision cost (CollisionCostConfig::rho_v): it slows a
// trajectory that heads at a wall and leaves one that runs parallel to a wall as it was.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/planner.h"
#include "planner/search_planner.h"

namespace quadloop::planner {
namespace {

// The velocity term alone: rho_c = 0, so every difference from the nominal plan is rho_v's.
PlannerConfig Config(double rho_v) {
  PlannerConfig c;
  c.variant = PlannerVariant::kSearchCollisionCost;
  c.control = ControlOrder::kAcc;
  c.u_max = 1.0;
  c.dt = 0.5;
  c.v_max = 2.0;
  c.a_max = 2.0;
  c.rho = 10.0;
  c.goal_tolerance = 0.3;
  c.robot_radius = 0.0;
  c.heuristic = HeuristicKind::kLqmt;
  c.max_time_ms = 60000;
  c.max_expansions = 5000000;
  c.collision_cost.f_max = 1.0;
  c.collision_cost.d_thr = 1.0;
  c.collision_cost.k = 2.0;
  c.collision_cost.rho_c = 0.0;
  c.collision_cost.rho_v = rho_v;
  c.collision_cost.tunnel_radius = 1.0;
  return c;
}

// The potential reaches 2 m out: the whole braking distance toward the end wall (v_max^2 /
// (2 a_max) = 1 m before the goal) lies inside it. The side walls, 1.5 m away, add U along the
// corridor's axis but no slope along it.
PlannerConfig WallConfig(double rho_v) {
  PlannerConfig c = Config(rho_v);
  c.collision_cost.d_thr = 2.0;
  c.collision_cost.tunnel_radius = 1e9;
  c.u_max = 2.0;
  c.samples = 2;
  return c;
}

// 12 x 4 m at 0.1 m: side walls at y < 0.5 and y >= 3.5, and (end_wall) a wall at x >= 10.
OccupancyGrid Corridor(bool end_wall) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(120, 40, 1), 0.1);
  for (int x = 0; x < 120; ++x) {
    for (int y = 0; y < 40; ++y) {
      if (y < 5 || y >= 35 || (end_wall && x >= 100)) g.Set({x, y, 0}, kOccupied);
    }
  }
  return g;
}

// Largest speed of the trajectory where x >= x_from.
double MaxSpeedBeyond(const Trajectory& traj, double x_from) {
  double v = 0.0;
  for (double t = 0.0; t <= traj.duration(); t += 0.005) {
    const TrajectorySample s = traj.Sample(t);
    if (s.p.x() >= x_from) v = std::max(v, s.v.norm());
  }
  return v;
}

TEST(VelocityPenaltyTest, GradientGridIsTheSlopeOfThePotential) {
  // U grows toward the end wall along +x and is constant along y away from the side walls.
  const PlanningMap map = BuildPlanningMap(Corridor(true), 0.0, false);
  const CollisionCostConfig cc = Config(1.0).collision_cost;
  const std::vector<float> u = CollisionPotentialGrid(map, cc);
  const std::vector<float> g = CollisionPotentialGradientGrid(map, u);
  ASSERT_EQ(g.size(), 3 * u.size());
  const OccupancyGrid& grid = map.inflated;
  // Cell (95, 20): 0.5 m from the wall (centre to centre), U = (1 - d)^2, dU/dx = 2 (1 - d).
  const std::size_t i = static_cast<std::size_t>(grid.Index({95, 20, 0}));
  const double d = map.inflated_distance_m[i];
  EXPECT_NEAR(g[3 * i], 2.0 * (1.0 - d), 0.02);
  EXPECT_EQ(g[3 * i + 1], 0.0f);
  EXPECT_EQ(g[3 * i + 2], 0.0f);
  // Out of reach of every wall: no slope.
  const std::size_t far = static_cast<std::size_t>(grid.Index({50, 20, 0}));
  EXPECT_EQ(g[3 * far], 0.0f);
  EXPECT_EQ(g[3 * far + 1], 0.0f);
}

TEST(VelocityPenaltyTest, SlowsATrajectoryHeadingAtAWall) {
  const PlanningMap map = BuildPlanningMap(Corridor(true), 0.0, false);
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(1.0, 2.0, 0.0);
  rq.goal_p = Eigen::Vector3d(9.2, 2.0, 0.0);  // 0.8 m before the wall
  rq.goal_at_rest = true;
  const PlanResult nominal = MakePlanner(WallConfig(0.0))->Plan(rq, map);
  // Jv of the nominal approach is about U(goal) times the speed there (~0.1): rho_v has to be
  // of order 10 rho before slowing down pays for the time it costs.
  const PlanResult slowed = MakePlanner(WallConfig(100.0))->Plan(rq, map);
  ASSERT_TRUE(nominal);
  ASSERT_TRUE(slowed);
  // Where the potential is on (x >= 8: clearance < d_thr) it arrives slower, and later.
  const double v_nominal = MaxSpeedBeyond(nominal.trajectory, 8.0);
  const double v_slowed = MaxSpeedBeyond(slowed.trajectory, 8.0);
  EXPECT_LT(v_slowed, v_nominal - 0.2) << "nominal " << v_nominal << " slowed " << v_slowed;
  EXPECT_GT(slowed.trajectory.duration(), nominal.trajectory.duration());
  // The penalty is part of the cost, which therefore grows.
  EXPECT_GT(slowed.cost, nominal.cost);
  // A larger weight slows it too (not necessarily more: the lattice's speeds are discrete).
  const PlanResult slower = MakePlanner(WallConfig(500.0))->Plan(rq, map);
  ASSERT_TRUE(slower);
  EXPECT_LT(MaxSpeedBeyond(slower.trajectory, 8.0), v_nominal - 0.2);
  EXPECT_GT(slower.trajectory.duration(), nominal.trajectory.duration());
}

TEST(VelocityPenaltyTest, LeavesATrajectoryParallelToAWallAlone) {
  // 0.75 m from the lower wall all the way (U > 0, its slope across the line of flight); the
  // weight that slowed the approach to the end wall above.
  const PlanningMap map = BuildPlanningMap(Corridor(false), 0.0, false);
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(1.0, 1.2, 0.0);
  rq.goal_p = Eigen::Vector3d(10.0, 1.2, 0.0);
  rq.goal_at_rest = true;
  const PlanResult nominal = MakePlanner(WallConfig(0.0))->Plan(rq, map);
  const PlanResult penalised = MakePlanner(WallConfig(500.0))->Plan(rq, map);
  ASSERT_TRUE(nominal);
  ASSERT_TRUE(penalised);
  EXPECT_GT(nominal.collision_cost, 0.0);  // it does fly inside the potential
  EXPECT_GT(nominal.trajectory.duration(), 5.0);
  ASSERT_EQ(nominal.trajectory.segments().size(), penalised.trajectory.segments().size());
  for (std::size_t k = 0; k < nominal.trajectory.segments().size(); ++k) {
    const PolySegment& a = nominal.trajectory.segments()[k];
    const PolySegment& b = penalised.trajectory.segments()[k];
    EXPECT_EQ(a.duration, b.duration);
    EXPECT_TRUE(a.coeffs == b.coeffs) << "segment " << k;
  }
  EXPECT_DOUBLE_EQ(nominal.cost, penalised.cost);
}

}  // namespace
}  // namespace quadloop::planner
