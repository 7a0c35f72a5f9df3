// The fast A* against a brute-force Dijkstra over the same lattice with the options the planners
// use switched on: the distance-field shortcut (LatticeSearchOptions::distance), a collision
// potential with rho_c, a tunnel (allowed cells) and weighted A* (epsilon > 1), at start states
// and steps that are not binary fractions (x = 2.1, dt = 0.3, resolution 0.15), so that rounding
// at cell boundaries comes up. The Dijkstra is written here: generic Primitive, std::map, the
// reference collision test PrimitiveSweepFree on the primitive's own start state, and its own
// right Riemann sum of the potential. Every returned primitive is also re-checked with
// PrimitiveSweepFree from its own start state (the search caches per-axis tables by state
// rounded to kStateQuantum).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <random>

#include "planner/distance_field.h"
#include "planner/lattice_search.h"
#include "planner/planning_map.h"

namespace quadloop::planner {
namespace {

using StateKey = std::array<long long, 9>;

StateKey KeyOf(const PrimitiveState& s) {
  StateKey k;
  for (int i = 0; i < 3; ++i) {
    k[3 * i] = std::llround(s.p[i] / kStateQuantum);
    k[3 * i + 1] = std::llround(s.v[i] / kStateQuantum);
    k[3 * i + 2] = std::llround(s.a[i] / kStateQuantum);
  }
  return k;
}

// Jc of one primitive: right Riemann sum over n pieces of U(cell of p) |v|.
double PrimitiveJc(const Primitive& pr, const OccupancyGrid& grid, const std::vector<float>& pot,
                   int dim, int n) {
  double jc = 0.0;
  for (int j = 1; j <= n; ++j) {
    const PrimitiveState s = pr.Evaluate(pr.dt * j / n);
    Eigen::Vector3i c = Eigen::Vector3i::Zero();
    for (int i = 0; i < dim; ++i) {
      c[i] = static_cast<int>(std::floor((s.p[i] - grid.origin()[i]) / grid.resolution()));
    }
    const double u = pot[static_cast<size_t>(grid.Index(c))];
    double v2 = 0.0;
    for (int i = 0; i < dim; ++i) v2 += s.v[i] * s.v[i];
    if (u > 0.0) jc += u * std::sqrt(v2);
  }
  return jc * pr.dt / n;
}

// Optimal cost Jq + rho T + rho_c Jc to the goal box (+inf if none).
double BruteForceDijkstra(const PrimitiveState& start, const Eigen::Vector3d& goal,
                          const OccupancyGrid& grid, const LatticeSearchOptions& opt) {
  std::vector<Eigen::Vector3d> controls;
  for (double uy : opt.axis_controls)
    for (double ux : opt.axis_controls) controls.emplace_back(ux, uy, 0.0);
  const int n = LatticeSamplesPerPrimitive(opt.v_max, opt.dt, grid.resolution());
  HeuristicParams hp;
  hp.dim = opt.dim;
  hp.goal = goal;
  hp.goal_tolerance = opt.goal_tolerance;
  std::map<StateKey, double> best;
  std::map<StateKey, PrimitiveState> states;
  std::map<StateKey, bool> closed;
  using Item = std::pair<double, StateKey>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  best[KeyOf(start)] = 0.0;
  states[KeyOf(start)] = start;
  open.push({0.0, KeyOf(start)});
  while (!open.empty()) {
    const auto [g, key] = open.top();
    open.pop();
    if (closed[key] || g > best[key]) continue;
    closed[key] = true;
    if (closed.size() > 3000000) {  // a guard: the settings below stay far below it
      ADD_FAILURE() << "brute force: too many states";
      return -1.0;
    }
    const PrimitiveState s = states[key];
    if (InGoalBox(hp, s.p.data())) return g;
    for (const Eigen::Vector3d& u : controls) {
      Primitive pr;
      pr.start = s;
      pr.u = u;
      pr.dt = opt.dt;
      pr.order = opt.order;
      if (!pr.WithinLimits(opt.dim, opt.v_max, opt.a_max)) continue;
      const PrimitiveState e = pr.Evaluate(opt.dt);
      const StateKey ke = KeyOf(e);
      if (ke == key) continue;
      if (!PrimitiveSweepFree(pr, opt.dim, grid, n, opt.sweep, opt.allowed)) continue;
      double c = g + pr.ControlCost() + opt.rho * opt.dt;
      if (opt.potential) c += opt.rho_c * PrimitiveJc(pr, grid, *opt.potential, opt.dim, n);
      const auto it = best.find(ke);
      if (it == best.end() || c < it->second) {
        best[ke] = c;
        states[ke] = e;
        open.push({c, ke});
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

// A random 2-D grid of res 0.15 from origin (0.05, -0.1) with the start and goal kept free.
OccupancyGrid RandomGrid(std::uint64_t seed, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  OccupancyGrid g(2, Eigen::Vector3d(0.05, -0.1, 0.0), Eigen::Vector3i(26, 20, 1), 0.15, kFree);
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution occ(0.12);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 26; ++x) {
      const Eigen::Vector3d p = g.CenterOf({x, y, 0});
      const double da = std::max(std::abs(p.x() - a.x()), std::abs(p.y() - a.y()));
      const double db = std::max(std::abs(p.x() - b.x()), std::abs(p.y() - b.y()));
      if (da > 0.4 && db > 0.4 && occ(rng)) g.Set({x, y, 0}, kOccupied);
    }
  return g;
}

struct Setting {
  const char* name;
  ControlOrder order;
  bool potential, tunnel;
  double epsilon;
  // The shortcut's bound from the raw field less the inflation's reach (what SearchPlanner
  // passes) instead of the inflated map's own field.
  bool raw_bound = false;
};

TEST(LatticeSearchOptionsTest, AStarEqualsBruteForceWithEveryOptionAtNonDyadicStates) {
  const std::vector<Setting> settings = {
      {"distance acc", ControlOrder::kAcc, false, false, 1.0},
      {"distance jrk", ControlOrder::kJrk, false, false, 1.0},
      {"potential", ControlOrder::kAcc, true, false, 1.0},
      {"potential tunnel", ControlOrder::kAcc, true, true, 1.0},
      {"epsilon 1.5", ControlOrder::kAcc, false, false, 1.5},
      {"jrk potential", ControlOrder::kJrk, true, true, 1.0},
      {"raw bound acc", ControlOrder::kAcc, false, false, 1.0, true},
      {"raw bound jrk", ControlOrder::kJrk, false, false, 1.0, true}};
  const Eigen::Vector3d start_p(2.1, 0.35, 0.0);
  int solved = 0, total = 0, with_cost = 0;
  for (const Setting& st : settings) {
    // The jerk lattice has an acceleration per axis too: a nearer goal keeps the brute force small.
    const bool jrk = st.order == ControlOrder::kJrk;
    const Eigen::Vector3d goal =
        jrk ? Eigen::Vector3d(1.4, 1.05, 0.0) : Eigen::Vector3d(0.8, 1.75, 0.0);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(std::string(st.name) + " seed " + std::to_string(seed));
      const OccupancyGrid raw = RandomGrid(seed, start_p, goal);
      // The raw-bound settings inflate by 2 cells, where the raw and inflated fields differ.
      const PlanningMap map = BuildPlanningMap(raw, st.raw_bound ? 0.3 : 0.1, false);
      LatticeSearchOptions opt;
      opt.dim = 2;
      opt.order = st.order;
      opt.axis_controls = AxisControlValues(1.0, 1, 1e9);
      opt.dt = 0.3;
      opt.v_max = 1.2;
      opt.a_max = 1.0;
      opt.rho = 3.0;
      opt.goal_tolerance = 0.3;
      opt.epsilon = 1.0;
      opt.max_expansions = 10000000;
      opt.max_time_ms = 1e7;
      opt.distance = st.raw_bound ? &map.raw_distance_m : &map.inflated_distance_m;
      opt.distance_offset = st.raw_bound ? map.InflationReach() : 0.0;
      std::vector<float> potential;
      if (st.potential) {
        potential.resize(map.inflated_distance_m.size());
        for (size_t i = 0; i < potential.size(); ++i) {
          const double d = map.inflated_distance_m[i];
          potential[i] = d < 0.5 ? static_cast<float>(2.0 * std::pow(1.0 - d / 0.5, 2.0)) : 0.0f;
        }
        opt.potential = &potential;
        opt.rho_c = 5.0;
      }
      // Tunnel: the free cells within 0.8 m (L-inf) of the straight line's bounding box.
      std::vector<std::uint8_t> tunnel;
      if (st.tunnel) {
        tunnel.assign(static_cast<size_t>(map.inflated.num_cells()), 0);
        for (int y = 0; y < 20; ++y)
          for (int x = 0; x < 26; ++x) {
            const Eigen::Vector3d p = map.inflated.CenterOf({x, y, 0});
            const bool near = p.x() > goal.x() - 0.8 && p.x() < start_p.x() + 0.8 &&
                              p.y() > start_p.y() - 0.8 && p.y() < goal.y() + 0.8;
            tunnel[static_cast<size_t>(map.inflated.Index({x, y, 0}))] =
                near && map.inflated.At({x, y, 0}) == kFree;
          }
        opt.allowed = &tunnel;
      }
      PrimitiveState s0;
      s0.p = start_p;
      s0.v = Eigen::Vector3d(-0.3, 0.1, 0.0);
      if (st.order == ControlOrder::kJrk) s0.a = Eigen::Vector3d(0.1, 0.0, 0.0);
      const double ref = BruteForceDijkstra(s0, goal, map.inflated, opt);
      opt.epsilon = st.epsilon;
      LatticeSearch search;
      const LatticeSearchResult r = search.Search(s0, goal, map.inflated, opt);
      ++total;
      if (std::isinf(ref)) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath);
        continue;
      }
      ++solved;
      ASSERT_EQ(r.status, PlanStatus::kSuccess);
      if (st.epsilon == 1.0) {
        EXPECT_NEAR(r.cost, ref, 1e-6 * ref);
      } else {
        // Weighted A*: within epsilon of the optimum, never below it.
        EXPECT_GE(r.cost, ref - 1e-6 * ref);
        EXPECT_LE(r.cost, st.epsilon * ref + 1e-6 * ref);
      }
      // Every primitive chains, passes the reference test from its own start state, and its
      // costs add up to the reported ones.
      const int n = LatticeSamplesPerPrimitive(opt.v_max, opt.dt, map.resolution());
      PrimitiveState s = s0;
      double jq = 0.0, jc = 0.0;
      for (const Primitive& pr : r.primitives) {
        EXPECT_LT((pr.start.p - s.p).norm(), 1e-9);
        EXPECT_LT((pr.start.v - s.v).norm(), 1e-9);
        EXPECT_TRUE(PrimitiveSweepFree(pr, 2, map.inflated, n, true, opt.allowed))
            << "primitive from p " << pr.start.p.transpose() << " v " << pr.start.v.transpose()
            << " a " << pr.start.a.transpose() << " u " << pr.u.transpose();
        jq += pr.ControlCost();
        if (opt.potential) jc += PrimitiveJc(pr, map.inflated, potential, 2, n);
        s = pr.Evaluate(pr.dt);
      }
      EXPECT_NEAR(r.control_cost, jq, 1e-9);
      EXPECT_NEAR(r.collision_cost, jc, 1e-6 * (1.0 + jc));
      with_cost += jc > 0.0;
      EXPECT_NEAR(r.cost, jq + opt.rho * opt.dt * r.primitives.size() + opt.rho_c * jc,
                  1e-6 * r.cost);
    }
  }
  EXPECT_GE(solved, total * 3 / 4);
  EXPECT_GE(with_cost, 5);
}

}  // namespace
}  // namespace quadloop::planner
