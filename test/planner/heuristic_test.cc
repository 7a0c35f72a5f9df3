// Heuristics: admissible (never above the optimal cost-to-go found by search in open space) and
// consistent along every lattice edge.
#include "planner/heuristic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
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
  // The cheap bound's relaxed dynamics, as LatticeSearch sets them (largest |u| = u_max).
  hp.a_bound = s.order == ControlOrder::kJrk ? s.a_max : std::min(s.u_max, s.a_max);
  hp.j_bound = s.order == ControlOrder::kJrk ? s.u_max : 0.0;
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
      const double h_cheap = CheapHeuristic(hp, st.p.data(), st.v.data(), st.a.data());
      EXPECT_LE(h_steps, r.cost + 1e-9)
          << "start " << st.p.transpose() << " v " << st.v.transpose();
      EXPECT_LE(h_cheap, r.cost + 1e-9)
          << "start " << st.p.transpose() << " v " << st.v.transpose();
      // The cheap reference's optimum is the optimum: the lqmt_steps search finds the same cost.
      LatticeSearchOptions opt_lqmt = opt;
      opt_lqmt.heuristic = HeuristicKind::kLqmtSteps;
      EXPECT_NEAR(search.Search(st, goal, grid, opt_lqmt).cost, r.cost, 1e-9);
      // The velocity-only step bound <= cheap; lqmt (continuous T) <= lqmt_steps (whole steps).
      EXPECT_LE(hp.rho * hp.dt * MinStepsToGoal(hp, st.p.data()), h_cheap + 1e-12);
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

// The rest bound of `s` on `dim` axes (lqmt_steps with the lattice's rest tolerances), the same
// bound with a free end state, and the lattice's inputs.
struct RestBounds {
  HeuristicParams rest, free_end;
  std::vector<double> axis;
  std::vector<Eigen::Vector3d> controls;
};
RestBounds MakeRestBounds(const DynamicsCase& s, int dim, const Eigen::Vector3d& goal) {
  RestBounds b;
  b.rest = Params(s, HeuristicKind::kLqmtSteps, goal);
  b.rest.dim = dim;
  b.axis = AxisControlValues(s.u_max, 1, 1e9);
  LatticeRestTolerances(b.axis, b.rest.dt, s.order, &b.rest.rest_speed, &b.rest.rest_acc);
  b.free_end = b.rest;
  b.free_end.rest_speed = -1.0;
  b.controls = ControlSet(dim, s.u_max, 1, 1e9);
  return b;
}

// A primitive of `s` from a random state: p in [-3, 3], |v_i| <= v_max, |a_i| <= a_max (jrk).
Primitive RandomStart(const DynamicsCase& s, int dim, double dt, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-3.0, 3.0), unit(-1.0, 1.0);
  Primitive pr;
  pr.order = s.order;
  pr.dt = dt;
  if (dim == 3) {
    pr.start.p = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
    pr.start.v = s.v_max * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    if (s.order == ControlOrder::kJrk) {
      pr.start.a = s.a_max * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    }
  } else {
    pr.start.p = Eigen::Vector3d(pos(rng), pos(rng), 0.0);
    pr.start.v = s.v_max * Eigen::Vector3d(unit(rng), unit(rng), 0.0);
    if (s.order == ControlOrder::kJrk)
      pr.start.a = s.a_max * Eigen::Vector3d(unit(rng), unit(rng), 0.0);
  }
  return pr;
}

// At pr.start the rest bound is at least the free-end bound and at most c + h(end) along every
// lattice edge from it (consistency). Returns the rest bound there; adds the edges checked.
double ExpectConsistentAlongEdges(const RestBounds& b, const DynamicsCase& s, int dim, Primitive pr,
                                  int* edges) {
  const double* p0 = pr.start.p.data();
  const double* v0 = pr.start.v.data();
  const double* a0 = pr.start.a.data();
  const double h0 = LqmtStepsHeuristic(b.rest, p0, v0, a0);
  EXPECT_GE(h0, LqmtStepsHeuristic(b.free_end, p0, v0, a0) - 1e-9);
  for (const Eigen::Vector3d& u : b.controls) {
    pr.u = u;
    if (!pr.WithinLimits(dim, s.v_max, s.a_max)) continue;
    const PrimitiveState e = pr.Evaluate(pr.dt);
    const double c = pr.ControlCost() + b.rest.rho * pr.dt;
    EXPECT_LE(h0, c + LqmtStepsHeuristic(b.rest, e.p.data(), e.v.data(), e.a.data()) + 1e-9);
    ++*edges;
  }
  return h0;
}

// planner.rest_bound on (the default) uses the rest-box bound on 2-D maps too: consistent along
// 2-D lattice edges and never below the free-end bound. (Its optimality on 2-D maps against a
// brute-force Dijkstra: LatticeSearchTest.GoalAtRestAStarEqualsBruteForceDijkstra.)
TEST(HeuristicTest, RestBoundConsistentIn2D) {
  std::mt19937_64 rng(13);
  const Eigen::Vector3d goal(0.5, -0.5, 0.0);
  int edges = 0, tighter = 0;
  for (const DynamicsCase& s : {DynamicsCase{ControlOrder::kAcc, 1.0, 2.0, 1.0},
                                DynamicsCase{ControlOrder::kJrk, 1.0, 2.0, 1.0}}) {
    const RestBounds b = MakeRestBounds(s, 2, goal);
    for (int k = 0; k < 300; ++k) {
      const Primitive pr = RandomStart(s, 2, b.rest.dt, rng);
      const double h0 = ExpectConsistentAlongEdges(b, s, 2, pr, &edges);
      const double h_free =
          LqmtStepsHeuristic(b.free_end, pr.start.p.data(), pr.start.v.data(), pr.start.a.data());
      if (h0 > h_free + 1e-6) ++tighter;
    }
  }
  EXPECT_GT(edges, 1000);
  EXPECT_GT(tighter, 300);  // of 600 states: the rest box adds the deceleration's effort
}

// Goal at rest (3-D searches, HeuristicParams::rest_speed): consistent along 3-D lattice edges,
// never above the box minimum of the effort (checked on a grid of end states), at least the
// free-end bound, and a search with it finds the optimum of the cheap search.
TEST(HeuristicTest, RestBoundConsistentAndAdmissibleIn3D) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d goal(0.5, -0.5, 0.25);
  int edges = 0, compared = 0;
  for (const DynamicsCase& s : {DynamicsCase{ControlOrder::kAcc, 1.0, 2.0, 1.0},
                                DynamicsCase{ControlOrder::kJrk, 1.0, 2.0, 1.0}}) {
    const bool jrk = s.order == ControlOrder::kJrk;
    const RestBounds b = MakeRestBounds(s, 3, goal);
    const HeuristicParams& hp = b.rest;
    const std::vector<double>& axis = b.axis;
    for (int k = 0; k < 200; ++k) {
      const Primitive pr = RandomStart(s, 3, hp.dt, rng);
      const double* p0 = pr.start.p.data();
      const double* v0 = pr.start.v.data();
      const double* a0 = pr.start.a.data();
      ExpectConsistentAlongEdges(b, s, 3, pr, &edges);
      // The exact box minimum is never above the effort to any end state of the box.
      const double T = hp.dt * (1 + k % 6);
      const double tol = hp.goal_tolerance + kGoalSlack;
      double brute = 0.0;
      for (int i = 0; i < 3; ++i) {
        double best = std::numeric_limits<double>::infinity();
        constexpr int kN = 12;
        for (int ip = 0; ip <= kN; ++ip) {
          for (int iv = 0; iv <= kN; ++iv) {
            for (int ia = 0; ia <= (jrk ? kN : 0); ++ia) {
              // Min-effort to a fixed end state: the effort of the Gramian's solution.
              const double pf = goal[i] - tol + 2.0 * tol * ip / kN;
              const double vf = -hp.rest_speed + 2.0 * hp.rest_speed * iv / kN;
              const double af = jrk ? -hp.rest_acc + 2.0 * hp.rest_acc * ia / kN : 0.0;
              const double ai = jrk ? a0[i] : 0.0;
              const double dp = pf - (p0[i] + v0[i] * T + 0.5 * ai * T * T);
              const double dv = vf - (v0[i] + ai * T), da = af - ai;
              const double val =
                  jrk ? 720 * dp * dp / std::pow(T, 5) - 720 * dp * dv / std::pow(T, 4) +
                            120 * dp * da / std::pow(T, 3) + 192 * dv * dv / std::pow(T, 3) -
                            72 * dv * da / (T * T) + 9 * da * da / T
                      : 12 * dp * dp / std::pow(T, 3) - 12 * dp * dv / (T * T) + 4 * dv * dv / T;
              best = std::min(best, val);
            }
          }
        }
        brute += best;
      }
      EXPECT_LE(LqmtRestCostAt(hp, p0, v0, a0, T), brute + hp.rho * T + 1e-9 * (1.0 + brute));
    }
    // A search with the rest bound (3-D, goal at rest) finds the cheap search's optimum.
    const OccupancyGrid grid(3, Eigen::Vector3d(-8, -8, -8), Eigen::Vector3i(160, 160, 160), 0.1);
    LatticeSearch search;
    LatticeSearchOptions opt;
    opt.dim = 3;
    opt.order = s.order;
    opt.axis_controls = axis;
    opt.dt = hp.dt;
    opt.v_max = s.v_max;
    opt.a_max = s.a_max;
    opt.rho = hp.rho;
    opt.goal_tolerance = hp.goal_tolerance;
    opt.goal_at_rest = true;
    LatticeRestTolerances(axis, opt.dt, opt.order, &opt.rest_speed, &opt.rest_acc);
    opt.heuristic = HeuristicKind::kCheap;
    opt.max_expansions = 300000;
    opt.max_time_ms = 60000;
    std::uniform_real_distribution<double> near(-1.0, 1.0);
    for (int k = 0; k < 6; ++k) {
      PrimitiveState st;
      st.p = goal + Eigen::Vector3d(near(rng), near(rng), near(rng));
      st.v = 0.5 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      const LatticeSearchResult r = search.Search(st, goal, grid, opt);
      if (r.status != PlanStatus::kSuccess) continue;
      LatticeSearchOptions opt_rest = opt;
      opt_rest.heuristic = HeuristicKind::kLqmtSteps;  // the rest bound on a 3-D map
      const LatticeSearchResult r_rest = search.Search(st, goal, grid, opt_rest);
      EXPECT_NEAR(r_rest.cost, r.cost, 1e-9);
      EXPECT_LE(r_rest.expanded, r.expanded);
      ++compared;
    }
  }
  EXPECT_GT(edges, 3000);
  EXPECT_GE(compared, 4);
}

// lqmt_steps with the goal at rest goes through a per-axis memo of efforts (its entries looked
// up once per block of steps, for all axes at once): it must equal the plain minimum of
// LqmtRestCostAt over whole steps, to the last bit. Axis values come from small sets, so that
// axis states repeat across calls and across the axes of one call (memo hits, and two axes on
// one entry), and the first call of each dynamics case fills the memo.
TEST(HeuristicTest, RestStepsMemoEqualsTheDirectMinimum) {
  std::mt19937_64 rng(29);
  const Eigen::Vector3d goal(0.5, -0.5, 0.25);
  int compared = 0, repeated_axes = 0;
  for (const DynamicsCase& s : {DynamicsCase{ControlOrder::kAcc, 1.0, 2.0, 1.0},
                                DynamicsCase{ControlOrder::kJrk, 1.0, 2.0, 1.0}}) {
    for (const int dim : {2, 3}) {
      const RestBounds b = MakeRestBounds(s, dim, goal);
      const HeuristicParams& hp = b.rest;
      for (int n = 0; n < 3000; ++n) {
        double p[3] = {0, 0, 0}, v[3] = {0, 0, 0}, a[3] = {0, 0, 0};
        for (int i = 0; i < dim; ++i) {
          p[i] = goal[i] + 0.25 * static_cast<double>(static_cast<int>(rng() % 41) - 20);
          v[i] = 0.5 * static_cast<double>(static_cast<int>(rng() % 9) - 4);
          if (s.order == ControlOrder::kJrk) {
            a[i] = 0.5 * static_cast<double>(static_cast<int>(rng() % 5) - 2);
          }
        }
        if (n % 4 == 0 && dim == 3) {  // the same axis state on two axes
          p[2] = p[1] - goal[1] + goal[2];
          v[2] = v[1];
          a[2] = a[1];
          ++repeated_axes;
        }
        const int k_min = std::max(1, MinStepsToGoal(hp, p));
        double direct = std::numeric_limits<double>::infinity();
        for (int k = k_min; k < k_min + kLqmtMaxSteps; ++k) {
          const double t = k * hp.dt;
          if (hp.rho * t >= direct) break;
          direct = std::min(direct, LqmtRestCostAt(hp, p, v, a, t));
        }
        const bool at_goal = MinStepsToGoal(hp, p) == 0 && std::abs(v[0]) <= hp.rest_speed &&
                             std::abs(v[1]) <= hp.rest_speed && std::abs(v[2]) <= hp.rest_speed &&
                             (s.order == ControlOrder::kAcc ||
                              (std::abs(a[0]) <= hp.rest_acc && std::abs(a[1]) <= hp.rest_acc &&
                               std::abs(a[2]) <= hp.rest_acc));
        if (at_goal) direct = 0.0;
        const double memo = LqmtStepsHeuristic(hp, p, v, a);
        ASSERT_EQ(memo, direct) << "dim " << dim << " state " << n;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 12000);
  EXPECT_GT(repeated_axes, 1000);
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
  EXPECT_DOUBLE_EQ(CheapHeuristic(hp, outside, zero, zero), hp.rho * hp.dt);
  EXPECT_EQ(CheapHeuristic(hp, inside, zero, zero), 0.0);
}

// cheap's step count is the first whole step at which the relaxed axis can reach its slab: against
// a fine numerical integral of min(v_max, v0 + int min(a_bound, a0 + j_bound s) ds), for acc and
// jrk, velocities and accelerations toward and away from the goal. And it counts the velocity:
// moving away from the goal at v_max costs more steps than the position-only bound.
TEST(HeuristicTest, CheapIsTheRelaxedMinimumStepCount) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> dist(0.3, 8.0), unit(-1.0, 1.0);
  int compared = 0, above_position_bound = 0;
  for (const DynamicsCase& s : {DynamicsCase{ControlOrder::kAcc, 0.5, 1.0, 1.0},
                                DynamicsCase{ControlOrder::kJrk, 0.5, 1.0, 1.0},
                                DynamicsCase{ControlOrder::kJrk, 1.0, 2.0, 1.5}}) {
    HeuristicParams hp = Params(s, HeuristicKind::kCheap, Eigen::Vector3d::Zero());
    hp.dt = 1.0;
    for (int k = 0; k < 200; ++k) {
      const double r = dist(rng);  // needed displacement toward the slab, m
      const double side = k % 2 == 0 ? 1.0 : -1.0;
      const double p[3] = {-side * (r + hp.goal_tolerance), 0.1, 0.0};  // y inside its slab
      const double v0 = s.v_max * unit(rng);
      const double a0 = s.order == ControlOrder::kJrk ? s.a_max * unit(rng) : 0.0;
      const double v[3] = {side * v0, 0.3, 0.0}, a[3] = {side * a0, -0.2, 0.0};
      // X(T) on a fine grid; the first whole step with X >= r.
      const double h = 1e-3;
      double A = 0.0, X = 0.0, t = 0.0, gap = 1e9;
      int steps = 0;
      for (int step = 1; step <= 200 && steps == 0; ++step) {
        for (; t < step * hp.dt - 1e-12; t += h) {
          const double acc = [&](double tt) {
            return s.order == ControlOrder::kJrk ? std::min(hp.a_bound, a0 + hp.j_bound * tt)
                                                 : hp.a_bound;
          }(t + 0.5 * h);
          const double v_lo = std::min(s.v_max, v0 + A);
          A += acc * h;
          X += 0.5 * (v_lo + std::min(s.v_max, v0 + A)) * h;
        }
        gap = std::min(gap, std::abs(X - r));
        if (X >= r) steps = step;
      }
      ASSERT_GT(steps, 0);
      if (gap < 5e-3) continue;  // too close to a step boundary for the numerical integral
      EXPECT_EQ(MinStepsToGoalFrom(hp, p, v, a), steps)
          << "r " << r << " v0 " << v0 << " a0 " << a0;
      EXPECT_DOUBLE_EQ(CheapHeuristic(hp, p, v, a), hp.rho * hp.dt * steps);
      if (steps > MinStepsToGoal(hp, p)) ++above_position_bound;
      ++compared;
    }
  }
  EXPECT_GE(compared, 500);
  EXPECT_GE(above_position_bound, 200);
  // Away from the goal at v_max (acc, a_bound 1, v_max 2, dt 0.5, 5 m to the slab): 2 s to turn
  // round (-2 m), 2 s back to v_max (+2 m), then 5 m at 2 m/s: 6.5 s = 13 steps; the
  // position-only bound says 5.
  const HeuristicParams hp = Params(DynamicsCase{ControlOrder::kAcc, 1, 2, 1},
                                    HeuristicKind::kCheap, Eigen::Vector3d(5.25, 0, 0));
  const double p[3] = {0, 0, 0}, v[3] = {-2, 0, 0}, a[3] = {0, 0, 0};
  EXPECT_EQ(MinStepsToGoal(hp, p), 5);
  EXPECT_EQ(MinStepsToGoalFrom(hp, p, v, a), 13);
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
