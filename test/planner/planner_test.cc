// The Planner interface of the search variants: statuses, validity of every returned
// trajectory, determinism, configuration checks.
#include "planner/planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "planner/search_planner.h"

namespace quadloop::planner {
namespace {

PlannerConfig SmallConfig(ControlOrder control) {
  PlannerConfig c;
  c.control = control;
  c.u_max = 1.0;
  c.dt = 0.5;
  c.v_max = 1.5;
  c.a_max = 1.5;
  c.robot_radius = 0.1;
  c.goal_tolerance = 0.3;
  c.max_time_ms = 60000;
  return c;
}

OccupancyGrid RandomMap(std::uint64_t seed, int dim) {
  const Eigen::Vector3i size = dim == 2 ? Eigen::Vector3i(60, 60, 1) : Eigen::Vector3i(30, 30, 15);
  OccupancyGrid g(dim, Eigen::Vector3d::Zero(), size, 0.1);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> x(0, size.x() - 1), y(0, size.y() - 1), z(0, size.z() - 1);
  for (int k = 0; k < (dim == 2 ? 25 : 40); ++k) {  // random boxes
    const int x0 = x(rng), y0 = y(rng), z0 = dim == 3 ? z(rng) : 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int l = 0; l < (dim == 3 ? 4 : 1); ++l) g.Set({x0 + i, y0 + j, z0 + l}, kOccupied);
  }
  // Keep the corners used as start (0.35, 0.35, .) and goals clear.
  const std::vector<Eigen::Vector3d> keep = {
      {0.35, 0.35, 0.35}, {5.6, 5.5, 0.0}, {2.6, 2.7, 1.1}, {0.4, 0.3, 0.0}};
  for (int zc = 0; zc < size.z(); ++zc)
    for (int yc = 0; yc < size.y(); ++yc)
      for (int xc = 0; xc < size.x(); ++xc) {
        const Eigen::Vector3d p = g.CenterOf({xc, yc, zc});
        for (const Eigen::Vector3d& k : keep) {
          double d = 0.0;
          for (int i = 0; i < dim; ++i) d = std::max(d, std::abs(p[i] - k[i]));
          if (d < 0.45) g.Set({xc, yc, zc}, kFree);
        }
      }
  return g;
}

TEST(PlannerTest, StatusStrings) {
  EXPECT_STREQ(ToString(PlanStatus::kSuccess), "success");
  EXPECT_STREQ(ToString(PlanStatus::kInvalidStart), "invalid_start");
  EXPECT_STREQ(ToString(PlanStatus::kInvalidGoal), "invalid_goal");
  EXPECT_STREQ(ToString(PlanStatus::kNoPath), "no_path");
  EXPECT_STREQ(ToString(PlanStatus::kBudgetExhausted), "budget_exhausted");
  EXPECT_STREQ(ToString(PlanStatus::kOutrunsKnownFree), "outruns_known_free");
  EXPECT_STREQ(ToString(PlanStatus::kRestTailBlocked), "rest_tail_blocked");
}

TEST(PlannerTest, InvalidStartAndGoal) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(40, 40, 1), 0.1);
  g.Set({20, 20, 0}, kOccupied);
  const PlanningMap map = BuildPlanningMap(g, 0.1, false);
  auto planner = MakePlanner(SmallConfig(ControlOrder::kAcc));
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(0.5, 0.5, 0);
  rq.goal_p = Eigen::Vector3d(3.5, 3.5, 0);
  EXPECT_EQ(planner->Plan(rq, map).status, PlanStatus::kSuccess);
  PlanRequest bad = rq;
  bad.start_p = Eigen::Vector3d(2.05, 2.05, 0);  // in the obstacle
  EXPECT_EQ(planner->Plan(bad, map).status, PlanStatus::kInvalidStart);
  bad.start_p = Eigen::Vector3d(2.15, 2.05, 0);  // in its inflation
  EXPECT_EQ(planner->Plan(bad, map).status, PlanStatus::kInvalidStart);
  bad.start_p = Eigen::Vector3d(-1, 0.5, 0);  // outside the map
  EXPECT_EQ(planner->Plan(bad, map).status, PlanStatus::kInvalidStart);
  bad = rq;
  bad.start_v = Eigen::Vector3d(2.0, 0, 0);  // above v_max
  EXPECT_EQ(planner->Plan(bad, map).status, PlanStatus::kInvalidStart);
  bad = rq;
  bad.goal_p = Eigen::Vector3d(2.05, 2.05, 0);
  EXPECT_EQ(planner->Plan(bad, map).status, PlanStatus::kInvalidGoal);
  bad.goal_p = Eigen::Vector3d(5, 2, 0);
  const PlanResult r = planner->Plan(bad, map);
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  EXPECT_FALSE(r);
  // jrk control also rejects a start acceleration above a_max.
  auto jrk = MakePlanner(SmallConfig(ControlOrder::kJrk));
  bad = rq;
  bad.start_a = Eigen::Vector3d(0, -2.0, 0);
  EXPECT_EQ(jrk->Plan(bad, map).status, PlanStatus::kInvalidStart);
}

TEST(PlannerTest, BudgetExhaustedStatus) {
  const OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(200, 200, 1), 0.1);
  const PlanningMap map = BuildPlanningMap(g, 0.0, false);
  PlannerConfig c = SmallConfig(ControlOrder::kJrk);
  c.max_expansions = 20;
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(1, 1, 0);
  rq.goal_p = Eigen::Vector3d(19, 19, 0);
  const PlanResult r = MakePlanner(c)->Plan(rq, map);
  EXPECT_EQ(r.status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(r.expanded, 20);
}

TEST(PlannerTest, TrajectoriesAreCollisionFreeAndWithinLimits) {
  int successes = 0, runs = 0;
  for (int dim : {2, 3}) {
    for (const ControlOrder control : {ControlOrder::kAcc, ControlOrder::kJrk}) {
      for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const OccupancyGrid g = RandomMap(seed, dim);
        const PlanningMap map = BuildPlanningMap(g, 0.1, false);
        PlannerConfig c = SmallConfig(control);
        c.max_time_ms = 2000;  // unreachable goals end as budget_exhausted
        if (seed % 2 == 0) c.heuristic = HeuristicKind::kCheap;
        if (seed == 3 && dim == 2) c.samples = 2;
        auto planner = MakePlanner(c);
        PlanRequest rq;
        rq.start_p = Eigen::Vector3d(0.35, 0.35, dim == 3 ? 0.35 : 0.0);
        rq.goal_p = dim == 2 ? Eigen::Vector3d(5.6, 5.5, 0) : Eigen::Vector3d(2.6, 2.7, 1.1);
        rq.start_v = Eigen::Vector3d(0.5, 0.0, 0.0);
        if (!map.IsFree(rq.start_p) || !map.IsFree(rq.goal_p)) continue;
        ++runs;
        const PlanResult r = planner->Plan(rq, map);
        if (!r) continue;
        ++successes;
        const TrajectoryCheck chk = CheckTrajectoryDetailed(r.trajectory, map, c.v_max, c.a_max);
        EXPECT_TRUE(chk.collision_free)
            << "dim " << dim << " " << config::NameOf(control) << " seed " << seed;
        EXPECT_TRUE(chk.within_limits)
            << "dim " << dim << " " << config::NameOf(control) << " seed " << seed;
        // Dense sampling (1 ms) and the closed-form extrema of each segment.
        for (double t = 0.0; t <= r.trajectory.duration(); t += 0.001) {
          const TrajectorySample s = r.trajectory.Sample(t);
          ASSERT_TRUE(map.IsFree(s.p)) << "t " << t;
          ASSERT_LE(s.v.cwiseAbs().maxCoeff(), c.v_max + 1e-9);
          ASSERT_LE(s.a.cwiseAbs().maxCoeff(), c.a_max + 1e-9);
        }
        for (const PolySegment& seg : r.trajectory.segments()) {
          Primitive pr;
          pr.order = control;
          pr.dt = seg.duration;
          pr.start.p = seg.coeffs.col(0);
          pr.start.v = seg.coeffs.col(1);
          if (pr.order == ControlOrder::kJrk) {
            pr.start.a = 2.0 * seg.coeffs.col(2);
            pr.u = 6.0 * seg.coeffs.col(3);
          } else {
            pr.u = 2.0 * seg.coeffs.col(2);
          }
          EXPECT_TRUE(pr.WithinLimits(dim, c.v_max, c.a_max));
        }
        // Starts at the request, ends in the goal box, cost adds up.
        EXPECT_LT((r.trajectory.Sample(0).p - rq.start_p).norm(), 1e-9);
        const Eigen::Vector3d end = r.trajectory.Sample(r.trajectory.duration()).p;
        for (int i = 0; i < dim; ++i) {
          EXPECT_LE(std::abs(end[i] - rq.goal_p[i]), c.goal_tolerance + 1e-6);
        }
        EXPECT_GE(r.cost, c.rho * r.trajectory.duration() - 1e-9);
        EXPECT_GT(r.expanded, 0);
        EXPECT_GT(r.min_clearance_m, 0.0);
      }
    }
  }
  EXPECT_GE(successes, runs * 3 / 4);
  EXPECT_GE(runs, 16);
}

TEST(PlannerTest, Deterministic) {
  const PlanningMap map = BuildPlanningMap(RandomMap(9, 2), 0.1, false);
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(0.35, 0.35, 0);
  rq.goal_p = Eigen::Vector3d(5.6, 5.5, 0);
  PlannerConfig c = SmallConfig(ControlOrder::kJrk);
  auto p1 = MakePlanner(c);
  auto p2 = MakePlanner(c);
  const PlanResult a = p1->Plan(rq, map), b = p1->Plan(rq, map), d = p2->Plan(rq, map);
  ASSERT_TRUE(a);
  for (const PlanResult* r : {&b, &d}) {
    EXPECT_EQ(r->cost, a.cost);
    EXPECT_EQ(r->expanded, a.expanded);
    ASSERT_EQ(r->trajectory.segments().size(), a.trajectory.segments().size());
    for (std::size_t i = 0; i < a.trajectory.segments().size(); ++i) {
      EXPECT_EQ(r->trajectory.segments()[i].coeffs, a.trajectory.segments()[i].coeffs);
    }
  }
}

TEST(PlannerTest, StartInsideGoalBoxAndSmoothing) {
  const PlanningMap map = BuildPlanningMap(RandomMap(4, 2), 0.1, false);
  auto planner = MakePlanner(SmallConfig(ControlOrder::kAcc));
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(0.35, 0.35, 0.0);
  rq.goal_p = Eigen::Vector3d(0.4, 0.3, 0.0);
  const PlanResult r = planner->Plan(rq, map);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.cost, 0.0);
  EXPECT_EQ(r.trajectory.duration(), 0.0);

  PlannerConfig c = SmallConfig(ControlOrder::kAcc);
  c.smoothing = SearchSmoothing::kMinJerk;
  rq.goal_p = Eigen::Vector3d(5.6, 5.5, 0);
  const PlanResult s = MakePlanner(c)->Plan(rq, map);
  ASSERT_TRUE(s);
  EXPECT_TRUE(CheckTrajectory(s.trajectory, map, c.v_max, c.a_max, nullptr));
}

TEST(PlannerTest, ConfigValidation) {
  PlannerConfig c;
  EXPECT_NO_THROW(c.Validate());
  c.u_max = -1;
  try {
    c.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "u_max: -1: allowed > 0");
  }
  c = PlannerConfig{};
  c.variant = static_cast<PlannerVariant>(42);  // outside the table
  EXPECT_THROW(MakePlanner(c), std::invalid_argument);
  c = PlannerConfig{};
  c.collision_cost.d_thr = 0;
  try {
    c.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("collision_cost.d_thr: 0", 0), 0u);
  }
  c = PlannerConfig{};
  c.epsilon = 0.5;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = PlannerConfig{};
  c.heuristic = static_cast<HeuristicKind>(42);
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = PlannerConfig{};
  c.variant = PlannerVariant::kSearchCollisionCost;
  EXPECT_NE(MakePlanner(c), nullptr);
}

TEST(PlannerTest, WeightedAStarIsBoundedSuboptimal) {
  const PlanningMap map = BuildPlanningMap(RandomMap(2, 2), 0.1, false);
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(0.35, 0.35, 0);
  rq.goal_p = Eigen::Vector3d(5.6, 5.5, 0);
  PlannerConfig c = SmallConfig(ControlOrder::kAcc);
  const PlanResult opt = MakePlanner(c)->Plan(rq, map);
  c.epsilon = 2.0;
  const PlanResult w = MakePlanner(c)->Plan(rq, map);
  ASSERT_TRUE(opt);
  ASSERT_TRUE(w);
  EXPECT_GE(w.cost, opt.cost - 1e-9);
  EXPECT_LE(w.cost, 2.0 * opt.cost + 1e-9);
  EXPECT_LE(w.expanded, opt.expanded);
}

// goal_at_rest with a wall 0.6 m behind the goal: both search variants, acc and jrk, end at
// exact rest on a quintic after a lattice state at rest (within the tolerance) in the box; the
// same request without it arrives fast (so the option is what stops the vehicle).
TEST(PlannerTest, GoalAtRestEndsAtExactRest) {
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(60, 60, 1), 0.1);
  for (int y = 15; y <= 45; ++y) g.Set({36, y, 0}, kOccupied);  // x in [3.6, 3.7)
  const PlanningMap map = BuildPlanningMap(g, 0.1, false);
  int runs = 0;
  for (const PlannerVariant variant :
       {PlannerVariant::kSearch, PlannerVariant::kSearchCollisionCost}) {
    for (const ControlOrder control : {ControlOrder::kAcc, ControlOrder::kJrk}) {
      PlannerConfig c = SmallConfig(control);
      c.variant = variant;
      auto planner = MakePlanner(c);
      PlanRequest rq;
      rq.start_p = Eigen::Vector3d(0.3, 3.0, 0.0);
      rq.start_v = Eigen::Vector3d(0.7, 0.0, 0.0);
      rq.goal_p = Eigen::Vector3d(3.0, 3.05, 0.0);
      const std::string what = config::ToString(variant) + " " + config::ToString(control);
      const PlanResult any = planner->Plan(rq, map);
      ASSERT_TRUE(any) << what;
      const TrajectorySample any_end = any.trajectory.Sample(any.trajectory.duration());
      EXPECT_GT(any_end.v.norm(), 0.5) << what;

      rq.goal_at_rest = true;
      const PlanResult r = planner->Plan(rq, map);
      ASSERT_TRUE(r) << what << " " << ToString(r.status);
      ++runs;
      const Trajectory& t = r.trajectory;
      const TrajectorySample end = t.Sample(t.duration());
      EXPECT_LT(end.v.norm(), 1e-9) << what;
      EXPECT_LT(end.a.norm(), 1e-9) << what;
      EXPECT_LT((end.p - rq.goal_p).norm(), 1e-9) << what;  // the settle tail to the goal
      EXPECT_EQ(end.p.z(), rq.start_p.z());
      const TrajectoryCheck chk = CheckTrajectoryDetailed(t, map, c.v_max, c.a_max);
      EXPECT_TRUE(chk.collision_free && chk.within_limits) << what;
      // The tail is one quintic; where the lattice part ends (entering the box at rest), each
      // axis is within the rest tolerance (acc: u dt / 2 = 0.25 m/s, jrk: u dt^2 / 2 = 0.125
      // m/s and u dt / 2 = 0.25 m/s^2 with u = 1, dt = 0.5).
      ASSERT_GE(t.segments().size(), 2u);
      EXPECT_EQ(t.segments().back().coeffs.cols(), 6);
      const double t_box = t.duration() - t.segments().back().duration;
      const TrajectorySample entry = t.Sample(t_box - 1e-12);
      const double v_tol = control == ControlOrder::kAcc ? 0.25 : 0.125;
      EXPECT_LE(entry.v.cwiseAbs().maxCoeff(), v_tol + 1e-6) << what;
      if (control == ControlOrder::kJrk) {
        EXPECT_LE(entry.a.cwiseAbs().maxCoeff(), 0.25 + 1e-6) << what;
      }
      for (int i = 0; i < 2; ++i) {
        EXPECT_LE(std::abs(entry.p[i] - rq.goal_p[i]), c.goal_tolerance + 1e-9) << what;
      }
      EXPECT_GT(r.cost, any.cost) << what;
      // The cost includes the tail's effort and time.
      EXPECT_GE(r.cost, c.rho * t.duration() - 1e-9) << what;
    }
  }
  EXPECT_EQ(runs, 4);
}

}  // namespace
}  // namespace quadloop::planner
