// Path-based baseline (planner/path_based_planner.h): grid A* -> shortcut -> polynomial.
#include "planner/path_based_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "planner/grid_search.h"
#include "planner/map_file.h"

namespace quadloop::planner {
namespace {

PlannerConfig BaseConfig(double v_max, double a_max) {
  PlannerConfig c;
  c.variant = PlannerVariant::kPathBased;
  c.v_max = v_max;
  c.a_max = a_max;
  c.robot_radius = 0.25;
  c.max_time_ms = 1e6;  // tests check plans, not speed (sanitizer builds, shared machine)
  return c;
}

// Properties every successful plan has.
void ExpectValidPlan(const PlanResult& r, const PlanRequest& q, const PlanningMap& map,
                     const PlannerConfig& c) {
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << ToString(r.status);
  const Trajectory& t = r.trajectory;
  ASSERT_FALSE(t.empty());
  const TrajectorySample s0 = t.Sample(0.0), s1 = t.Sample(t.duration());
  const int dim = map.dim();
  EXPECT_LT((s0.p - q.start_p).norm(), 1e-8);
  EXPECT_LT((s0.v.head(dim) - q.start_v.head(dim)).norm(), 1e-8);
  EXPECT_LT((s1.p.head(dim) - q.goal_p.head(dim)).norm(), 1e-8);
  EXPECT_LT(s1.v.norm(), 1e-8);
  EXPECT_LT(s1.a.norm(), 1e-8);
  const TrajectoryCheck check = CheckTrajectoryDetailed(t, map, c.v_max, c.a_max);
  EXPECT_TRUE(check.collision_free);
  EXPECT_TRUE(check.within_limits) << check.max_speed << " " << check.max_acc;
  // Free on the inflated map: every sampled cell centre is more than r from raw obstacles.
  EXPECT_GT(r.min_clearance_m, c.robot_radius);
  EXPECT_DOUBLE_EQ(r.min_clearance_m, check.min_clearance_m);
  const int order = c.control == ControlOrder::kJrk ? 3 : 2;
  EXPECT_NEAR(r.cost, IntegralSquaredDerivative(t, order) + c.rho * t.duration(), 1e-9 * r.cost);
  EXPECT_GE(r.collision_cost, 0.0);
  EXPECT_GT(r.expanded, 0);
  EXPECT_GT(r.planning_ms, 0.0);
  if (dim == 2) {
    for (double tt = 0; tt <= t.duration(); tt += 0.1) EXPECT_EQ(t.Sample(tt).p.z(), q.start_p.z());
  }
}

TEST(PathBasedPlannerTest, BenchmarkCorridorMap) {
  const MapFile f = LoadMapFile(std::string(QUADLOOP_MAPS_DIR) + "/corridor.yaml");
  for (const SmoothingOrder order : {SmoothingOrder::kMinSnap, SmoothingOrder::kMinJerk}) {
    PlannerConfig c = BaseConfig(1.0, 1.0);
    c.path_based.order = order;
    const PlanningMap map = BuildPlanningMap(f.grid, c.robot_radius, false);
    PlanRequest q;
    q.start_p = f.start;
    q.goal_p = f.goal;
    const std::unique_ptr<Planner> planner = MakePlanner(c);  // the variant switch
    const PlanResult r = planner->Plan(q, map);
    ExpectValidPlan(r, q, map, c);
    // Slower than the straight-line lower bound at v_max.
    EXPECT_GT(r.trajectory.duration(), (f.goal - f.start).norm() / c.v_max);
    std::printf("corridor %s: T %.2f s, cost %.1f, expanded %lld, %.1f ms, clearance %.2f m\n",
                config::NameOf(order), r.trajectory.duration(), r.cost,
                static_cast<long long>(r.expanded), r.planning_ms, r.min_clearance_m);
  }
}

TEST(PathBasedPlannerTest, BenchmarkSkirMapFromMovingStart) {
  const MapFile f = LoadMapFile(std::string(QUADLOOP_MAPS_DIR) + "/skir.yaml");
  PlannerConfig c = BaseConfig(2.0, 1.0);
  c.control = ControlOrder::kJrk;
  c.path_based.connectivity = 26;
  const PlanningMap map = BuildPlanningMap(f.grid, c.robot_radius, false);
  PlanRequest q;
  q.start_p = f.start;
  q.start_v = Eigen::Vector3d(1, 0, 0);
  q.goal_p = f.goal;
  const PlanResult r = MakePathBasedPlanner(c)->Plan(q, map);
  ExpectValidPlan(r, q, map, c);
  std::printf("skir: T %.2f s, cost %.1f, expanded %lld, %.1f ms, clearance %.2f m\n",
              r.trajectory.duration(), r.cost, static_cast<long long>(r.expanded), r.planning_ms,
              r.min_clearance_m);
}

PlanningMap RandomBlocks(std::uint64_t seed, double radius) {
  std::mt19937_64 rng(seed);
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(100, 60, 1), 0.1);
  for (int x = 0; x < 100; ++x) g.Set({x, 0, 0}, kOccupied), g.Set({x, 59, 0}, kOccupied);
  for (int y = 0; y < 60; ++y) g.Set({0, y, 0}, kOccupied), g.Set({99, y, 0}, kOccupied);
  for (int b = 0; b < 12; ++b) {
    const int x0 = 10 + static_cast<int>(rng() % 75), y0 = static_cast<int>(rng() % 50);
    const int w = 2 + static_cast<int>(rng() % 6), h = 3 + static_cast<int>(rng() % 15);
    for (int x = x0; x < x0 + w; ++x) {
      for (int y = y0; y < std::min(59, y0 + h); ++y) g.Set({x, y, 0}, kOccupied);
    }
  }
  return BuildPlanningMap(g, radius, false);
}

// Whenever the plan succeeds it is valid; and it succeeds on most maps where a path exists.
TEST(PathBasedPlannerTest, RandomMapsPlansAreCollisionFree) {
  PlannerConfig c = BaseConfig(2.0, 2.0);
  c.robot_radius = 0.2;
  const std::unique_ptr<Planner> planner = MakePathBasedPlanner(c);
  std::mt19937_64 rng(123);
  int reachable = 0, success = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const PlanningMap map = RandomBlocks(1000 + trial, c.robot_radius);
    PlanRequest q;
    q.start_p = Eigen::Vector3d(0.5, 0.5 + 0.1 * (rng() % 50), 1.0);
    q.goal_p = Eigen::Vector3d(9.4, 0.5 + 0.1 * (rng() % 50), 1.0);
    if (!map.IsFree(q.start_p) || !map.IsFree(q.goal_p)) continue;
    GridSearchOptions o;
    if (!GridAStar(map, q.start_p, q.goal_p, o)) {
      EXPECT_EQ(planner->Plan(q, map).status, PlanStatus::kNoPath);
      continue;
    }
    ++reachable;
    q.start_v = Eigen::Vector3d(0.3, -0.2, 0.0);
    const PlanResult r = planner->Plan(q, map);
    if (r) {
      ++success;
      ExpectValidPlan(r, q, map, c);
    }
  }
  EXPECT_GT(reachable, 15);
  EXPECT_GE(success, 0.8 * reachable);
}

TEST(PathBasedPlannerTest, StatusesForInvalidQueries) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(50, 50, 1), 0.1);
  for (int y = 0; y < 50; ++y) g.Set({25, y, 0}, kOccupied);  // wall cuts the map in two
  const PlannerConfig c = BaseConfig(1.0, 1.0);
  const PlanningMap map = BuildPlanningMap(g, c.robot_radius, false);
  const std::unique_ptr<Planner> planner = MakePathBasedPlanner(c);
  PlanRequest q;
  q.start_p = Eigen::Vector3d(1, 1, 0);
  q.goal_p = Eigen::Vector3d(2, 4, 0);
  EXPECT_EQ(planner->Plan(q, map).status, PlanStatus::kSuccess);
  q.goal_p = Eigen::Vector3d(2.5, 4, 0);
  EXPECT_EQ(planner->Plan(q, map).status, PlanStatus::kInvalidGoal);
  q.goal_p = Eigen::Vector3d(4, 4, 0);
  const PlanResult blocked = planner->Plan(q, map);
  EXPECT_EQ(blocked.status, PlanStatus::kNoPath);
  EXPECT_FALSE(blocked);
  EXPECT_TRUE(blocked.trajectory.empty());
  q.start_p = Eigen::Vector3d(-1, 1, 0);
  EXPECT_EQ(planner->Plan(q, map).status, PlanStatus::kInvalidStart);
  q.start_p = Eigen::Vector3d(1, 1, 0);
  q.start_v = Eigen::Vector3d(1.5, 0, 0);  // faster than v_max
  EXPECT_EQ(planner->Plan(q, map).status, PlanStatus::kInvalidStart);
  PlannerConfig budget = c;
  budget.max_expansions = 5;
  q.start_v.setZero();
  q.goal_p = Eigen::Vector3d(2, 4, 0);
  EXPECT_EQ(MakePathBasedPlanner(budget)->Plan(q, map).status, PlanStatus::kBudgetExhausted);
  PlannerConfig no_time = c;
  no_time.max_time_ms = 1e-9;
  EXPECT_EQ(MakePathBasedPlanner(no_time)->Plan(q, map).status, PlanStatus::kBudgetExhausted);
  PlannerConfig bad = c;
  bad.path_based.order = static_cast<SmoothingOrder>(42);  // outside the table
  EXPECT_THROW(MakePathBasedPlanner(bad), std::invalid_argument);
}

// An L-shaped corridor: the polynomial through the shortcut waypoints swings wide at the corner
// and collides; splitting the colliding segments fixes it. Without refinements the plan fails.
TEST(PathBasedPlannerTest, RefinementRepairsCollidingSegments) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(120, 120, 1), 0.1, kOccupied);
  for (int x = 1; x < 110; ++x) {
    for (int y = 1; y < 9; ++y) g.Set({x, y, 0}, kFree);  // horizontal leg, 0.8 m wide
  }
  for (int x = 102; x < 110; ++x) {
    for (int y = 1; y < 119; ++y) g.Set({x, y, 0}, kFree);  // vertical leg
  }
  PlannerConfig c = BaseConfig(3.0, 3.0);
  c.robot_radius = 0.2;
  const PlanningMap map = BuildPlanningMap(g, c.robot_radius, false);
  PlanRequest q;
  q.start_p = Eigen::Vector3d(0.5, 0.5, 0);
  q.goal_p = Eigen::Vector3d(10.5, 11.5, 0);
  c.path_based.max_refinements = 0;
  const PlanResult none = MakePathBasedPlanner(c)->Plan(q, map);
  c.path_based.max_refinements = 20;
  const PlanResult refined = MakePathBasedPlanner(c)->Plan(q, map);
  EXPECT_EQ(none.status, PlanStatus::kNoPath);
  ExpectValidPlan(refined, q, map, c);
}

// goal_at_rest needs nothing from the path-based planner: its polynomial already ends at rest
// at the goal, so the option leaves the plan as it is (bit for bit) and that plan is at rest.
TEST(PathBasedPlannerTest, GoalAtRestIsWhatItAlwaysDoes) {
  PlannerConfig c = BaseConfig(2.0, 2.0);
  c.robot_radius = 0.2;
  const std::unique_ptr<Planner> planner = MakePathBasedPlanner(c);
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const PlanningMap map = RandomBlocks(2000 + trial, c.robot_radius);
    PlanRequest q;
    q.start_p = Eigen::Vector3d(0.5, 2.5, 1.0);
    q.start_v = Eigen::Vector3d(0.7, 0.3, 0.0);
    q.goal_p = Eigen::Vector3d(9.3, 3.05, 1.0);
    if (!map.IsFree(q.start_p) || !map.IsFree(q.goal_p)) continue;
    const PlanResult any = planner->Plan(q, map);
    q.goal_at_rest = true;
    const PlanResult rest = planner->Plan(q, map);
    ASSERT_EQ(any.status, rest.status);
    if (!rest) continue;
    ++checked;
    ExpectValidPlan(rest, q, map, c);  // ends at the goal with |v|, |a| < 1e-8
    ASSERT_EQ(any.trajectory.segments().size(), rest.trajectory.segments().size());
    for (std::size_t k = 0; k < any.trajectory.segments().size(); ++k) {
      EXPECT_EQ(any.trajectory.segments()[k].coeffs, rest.trajectory.segments()[k].coeffs);
    }
  }
  EXPECT_GE(checked, 3);
}

}  // namespace
}  // namespace quadloop::planner
