// The fast A* equals a brute-force Dijkstra over the same lattice (written independently here:
// generic Primitive, std::map, std::priority_queue, the reference collision test).
#include "planner/lattice_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <queue>
#include <random>
#include <string>

namespace quadloop::planner {
namespace {

using StateKey = std::array<long long, 9>;

StateKey KeyOf(const PrimitiveState& s) {
  StateKey k;
  for (int i = 0; i < 3; ++i) {
    k[3 * i] = std::llround(s.p[i] * (1.0 / kStateQuantum));
    k[3 * i + 1] = std::llround(s.v[i] * (1.0 / kStateQuantum));
    k[3 * i + 2] = std::llround(s.a[i] * (1.0 / kStateQuantum));
  }
  return k;
}

// Plain Dijkstra: returns the optimal cost (or +inf), counting the goal test at pop time. With
// rest_speed >= 0 the goal also needs per-axis |v_i| <= rest_speed (and |a_i| <= rest_acc under
// jrk control).
double BruteForceDijkstra(const PrimitiveState& start, const Eigen::Vector3d& goal,
                          const OccupancyGrid& grid, const LatticeSearchOptions& opt,
                          double rest_speed = -1.0, double rest_acc = -1.0) {
  const std::vector<Eigen::Vector3d> controls = [&] {
    std::vector<Eigen::Vector3d> out;
    const int nc = static_cast<int>(opt.axis_controls.size());
    const int nz = opt.dim == 3 ? nc : 1;
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < nc; ++y)
        for (int x = 0; x < nc; ++x)
          out.emplace_back(opt.axis_controls[x], opt.axis_controls[y],
                           opt.dim == 3 ? opt.axis_controls[z] : 0.0);
    return out;
  }();
  const int n_samples = LatticeSamplesPerPrimitive(opt.v_max, opt.dt, grid.resolution());
  HeuristicParams hp;
  hp.dim = opt.dim;
  hp.goal = goal;
  hp.goal_tolerance = opt.goal_tolerance;
  std::map<StateKey, double> best;
  std::map<StateKey, bool> closed;
  using Item = std::pair<double, StateKey>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::map<StateKey, PrimitiveState> states;
  const StateKey k0 = KeyOf(start);
  best[k0] = 0.0;
  states[k0] = start;
  open.push({0.0, k0});
  while (!open.empty()) {
    const auto [g, key] = open.top();
    open.pop();
    if (closed[key] || g > best[key]) continue;
    closed[key] = true;
    const PrimitiveState s = states[key];
    bool at_rest = true;
    for (int i = 0; i < opt.dim && rest_speed >= 0.0; ++i) {
      at_rest = at_rest && std::abs(s.v[i]) <= rest_speed &&
                (opt.order == ControlOrder::kAcc || std::abs(s.a[i]) <= rest_acc);
    }
    if (InGoalBox(hp, s.p.data()) && at_rest) return g;
    for (const Eigen::Vector3d& u : controls) {
      Primitive pr;
      pr.start = s;
      pr.u = u;
      pr.dt = opt.dt;
      pr.order = opt.order;
      if (!pr.WithinLimits(opt.dim, opt.v_max, opt.a_max)) continue;
      PrimitiveState e = pr.Evaluate(opt.dt);
      const StateKey ke = KeyOf(e);
      if (ke == key) continue;
      if (!PrimitiveSweepFree(pr, opt.dim, grid, n_samples, opt.sweep, opt.allowed)) continue;
      const double c = g + pr.ControlCost() + opt.rho * opt.dt;
      auto it = best.find(ke);
      if (it == best.end() || c < it->second) {
        best[ke] = c;
        states[ke] = e;
        open.push({c, ke});
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

OccupancyGrid RandomGrid(int dim, const Eigen::Vector3i& size, double res, double fill,
                         std::uint64_t seed, const Eigen::Vector3d& keep_a,
                         const Eigen::Vector3d& keep_b) {
  OccupancyGrid g(dim, Eigen::Vector3d::Zero(), size, res, kFree);
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution occ(fill);
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        const Eigen::Vector3d p = g.CenterOf(c);
        double da = 0.0, db = 0.0;
        for (int i = 0; i < dim; ++i) {
          da = std::max(da, std::abs(p[i] - keep_a[i]));
          db = std::max(db, std::abs(p[i] - keep_b[i]));
        }
        if (da > 0.35 && db > 0.35 && occ(rng)) g.Set(c, kOccupied);
      }
  return g;
}

struct Case {
  int dim;
  ControlOrder order;
  bool lqmt;
  bool sweep;
};

TEST(LatticeSearchTest, AStarCostEqualsBruteForceDijkstra) {
  const std::vector<Case> cases = {
      {2, ControlOrder::kAcc, false, true}, {2, ControlOrder::kAcc, true, true},
      {2, ControlOrder::kJrk, false, true}, {2, ControlOrder::kJrk, true, false},
      {2, ControlOrder::kAcc, true, false}, {3, ControlOrder::kAcc, true, true},
      {3, ControlOrder::kJrk, true, true},  {3, ControlOrder::kAcc, false, false}};
  int solved = 0, total = 0;
  for (const Case& cs : cases) {
    for (std::uint64_t seed = 1; seed <= (cs.dim == 2 ? 6u : 2u); ++seed) {
      const Eigen::Vector3d start(0.5, 0.5, cs.dim == 3 ? 0.5 : 0.0);
      const Eigen::Vector3d goal(cs.dim == 2 ? 3.4 : 1.8, cs.dim == 2 ? 3.3 : 1.6,
                                 cs.dim == 3 ? 1.0 : 0.0);
      const Eigen::Vector3i size =
          cs.dim == 2 ? Eigen::Vector3i(20, 20, 1) : Eigen::Vector3i(12, 12, 8);
      const OccupancyGrid grid = RandomGrid(cs.dim, size, 0.2, 0.15, seed, start, goal);
      LatticeSearchOptions opt;
      opt.dim = cs.dim;
      opt.order = cs.order;
      opt.axis_controls = AxisControlValues(1.0, 1, 1e9);
      opt.dt = 0.5;
      opt.v_max = cs.dim == 2 ? 1.5 : 1.0;
      opt.a_max = 1.0;
      opt.rho = 5.0;
      opt.goal_tolerance = 0.3;
      opt.heuristic = cs.lqmt ? HeuristicKind::kLqmtSteps : HeuristicKind::kCheap;
      opt.sweep = cs.sweep;
      opt.max_expansions = 10000000;
      opt.max_time_ms = 1e7;
      PrimitiveState st;
      st.p = start;
      st.v = Eigen::Vector3d(0.5, 0.0, 0.0);
      LatticeSearch search;
      const LatticeSearchResult r = search.Search(st, goal, grid, opt);
      const double ref = BruteForceDijkstra(st, goal, grid, opt);
      ++total;
      if (std::isinf(ref)) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath) << "seed " << seed;
        continue;
      }
      ++solved;
      ASSERT_EQ(r.status, PlanStatus::kSuccess) << "dim " << cs.dim << " seed " << seed;
      EXPECT_NEAR(r.cost, ref, 1e-9) << "dim " << cs.dim << " seed " << seed;
      // The primitives chain, and their cost adds up.
      double sum = 0.0;
      PrimitiveState s = st;
      for (const Primitive& pr : r.primitives) {
        EXPECT_LT((pr.start.p - s.p).norm(), 1e-9);
        EXPECT_LT((pr.start.v - s.v).norm(), 1e-9);
        sum += pr.ControlCost() + opt.rho * pr.dt;
        s = pr.Evaluate(pr.dt);
      }
      EXPECT_NEAR(sum, r.cost, 1e-9);
      HeuristicParams hp;
      hp.dim = cs.dim;
      hp.goal = goal;
      hp.goal_tolerance = opt.goal_tolerance;
      EXPECT_TRUE(InGoalBox(hp, s.p.data()));
    }
  }
  EXPECT_GE(solved, total / 2);
}

TEST(LatticeSearchTest, BudgetExhaustion) {
  const OccupancyGrid grid(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(200, 200, 1), 0.1);
  LatticeSearchOptions opt;
  opt.axis_controls = AxisControlValues(1.0, 1, 1e9);
  opt.max_expansions = 10;
  PrimitiveState st;
  st.p = Eigen::Vector3d(1, 1, 0);
  LatticeSearch search;
  const LatticeSearchResult r = search.Search(st, Eigen::Vector3d(18, 18, 0), grid, opt);
  EXPECT_EQ(r.status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(r.expanded, 10);
  // The same search with a budget succeeds; the workspace is reusable.
  opt.max_expansions = 1000000;
  opt.max_time_ms = 1e6;
  EXPECT_EQ(search.Search(st, Eigen::Vector3d(18, 18, 0), grid, opt).status, PlanStatus::kSuccess);
}

TEST(LatticeSearchTest, EnclosedGoalIsNoPath) {
  OccupancyGrid grid(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(40, 40, 1), 0.1);
  for (int i = 25; i <= 35; ++i) {  // closed box around (3, 3)
    grid.Set({i, 25, 0}, kOccupied);
    grid.Set({i, 35, 0}, kOccupied);
    grid.Set({25, i, 0}, kOccupied);
    grid.Set({35, i, 0}, kOccupied);
  }
  LatticeSearchOptions opt;
  opt.axis_controls = AxisControlValues(1.0, 1, 1e9);
  opt.v_max = 1.0;
  opt.goal_tolerance = 0.2;
  opt.max_time_ms = 1e6;
  PrimitiveState st;
  st.p = Eigen::Vector3d(0.5, 0.5, 0);
  LatticeSearch search;
  EXPECT_EQ(search.Search(st, Eigen::Vector3d(3.05, 3.05, 0), grid, opt).status,
            PlanStatus::kNoPath);
}

// The workspace (node table, per-axis cache of limit checks and sample cells) is reset between
// searches: one object reused on grids of other origins, resolutions and options gives exactly
// what a fresh object gives.
TEST(LatticeSearchTest, ReusedWorkspaceEqualsFreshOne) {
  LatticeSearch reused;
  int solved = 0;
  for (int run = 0; run < 12; ++run) {
    const int dim = run % 3 == 2 ? 3 : 2;
    const double res = run % 2 == 0 ? 0.2 : 0.15;
    const Eigen::Vector3d start(0.5, 0.5, dim == 3 ? 0.5 : 0.0);
    const Eigen::Vector3d goal(dim == 2 ? 3.0 : 1.6, dim == 2 ? 2.7 : 1.5, dim == 3 ? 1.0 : 0.0);
    const Eigen::Vector3i size = dim == 2 ? Eigen::Vector3i(22, 22, 1) : Eigen::Vector3i(12, 12, 8);
    OccupancyGrid grid = RandomGrid(dim, size, res, 0.12, 100 + run, start, goal);
    // Shift the origin by a fraction of a cell: the same states fall on other cells.
    const Eigen::Vector3d shift(-0.03 * (run % 4), -0.05 * (run % 3), 0.0);
    OccupancyGrid shifted(dim, grid.origin() + shift, grid.size(), res, kFree);
    shifted.mutable_data() = grid.data();
    LatticeSearchOptions opt;
    opt.dim = dim;
    opt.order = run % 4 < 2 ? ControlOrder::kAcc : ControlOrder::kJrk;
    opt.axis_controls = AxisControlValues(1.0, (dim == 2 && run % 4 < 2) ? 1 + run % 2 : 1, 1e9);
    opt.dt = run % 2 == 0 ? 0.5 : 0.4;
    opt.v_max = 1.2;
    opt.a_max = 1.0;
    opt.rho = 5.0;
    opt.goal_tolerance = 0.3;
    opt.heuristic = static_cast<HeuristicKind>(run % 3);
    opt.sweep = run % 5 != 1;
    opt.max_time_ms = 1e7;
    PrimitiveState st;
    st.p = start;
    st.v = Eigen::Vector3d(0.4, 0.0, 0.0);
    const LatticeSearchResult a = reused.Search(st, goal, shifted, opt);
    LatticeSearch fresh;
    const LatticeSearchResult b = fresh.Search(st, goal, shifted, opt);
    ASSERT_EQ(a.status, b.status) << "run " << run;
    EXPECT_EQ(a.expanded, b.expanded) << "run " << run;
    EXPECT_EQ(a.cost, b.cost) << "run " << run;
    ASSERT_EQ(a.primitives.size(), b.primitives.size()) << "run " << run;
    for (std::size_t k = 0; k < a.primitives.size(); ++k) {
      EXPECT_EQ(a.primitives[k].u, b.primitives[k].u) << "run " << run << " primitive " << k;
    }
    if (a.status == PlanStatus::kSuccess) ++solved;
  }
  EXPECT_GE(solved, 6);
}

// Rest tolerances: half the lattice's velocity (acc) or acceleration and velocity (jrk) step.
TEST(LatticeSearchTest, RestTolerancesAreHalfTheLatticeStep) {
  double v_tol = 0.0, a_tol = 0.0;
  LatticeRestTolerances(AxisControlValues(2.0, 2, 1e9), 0.5, ControlOrder::kAcc, &v_tol, &a_tol);
  EXPECT_NEAR(v_tol, 0.5 * 1.0 * 0.5, 1e-8);  // du = 1 m/s^2, dt = 0.5 s
  EXPECT_EQ(a_tol, 0.0);
  LatticeRestTolerances(AxisControlValues(2.0, 1, 1e9), 0.4, ControlOrder::kJrk, &v_tol, &a_tol);
  EXPECT_NEAR(v_tol, 0.5 * 2.0 * 0.4 * 0.4, 1e-8);
  EXPECT_NEAR(a_tol, 0.5 * 2.0 * 0.4, 1e-8);
}

// goal_at_rest: the A* optimum equals a brute-force Dijkstra with the same goal predicate (box
// and per-axis rest), the end state is at rest, and the goal at rest costs more than the goal
// at any velocity (so the option does something). The start x = 0.3, v = 0.7 is no binary
// fraction: rounding at cell boundaries and at the tolerance matters.
TEST(LatticeSearchTest, GoalAtRestAStarEqualsBruteForceDijkstra) {
  const std::vector<Case> cases = {{2, ControlOrder::kAcc, true, true},
                                   {2, ControlOrder::kAcc, false, false},
                                   {2, ControlOrder::kJrk, true, true},
                                   {3, ControlOrder::kAcc, true, true}};
  int solved = 0, total = 0, dearer = 0;
  std::int64_t rest_expanded = 0, free_end_expanded = 0;  // lqmt_steps cases
  for (const Case& cs : cases) {
    for (std::uint64_t seed = 1; seed <= (cs.dim == 2 ? 4u : 1u); ++seed) {
      const Eigen::Vector3d start(0.3, 0.5, cs.dim == 3 ? 0.5 : 0.0);
      const Eigen::Vector3d goal(cs.dim == 2 ? 3.0 : 1.8, cs.dim == 2 ? 2.9 : 1.6,
                                 cs.dim == 3 ? 1.0 : 0.0);
      const Eigen::Vector3i size =
          cs.dim == 2 ? Eigen::Vector3i(20, 20, 1) : Eigen::Vector3i(12, 12, 8);
      const OccupancyGrid grid = RandomGrid(cs.dim, size, 0.2, 0.12, 40 + seed, start, goal);
      LatticeSearchOptions opt;
      opt.dim = cs.dim;
      opt.order = cs.order;
      opt.axis_controls = AxisControlValues(1.0, 1, 1e9);
      opt.dt = 0.5;
      opt.v_max = cs.dim == 2 ? 1.5 : 1.0;
      opt.a_max = 1.0;
      opt.rho = 5.0;
      opt.goal_tolerance = 0.3;
      opt.heuristic = cs.lqmt ? HeuristicKind::kLqmtSteps : HeuristicKind::kCheap;
      opt.sweep = cs.sweep;
      opt.max_expansions = 10000000;
      opt.max_time_ms = 1e7;
      PrimitiveState st;
      st.p = start;
      st.v = Eigen::Vector3d(0.7, 0.0, 0.0);
      LatticeSearch search;
      const LatticeSearchResult any = search.Search(st, goal, grid, opt);
      opt.goal_at_rest = true;
      LatticeRestTolerances(opt.axis_controls, opt.dt, opt.order, &opt.rest_speed, &opt.rest_acc);
      const LatticeSearchResult r = search.Search(st, goal, grid, opt);
      // The free-end bound instead of the rest box's (planner.rest_bound off): the same cost.
      opt.rest_bound = false;
      const LatticeSearchResult free_end = search.Search(st, goal, grid, opt);
      opt.rest_bound = true;
      const double ref = BruteForceDijkstra(st, goal, grid, opt, opt.rest_speed, opt.rest_acc);
      ++total;
      const std::string what = "dim " + std::to_string(cs.dim) + " seed " + std::to_string(seed);
      EXPECT_EQ(free_end.status, r.status) << what;
      if (std::isinf(ref)) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath) << what;
        continue;
      }
      ++solved;
      EXPECT_NEAR(free_end.cost, ref, 1e-9) << what;
      if (cs.lqmt) {
        rest_expanded += r.expanded;
        free_end_expanded += free_end.expanded;
      }
      ASSERT_EQ(r.status, PlanStatus::kSuccess) << what;
      EXPECT_NEAR(r.cost, ref, 1e-9) << what;
      ASSERT_EQ(any.status, PlanStatus::kSuccess) << what;
      EXPECT_LE(any.cost, r.cost + 1e-12) << what;
      if (r.cost > any.cost + 1e-9) ++dearer;
      // The primitives chain from the start to a state at rest in the box.
      PrimitiveState s = st;
      for (const Primitive& pr : r.primitives) {
        EXPECT_LT((pr.start.p - s.p).norm(), 1e-9);
        EXPECT_LT((pr.start.v - s.v).norm(), 1e-9);
        s = pr.Evaluate(pr.dt);
      }
      for (int i = 0; i < cs.dim; ++i) {
        EXPECT_LE(std::abs(s.p[i] - goal[i]), opt.goal_tolerance + 1e-9) << what;
        EXPECT_LE(std::abs(s.v[i]), opt.rest_speed) << what << " axis " << i;
        if (cs.order == ControlOrder::kJrk) {
          EXPECT_LE(std::abs(s.a[i]), opt.rest_acc) << what;
        }
      }
    }
  }
  std::printf(
      "goal at rest: %d of %d solved, %d dearer than at any velocity; lqmt_steps expansions "
      "with the rest bound %lld, with the free-end bound %lld\n",
      solved, total, dearer, static_cast<long long>(rest_expanded),
      static_cast<long long>(free_end_expanded));
  // The tighter bound expands fewer nodes over these cases (not a theorem case by case: ties).
  EXPECT_LT(rest_expanded, free_end_expanded);
  EXPECT_GE(solved, total / 2);
  EXPECT_GE(dearer, solved / 2);
}

}  // namespace
}  // namespace quadloop::planner
