// Heuristics: admissible (never above the optimal cost-to-go found by search in open space) and
// consistent along every lattice edge.
#include "planner/heuristic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "planner/lattice_search.h"
#include "planner/primitive.h"

namespace quadloop::planner {
namespace {

struct DynamicsCase {
  ControlOrder order;
  double u_max, v_max, a_max;
};

HeuristicParams Params(const DynamicsCase& s, HeuristicKind kind, const Eigen::Vector3d& goal) {
  HeuristicParams hp;
  hp.dim = 2;
  hp.order = s.order;
  hp.kind = kind;
  hp.dt = 0.5;
  hp.v_max = s.v_max;
  hp.rho = 2.0;  // small rho: the effort term matters
  hp.goal_tolerance = 0.25;
  hp.goal = goal;
  return hp;
}

TEST(HeuristicTest, LqmtNeverExceedsOptimalCostInOpenSpace) {
  // Open 2-D space (big enough that the walls never matter), goal in the middle.
  const OccupancyGrid grid(2, Eigen::Vector3d(-15, -15, 0), Eigen::Vector3i(300, 300, 1), 0.1);
  const Eigen::Vector3d goal(0.0, 0.0, 0.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), unit(-1.0, 1.0);
  int compared = 0;
  for (const DynamicsCase& s : {DynamicsCase{ControlOrder::kAcc, 1.0, 2.0, 1.0},
                                DynamicsCase{ControlOrder::kJrk, 1.0, 2.0, 1.0}}) {
    const HeuristicParams hp = Params(s, HeuristicKind::kLqmt, goal);
    LatticeSearch search;
    LatticeSearchOptions opt;
    opt.dim = 2;
    opt.order = s.order;
    opt.axis_controls = AxisControlValues(s.u_max, 1, 1e9);
    opt.dt = hp.dt;
    opt.v_max = s.v_max;
    opt.a_max = s.a_max;
    opt.rho = hp.rho;
    opt.goal_tolerance = hp.goal_tolerance;
    opt.heuristic = HeuristicKind::kCheap;  // optimal reference with the weaker heuristic
    opt.max_expansions = 2000000;
    opt.max_time_ms = 60000;
    for (int k = 0; k < 25; ++k) {
      PrimitiveState st;
      st.p = Eigen::Vector3d(pos(rng), pos(rng), 0.0);
      // Velocities/accelerations on the lattice grid of the start are arbitrary reals here.
      st.v = Eigen::Vector3d(s.v_max * unit(rng), s.v_max * unit(rng), 0.0);
      if (s.order == ControlOrder::kJrk) {
        st.a = Eigen::Vector3d(s.a_max * unit(rng), s.a_max * unit(rng), 0.0);
      }
      const LatticeSearchResult r = search.Search(st, goal, grid, opt);
      if (r.status != PlanStatus::kSuccess) continue;  // e.g. an infeasible braking state
      const double h = LqmtHeuristic(hp, st.p.data(), st.v.data(), st.a.data());
      const double h_steps = LqmtStepsHeuristic(hp, st.p.data(), st.v.data(), st.a.data());
      const double h_cheap = CheapHeuristic(hp, st.p.data());
      EXPECT_LE(h_steps, r.cost + 1e-9)
          << "start " << st.p.transpose() << " v " << st.v.transpose();
      // cheap <= lqmt (continuous T) <= lqmt_steps (whole steps).
      EXPECT_LE(h_cheap, h + 1e-12);
      EXPECT_LE(h, h_steps + 1e-9);
      ++compared;
    }
  }
  EXPECT_GE(compared, 40);
}

TEST(HeuristicTest, ConsistentAlongLatticeEdges) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-5.0, 5.0), unit(-1.0, 1.0);
  const Eigen::Vector3d goal(0.5, -0.5, 0.0);
  int edges = 0;
  for (const DynamicsCase& s : {DynamicsCase{ControlOrder::kAcc, 1.0, 2.0, 1.0},
                                DynamicsCase{ControlOrder::kJrk, 1.0, 2.0, 1.0}}) {
    for (HeuristicKind kind :
         {HeuristicKind::kCheap, HeuristicKind::kLqmt, HeuristicKind::kLqmtSteps}) {
      const HeuristicParams hp = Params(s, kind, goal);
      const std::vector<Eigen::Vector3d> controls = ControlSet(2, s.u_max, 1, 1e9);
      for (int k = 0; k < 300; ++k) {
        Primitive pr;
        pr.order = s.order;
        pr.dt = hp.dt;
        pr.start.p = Eigen::Vector3d(pos(rng), pos(rng), 0.0);
        pr.start.v = Eigen::Vector3d(s.v_max * unit(rng), s.v_max * unit(rng), 0.0);
        if (s.order == ControlOrder::kJrk) {
          pr.start.a = Eigen::Vector3d(s.a_max * unit(rng), s.a_max * unit(rng), 0.0);
        }
        for (const Eigen::Vector3d& u : controls) {
          pr.u = u;
          if (!pr.WithinLimits(2, s.v_max, s.a_max)) continue;
          const PrimitiveState e = pr.Evaluate(pr.dt);
          const double c = pr.ControlCost() + hp.rho * pr.dt;
          const double h0 = Heuristic(hp, pr.start.p.data(), pr.start.v.data(), pr.start.a.data());
          const double h1 = Heuristic(hp, e.p.data(), e.v.data(), e.a.data());
          EXPECT_LE(h0, c + h1 + 1e-9);
          ++edges;
        }
      }
    }
  }
  EXPECT_GT(edges, 1000);
}

TEST(HeuristicTest, ZeroInsideTheGoalBoxOnly) {
  const HeuristicParams hp = Params(DynamicsCase{ControlOrder::kAcc, 1, 2, 1}, HeuristicKind::kLqmt,
                                    Eigen::Vector3d::Zero());
  const double zero[3] = {0, 0, 0};
  const double inside[3] = {0.25, -0.25, 7.0};  // z is ignored in 2-D
  const double outside[3] = {0.26, 0.0, 0.0};
  EXPECT_TRUE(InGoalBox(hp, inside));
  EXPECT_EQ(LqmtHeuristic(hp, inside, zero, zero), 0.0);
  EXPECT_EQ(LqmtStepsHeuristic(hp, inside, zero, zero), 0.0);
  EXPECT_FALSE(InGoalBox(hp, outside));
  EXPECT_GT(LqmtHeuristic(hp, outside, zero, zero), 0.0);
  EXPECT_GT(LqmtStepsHeuristic(hp, outside, zero, zero), 0.0);
  EXPECT_EQ(MinStepsToGoal(hp, outside), 1);
  EXPECT_DOUBLE_EQ(CheapHeuristic(hp, outside), hp.rho * hp.dt);
}

// The continuous lqmt bound (closed-form quartic for acc, sextic root finding for jrk) is the
// minimum of J(T) over T >= k_min dt: compared with a dense scan of J plus golden-section
// refinement around the best scanned point, in 2-D and 3-D, with states inside and outside the
// goal slabs of some axes (so that J has several smooth pieces).
TEST(HeuristicTest, LqmtIsTheContinuousMinimumOverT) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-6.0, 6.0), unit(-1.0, 1.0), rho(0.5, 20.0);
  int compared = 0, interior = 0;
  for (ControlOrder order : {ControlOrder::kAcc, ControlOrder::kJrk}) {
    for (int k = 0; k < 400; ++k) {
      HeuristicParams hp;
      hp.dim = k % 2 == 0 ? 2 : 3;
      hp.order = order;
      hp.kind = HeuristicKind::kLqmt;
      hp.dt = k % 3 == 0 ? 1.0 : 0.4;
      hp.v_max = 2.0;
      hp.rho = rho(rng);
      hp.goal_tolerance = 0.3;
      hp.goal = Eigen::Vector3d(0.2, -0.1, 0.4);
      double p[3], v[3], a[3];
      for (int i = 0; i < 3; ++i) {
        // Some axes start inside their slab.
        p[i] = (k + i) % 4 == 0 ? hp.goal[i] + 0.2 * unit(rng) : pos(rng);
        v[i] = 2.0 * unit(rng);
        a[i] = order == ControlOrder::kJrk ? 1.5 * unit(rng) : 0.0;
      }
      const int k_min = MinStepsToGoal(hp, p);
      if (k_min == 0) continue;
      const double t_lo = k_min * hp.dt;
      const double j_lo = LqmtCostAt(hp, p, v, a, t_lo);
      const double t_hi = j_lo / hp.rho;
      double best_t = t_lo, best = j_lo;
      const int n = 20000;
      for (int s = 0; s <= n; ++s) {
        const double t = t_lo + (t_hi - t_lo) * s / n;
        const double j = LqmtCostAt(hp, p, v, a, t);
        if (j < best) {
          best = j;
          best_t = t;
        }
      }
      // Golden-section refinement on the bracket around the best scanned point.
      double lo = std::max(t_lo, best_t - (t_hi - t_lo) / n);
      double hi = std::min(t_hi, best_t + (t_hi - t_lo) / n);
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      for (int it = 0; it < 100; ++it) {
        const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
        if (LqmtCostAt(hp, p, v, a, x1) < LqmtCostAt(hp, p, v, a, x2)) {
          hi = x2;
        } else {
          lo = x1;
        }
      }
      best = std::min(best, LqmtCostAt(hp, p, v, a, 0.5 * (lo + hi)));
      const double h = LqmtHeuristic(hp, p, v, a);
      EXPECT_LE(h, best + 1e-9 * std::max(1.0, best)) << "k " << k;
      EXPECT_GE(h, best - 1e-7 * std::max(1.0, best)) << "k " << k;
      EXPECT_LE(h, LqmtStepsHeuristic(hp, p, v, a) + 1e-9) << "k " << k;
      ++compared;
      if (best < j_lo - 1e-6) ++interior;  // the minimum is not at T = k_min dt
    }
  }
  EXPECT_GE(compared, 600);
  EXPECT_GE(interior, 100);
}

}  // namespace
}  // namespace quadloop::planner
