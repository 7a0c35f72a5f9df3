// Planning with a limited field of view (planned yaw, thesis section 5.2): the heading keeps
// the horizontal velocity in view at every (finely spaced) sample of planned trajectories; the
// 4-D search equals a brute-force Dijkstra over the same lattice (written here: std::map,
// std::priority_queue, the reference collision test); the position heuristic stays admissible;
// yaw none is the search it was; bad yaw keys are named.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <string>

#include "planner/lattice_search.h"
#include "planner/planner.h"
#include "planner/search_planner.h"

namespace quadloop::planner {
namespace {

// |angle between the horizontal velocity and the heading|, computed here independently.
double AngleOff(const TrajectorySample& s) {
  const double d = std::atan2(s.v.y(), s.v.x()) - s.yaw;
  return std::abs(std::atan2(std::sin(d), std::cos(d)));
}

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

PlannerConfig YawConfigured(ControlOrder control) {
  PlannerConfig c = SmallConfig(control);
  c.yaw.mode = YawMode::kPlanned;
  c.yaw.rate_max = 1.5;
  c.yaw.acc_max = 3.0;
  c.yaw.samples = 1;
  c.yaw.fov_deg = 90.0;
  c.yaw.margin_deg = 10.0;
  c.yaw.speed_threshold = 0.5;
  c.yaw.weight = 1.0;
  c.max_expansions = 3000000;
  return c;
}

// The random box maps of planner_test.cc (start corner and goals kept clear).
OccupancyGrid RandomMap(std::uint64_t seed, int dim) {
  const Eigen::Vector3i size = dim == 2 ? Eigen::Vector3i(60, 60, 1) : Eigen::Vector3i(30, 30, 15);
  OccupancyGrid g(dim, Eigen::Vector3d::Zero(), size, 0.1);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> x(0, size.x() - 1), y(0, size.y() - 1), z(0, size.z() - 1);
  for (int k = 0; k < (dim == 2 ? 25 : 40); ++k) {
    const int x0 = x(rng), y0 = y(rng), z0 = dim == 3 ? z(rng) : 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int l = 0; l < (dim == 3 ? 4 : 1); ++l) g.Set({x0 + i, y0 + j, z0 + l}, kOccupied);
  }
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

struct YawCheck {
  int fast_samples = 0;     // samples above the speed threshold
  double worst_excess = 0;  // max AngleOff - half angle over them (-inf if none), rad
  double max_rate = 0;      // max |yaw rate|, rad/s
  double max_step = 0;      // max |yaw(t + h) - yaw(t)| / h (continuity), rad/s
};

// Samples every 0.7 ms (not aligned with the primitives' 0.5 s or the planner's 1 ms).
YawCheck CheckYaw(const Trajectory& t, const YawConfig& y) {
  YawCheck out;
  out.worst_excess = -std::numeric_limits<double>::infinity();
  const double half = (0.5 * y.fov_deg - y.margin_deg) * M_PI / 180.0;
  const double h = 7e-4;
  double prev_yaw = t.Sample(0.0).yaw;
  for (double time = 0.0; time <= t.duration(); time += h) {
    const TrajectorySample s = t.Sample(time);
    out.max_rate = std::max(out.max_rate, std::abs(s.yaw_rate));
    if (time > 0.0) out.max_step = std::max(out.max_step, std::abs(s.yaw - prev_yaw) / h);
    prev_yaw = s.yaw;
    if (std::hypot(s.v.x(), s.v.y()) <= y.speed_threshold) continue;
    ++out.fast_samples;
    out.worst_excess = std::max(out.worst_excess, AngleOff(s) - half);
  }
  return out;
}

// (a) The constraint holds at every sample of planned trajectories: maps, controls, starts
// (one heading straight away from the goal), goal at rest or not.
TEST(YawPlanningTest, HeadingKeepsTheMotionInViewAtEverySample) {
  struct Start {
    Eigen::Vector3d v;
    double yaw;
  };
  const double to_goal = std::atan2(5.5 - 0.35, 5.6 - 0.35);
  const std::vector<Start> starts = {
      {Eigen::Vector3d::Zero(), to_goal + M_PI},  // heading away from the goal
      {Eigen::Vector3d::Zero(), -M_PI / 2},
      {Eigen::Vector3d(0.5, 0.2, 0.0), std::atan2(0.2, 0.5) + 0.3}};  // fast, in view
  int plans = 0;
  for (const ControlOrder order : {ControlOrder::kAcc, ControlOrder::kJrk}) {
    for (std::uint64_t seed = 1; seed <= (order == ControlOrder::kAcc ? 3u : 1u); ++seed) {
      const PlanningMap map = BuildPlanningMap(RandomMap(seed, 2), 0.1, false);
      const PlannerConfig c = YawConfigured(order);
      std::unique_ptr<Planner> planner = MakePlanner(c);
      for (std::size_t k = 0; k < starts.size(); ++k) {
        for (const bool rest : {false, true}) {
          // Jerk control: the far heading and the fast start, not at rest (keeps the test fast).
          if (order == ControlOrder::kJrk && (rest || k == 1)) continue;
          PlanRequest rq;
          rq.start_p = Eigen::Vector3d(0.35, 0.35, 0.0);
          rq.start_v = starts[k].v;
          rq.start_yaw = starts[k].yaw;
          rq.goal_p = Eigen::Vector3d(5.6, 5.5, 0.0);
          rq.goal_at_rest = rest;
          const PlanResult r = planner->Plan(rq, map);
          const std::string what = "order " + std::to_string(static_cast<int>(order)) + " seed " +
                                   std::to_string(seed) + " start " + std::to_string(k) + " rest " +
                                   std::to_string(rest);
          ASSERT_EQ(r.status, PlanStatus::kSuccess) << what;
          ++plans;
          ASSERT_TRUE(r.trajectory.has_yaw_profile()) << what;
          EXPECT_NEAR(r.trajectory.Sample(0.0).yaw, rq.start_yaw, 1e-12) << what;
          const YawCheck yc = CheckYaw(r.trajectory, c.yaw);
          EXPECT_GT(yc.fast_samples, 1000) << what;  // the check is not vacuous
          EXPECT_LE(yc.worst_excess, 0.0) << what;
          EXPECT_LE(yc.max_rate, c.yaw.rate_max + 1e-9) << what;
          EXPECT_LE(yc.max_step, c.yaw.rate_max + 1e-6) << what;  // continuous heading
          if (k == 0) {
            // The vehicle had to turn: the same motion at the fixed start heading leaves the
            // field of view.
            Trajectory fixed;
            for (const PolySegment& s : r.trajectory.segments()) fixed.Append(s);
            fixed.yaw = rq.start_yaw;
            EXPECT_GT(CheckYaw(fixed, c.yaw).worst_excess, 0.5) << what;
            EXPECT_GT(r.cost, 0.0);
          }
        }
      }
    }
  }
  EXPECT_EQ(plans, 3 * 3 * 2 + 2);
}

// Receding horizon, as the loop will use it: every 0.35 s a new plan starts from the previous
// plan's sample (position, velocity, acceleration, yaw and yaw rate). Each start is in view
// (the previous plan kept it so), so every re-plan succeeds and the vehicle reaches the goal.
TEST(YawPlanningTest, RecedingHorizonFromThePlannedYawReachesTheGoal) {
  const PlanningMap map = BuildPlanningMap(RandomMap(2, 2), 0.1, false);
  const PlannerConfig c = YawConfigured(ControlOrder::kAcc);
  std::unique_ptr<Planner> planner = MakePlanner(c);
  TrajectorySample x;
  x.p = Eigen::Vector3d(0.35, 0.35, 0.0);
  x.yaw = -2.5;  // facing away from the goal
  const Eigen::Vector3d goal(5.6, 5.5, 0.0);
  int replans = 0;
  for (; replans < 60 && (x.p - goal).cwiseAbs().maxCoeff() > c.goal_tolerance; ++replans) {
    PlanRequest rq;
    rq.start_p = x.p;
    rq.start_v = x.v;
    rq.start_yaw = x.yaw;
    rq.start_yaw_rate = x.yaw_rate;
    rq.goal_p = goal;
    rq.goal_at_rest = true;
    const PlanResult r = planner->Plan(rq, map);
    ASSERT_EQ(r.status, PlanStatus::kSuccess) << "re-plan " << replans;
    EXPECT_LE(CheckYaw(r.trajectory, c.yaw).worst_excess, 0.0) << "re-plan " << replans;
    x = r.trajectory.Sample(std::min(0.35, r.trajectory.duration()));
    x.a.setZero();  // acc control: the state is (p, v)
  }
  EXPECT_LT(replans, 60);
  EXPECT_LE((x.p - goal).cwiseAbs().maxCoeff(), c.goal_tolerance);
}

// From rest inside the goal box but away from the goal, heading across the way to it: the rest
// tail holds the last heading, so it may move faster than the threshold only along it. The settle
// to the goal and its 1.5x and 2x stretches all move sideways faster than that; the tail then goes
// to the goal slowly instead of braking in place short of it (a plan the loop would have held as
// "at the goal" half a metre away, issue 19's study pilot: stuck 0.67 m from the goal).
TEST(YawPlanningTest, RestTailReachesTheGoalSlowlyWhenTheHeadingLooksAcross) {
  const PlanningMap map = BuildPlanningMap(RandomMap(1, 2), 0.1, false);
  PlannerConfig c = YawConfigured(ControlOrder::kAcc);
  c.goal_tolerance = 0.5;
  c.yaw.speed_threshold = 0.3;
  std::unique_ptr<Planner> planner = MakePlanner(c);
  const Eigen::Vector3d goal(5.6, 5.5, 0.0);
  TrajectorySample from;
  from.p = goal + Eigen::Vector3d(-0.4, -0.38, 0.0);
  // Not vacuous: the 2x stretched settle moves faster than the threshold.
  const Trajectory settle = MakeSettleTrajectory(from, goal, c.v_max, c.a_max);
  const Trajectory stretched = MakeQuinticToRest(from, goal, 2.0 * settle.duration());
  double peak = 0.0;
  for (double t = 0.0; t <= stretched.duration(); t += 1e-3) {
    const Eigen::Vector3d v = stretched.Sample(t).v;
    peak = std::max(peak, std::hypot(v.x(), v.y()));
  }
  ASSERT_GT(peak, c.yaw.speed_threshold);
  PlanRequest rq;
  rq.start_p = from.p;
  rq.start_yaw = std::atan2(goal.y() - from.p.y(), goal.x() - from.p.x()) + M_PI / 2;
  rq.goal_p = goal;
  rq.goal_at_rest = true;
  const PlanResult r = planner->Plan(rq, map);
  ASSERT_EQ(r.status, PlanStatus::kSuccess);
  const TrajectorySample end = r.trajectory.Sample(r.trajectory.duration());
  EXPECT_LT((end.p - goal).norm(), 1e-6);
  EXPECT_LT(end.v.norm(), 1e-9);
  const YawCheck yc = CheckYaw(r.trajectory, c.yaw);
  EXPECT_EQ(yc.fast_samples, 0);  // it never moves faster than the threshold
  EXPECT_LE(yc.worst_excess, 0.0);
}

TEST(YawPlanningTest, HeadingInViewIn3D) {
  const PlanningMap map = BuildPlanningMap(RandomMap(1, 3), 0.1, false);
  PlannerConfig c = YawConfigured(ControlOrder::kAcc);
  std::unique_ptr<Planner> planner = MakePlanner(c);
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(0.35, 0.35, 0.35);
  rq.goal_p = Eigen::Vector3d(2.6, 2.7, 1.1);
  rq.start_yaw = std::atan2(2.7 - 0.35, 2.6 - 0.35) + M_PI;
  const PlanResult r = planner->Plan(rq, map);
  ASSERT_EQ(r.status, PlanStatus::kSuccess);
  const YawCheck yc = CheckYaw(r.trajectory, c.yaw);
  EXPECT_GT(yc.fast_samples, 100);
  EXPECT_LE(yc.worst_excess, 0.0);
  EXPECT_LE(yc.max_rate, c.yaw.rate_max + 1e-9);
}

TEST(YawPlanningTest, StartOutOfViewAtSpeedOrTooFastATurnIsInvalid) {
  const PlanningMap map = BuildPlanningMap(RandomMap(1, 2), 0.1, false);
  const PlannerConfig c = YawConfigured(ControlOrder::kAcc);
  std::unique_ptr<Planner> planner = MakePlanner(c);
  PlanRequest rq;
  rq.start_p = Eigen::Vector3d(0.35, 0.35, 0.0);
  rq.goal_p = Eigen::Vector3d(5.6, 5.5, 0.0);
  rq.start_v = Eigen::Vector3d(0.5, 0.2, 0.0);  // 0.54 m/s, above the threshold
  const double along = std::atan2(0.2, 0.5);
  rq.start_yaw = along + 1.0;  // 57 deg off the velocity, allowed 35
  EXPECT_EQ(planner->Plan(rq, map).status, PlanStatus::kInvalidStart);
  rq.start_yaw = along - 0.5;  // in view
  EXPECT_EQ(planner->Plan(rq, map).status, PlanStatus::kSuccess);
  rq.start_yaw_rate = 2.0;  // above rate_max
  EXPECT_EQ(planner->Plan(rq, map).status, PlanStatus::kInvalidStart);
}

// ---- (b) brute force ----

using Key4 = std::array<long long, 11>;

Key4 KeyOf(const PrimitiveState& s) {
  Key4 k;
  for (int i = 0; i < 3; ++i) {
    k[3 * i] = std::llround(s.p[i] / kStateQuantum);
    k[3 * i + 1] = std::llround(s.v[i] / kStateQuantum);
    k[3 * i + 2] = std::llround(s.a[i] / kStateQuantum);
  }
  k[9] = std::llround(s.yaw / kStateQuantum);
  k[10] = std::llround(s.yaw_rate / kStateQuantum);
  return k;
}

// Dijkstra over (p, v, [a], yaw, yaw rate) with every position control x every yaw input,
// pruning by the limits, the reference collision test and PrimitiveKeepsHeading. Depth is
// bounded by max_depth (large enough not to bind, the callers check it).
double BruteForce4D(const PrimitiveState& start, const Eigen::Vector3d& goal,
                    const OccupancyGrid& grid, const LatticeSearchOptions& opt, int max_depth) {
  const int nc = static_cast<int>(opt.axis_controls.size());
  std::vector<Eigen::Vector3d> controls;
  for (int z = 0; z < (opt.dim == 3 ? nc : 1); ++z)
    for (int y = 0; y < nc; ++y)
      for (int x = 0; x < nc; ++x)
        controls.emplace_back(opt.axis_controls[x], opt.axis_controls[y],
                              opt.dim == 3 ? opt.axis_controls[z] : 0.0);
  const int n_samples = LatticeSamplesPerPrimitive(opt.v_max, opt.dt, grid.resolution());
  HeuristicParams hp;
  hp.dim = opt.dim;
  hp.goal = goal;
  hp.goal_tolerance = opt.goal_tolerance;
  std::map<Key4, double> best;
  std::map<Key4, int> depth;
  std::map<Key4, PrimitiveState> states;
  std::map<Key4, bool> closed;
  using Item = std::pair<double, Key4>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const Key4 k0 = KeyOf(start);
  best[k0] = 0.0;
  depth[k0] = 0;
  states[k0] = start;
  open.push({0.0, k0});
  while (!open.empty()) {
    const auto [g, key] = open.top();
    open.pop();
    if (closed[key] || g > best[key]) continue;
    closed[key] = true;
    const PrimitiveState s = states[key];
    bool at_rest = true;
    if (opt.goal_at_rest) {
      for (int i = 0; i < opt.dim; ++i) at_rest = at_rest && std::abs(s.v[i]) <= opt.rest_speed;
      at_rest = at_rest && std::abs(s.yaw_rate) <= opt.rest_yaw_rate;
    }
    if (InGoalBox(hp, s.p.data()) && at_rest) return g;
    if (depth[key] >= max_depth) continue;
    for (const Eigen::Vector3d& u : controls) {
      for (const double w : opt.yaw_controls) {
        Primitive pr;
        pr.start = s;
        pr.u = u;
        pr.dt = opt.dt;
        pr.order = opt.order;
        pr.has_yaw = true;
        pr.yaw_u = w;
        if (!pr.WithinLimits(opt.dim, opt.v_max, opt.a_max)) continue;
        const PrimitiveState e = pr.Evaluate(opt.dt);
        if (std::abs(e.yaw_rate) > opt.yaw_rate_max + 1e-9) continue;
        const Key4 ke = KeyOf(e);
        if (ke == key) continue;
        if (!PrimitiveSweepFree(pr, opt.dim, grid, n_samples, opt.sweep)) continue;
        if (!PrimitiveKeepsHeading(pr, opt.heading)) continue;
        const double c = g + pr.ControlCost() + opt.rho * opt.dt + opt.yaw_weight * pr.YawCost();
        auto it = best.find(ke);
        if (it == best.end() || c < it->second) {
          best[ke] = c;
          depth[ke] = depth[key] + 1;
          states[ke] = e;
          open.push({c, ke});
        }
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

OccupancyGrid SmallGrid(int dim, std::uint64_t seed) {
  const Eigen::Vector3i size = dim == 2 ? Eigen::Vector3i(12, 12, 1) : Eigen::Vector3i(8, 8, 5);
  OccupancyGrid g(dim, Eigen::Vector3d::Zero(), size, 0.2, kFree);
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution occ(0.12);
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        const Eigen::Vector3d p = g.CenterOf(c);
        const double da = std::max(std::abs(p.x() - 0.5), std::abs(p.y() - 0.5));
        const double db = std::max(std::abs(p.x() - 1.5), std::abs(p.y() - 1.3));
        if (da > 0.35 && db > 0.35 && occ(rng)) g.Set(c, kOccupied);
      }
  return g;
}

LatticeSearchOptions SmallYawOptions(int dim, ControlOrder order, HeuristicKind heuristic) {
  LatticeSearchOptions opt;
  opt.dim = dim;
  opt.order = order;
  opt.axis_controls = AxisControlValues(1.0, 1, 1e9);
  opt.dt = 0.5;
  opt.v_max = 1.0;
  opt.a_max = 1.0;
  opt.rho = 5.0;
  opt.goal_tolerance = 0.3;
  opt.heuristic = heuristic;
  opt.max_expansions = 10000000;
  opt.max_time_ms = 1e7;
  opt.yaw_controls = YawControlValues(2.0, 1);
  opt.yaw_rate_max = 1.0;
  opt.yaw_weight = 0.5;
  opt.heading.half_angle = 30.0 * M_PI / 180.0;
  opt.heading.speed_threshold = 0.3;
  opt.heading.pieces = HeadingCheckPieces(1, opt.dt, opt.a_max, 0.3);
  return opt;
}

HeuristicParams SearchHeuristicParams(const LatticeSearchOptions& opt,
                                      const Eigen::Vector3d& goal) {
  HeuristicParams hp;
  hp.dim = opt.dim;
  hp.order = opt.order;
  hp.kind = opt.heuristic;
  hp.dt = opt.dt;
  hp.v_max = opt.v_max;
  hp.rho = opt.rho;
  hp.goal_tolerance = opt.goal_tolerance;
  hp.goal = goal;
  double u_abs = 0.0;
  for (const double u : opt.axis_controls) u_abs = std::max(u_abs, std::abs(u));
  const bool jrk = opt.order == ControlOrder::kJrk;
  hp.a_bound = jrk ? opt.a_max : std::min(u_abs, opt.a_max);
  hp.j_bound = jrk ? u_abs : 0.0;
  return hp;
}

TEST(YawPlanningTest, FourDSearchEqualsBruteForceAndHeuristicIsAdmissible) {
  struct Case {
    int dim;
    ControlOrder order;
    HeuristicKind heuristic;
    bool rest;
  };
  const std::vector<Case> cases = {{2, ControlOrder::kAcc, HeuristicKind::kCheap, false},
                                   {2, ControlOrder::kAcc, HeuristicKind::kLqmtSteps, false},
                                   {2, ControlOrder::kAcc, HeuristicKind::kLqmtSteps, true},
                                   {2, ControlOrder::kJrk, HeuristicKind::kLqmtSteps, false},
                                   {3, ControlOrder::kAcc, HeuristicKind::kLqmtSteps, false}};
  constexpr int kMaxDepth = 40;
  int solved = 0, turned = 0;
  for (const Case& cs : cases) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const OccupancyGrid grid = SmallGrid(cs.dim, seed);
      LatticeSearchOptions opt = SmallYawOptions(cs.dim, cs.order, cs.heuristic);
      if (cs.rest) {
        opt.goal_at_rest = true;
        LatticeRestTolerances(opt.axis_controls, opt.dt, opt.order, &opt.rest_speed, &opt.rest_acc);
        opt.rest_yaw_rate = 0.5 * 2.0 * opt.dt + 1e-9;
      }
      const Eigen::Vector3d goal(1.5, 1.3, cs.dim == 3 ? 0.7 : 0.0);
      PrimitiveState st;
      st.p = Eigen::Vector3d(0.5, 0.5, cs.dim == 3 ? 0.5 : 0.0);
      // 60 deg off the goal direction, outside the 30 deg half angle: it must turn.
      st.yaw = std::atan2(goal.y() - st.p.y(), goal.x() - st.p.x()) + M_PI / 3;
      LatticeSearch search;
      const LatticeSearchResult r = search.Search(st, goal, grid, opt);
      const double ref = BruteForce4D(st, goal, grid, opt, kMaxDepth);
      const std::string what = "dim " + std::to_string(cs.dim) + " seed " + std::to_string(seed);
      if (std::isinf(ref)) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath) << what;
        continue;
      }
      ++solved;
      ASSERT_EQ(r.status, PlanStatus::kSuccess) << what;
      ASSERT_LT(static_cast<int>(r.primitives.size()), kMaxDepth) << what;
      EXPECT_NEAR(r.cost, ref, 1e-9) << what;
      // The primitives chain in all four dimensions, their costs add up, and the position
      // heuristic never exceeds the cost to go (admissible: the yaw cost is >= 0).
      const HeuristicParams hp = SearchHeuristicParams(opt, goal);
      std::vector<double> edge;
      PrimitiveState s = st;
      double yaw_effort = 0.0;
      for (const Primitive& pr : r.primitives) {
        EXPECT_TRUE(pr.has_yaw);
        EXPECT_LT((pr.start.p - s.p).norm(), 1e-9) << what;
        EXPECT_LT(std::abs(pr.start.yaw - s.yaw), 1e-9) << what;
        EXPECT_LT(std::abs(pr.start.yaw_rate - s.yaw_rate), 1e-9) << what;
        EXPECT_TRUE(PrimitiveKeepsHeading(pr, opt.heading)) << what;
        edge.push_back(pr.ControlCost() + opt.rho * pr.dt + opt.yaw_weight * pr.YawCost());
        yaw_effort += pr.YawCost();
        s = pr.Evaluate(pr.dt);
      }
      double to_go = 0.0;
      for (const double e : edge) to_go += e;
      EXPECT_NEAR(to_go, r.cost, 1e-9) << what;
      EXPECT_NEAR(r.yaw_cost, yaw_effort, 1e-9) << what;
      if (yaw_effort > 0.0) ++turned;
      s = st;
      for (std::size_t k = 0; k < r.primitives.size(); ++k) {
        EXPECT_LE(Heuristic(hp, s.p.data(), s.v.data(), s.a.data()), to_go + 1e-9) << what;
        to_go -= edge[k];
        s = r.primitives[k].Evaluate(r.primitives[k].dt);
      }
    }
  }
  EXPECT_GE(solved, 7);
  EXPECT_GE(turned, solved / 2);  // the start heading was off: most plans turn
}

// A vacuous field of view (360 deg, no margin) and no yaw weight: the 4-D search finds the
// position-only optimum (yaw input 0 is always feasible from a zero yaw rate).
TEST(YawPlanningTest, VacuousConstraintGivesThePositionOptimum) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const OccupancyGrid grid = SmallGrid(2, seed);
    LatticeSearchOptions opt = SmallYawOptions(2, ControlOrder::kAcc, HeuristicKind::kLqmtSteps);
    opt.heading.half_angle = M_PI;
    opt.yaw_weight = 0.0;
    LatticeSearchOptions none = opt;
    none.yaw_controls.clear();
    PrimitiveState st;
    st.p = Eigen::Vector3d(0.5, 0.5, 0.0);
    st.yaw = 2.0;
    LatticeSearch search;
    const LatticeSearchResult with = search.Search(st, Eigen::Vector3d(1.5, 1.3, 0.0), grid, opt);
    const LatticeSearchResult without =
        search.Search(st, Eigen::Vector3d(1.5, 1.3, 0.0), grid, none);
    ASSERT_EQ(with.status, PlanStatus::kSuccess) << seed;
    ASSERT_EQ(without.status, PlanStatus::kSuccess) << seed;
    EXPECT_NEAR(with.cost, without.cost, 1e-9) << seed;
    EXPECT_GE(with.expanded, without.expanded) << seed;
    for (const Primitive& pr : without.primitives) EXPECT_FALSE(pr.has_yaw);
  }
}

// (c) Yaw none: the plans are those of the code before planned yaw existed (cost, expansions
// and duration printed by that code, bit for bit), and they carry no yaw profile.
TEST(YawPlanningTest, YawNoneIsTheSearchItWas) {
  struct Stored {
    int dim, order, rest, seed, status;
    long long expanded;
    double cost, duration;
  };
  const Stored stored[] = {
      {2, 2, 0, 1, 0, 469, 58.5, 5.5},
      {2, 2, 0, 2, 0, 345, 53, 5},
      {2, 2, 1, 1, 0, 2637, 83.190283302222156, 7.6815171720800191},
      {2, 2, 1, 2, 0, 3957, 74.62242627585843, 6.9549615224877606},
      {2, 3, 0, 1, 0, 2236, 81, 7.5},
      {2, 3, 0, 2, 0, 4377, 60, 5.5},
      {3, 2, 0, 1, 0, 70, 27.5, 2.5},
      {3, 2, 0, 2, 0, 977, 35.5, 3},
      // 3-D goal at rest: the rest bound of lqmt_steps (heuristic.h); 1645 and 10649 expansions
      // (cost ...265) with the free-end bound.
      {3, 2, 1, 1, 0, 227, 46.299059138952543, 4.0395990520988843},
      {3, 2, 1, 2, 0, 4037, 63.539858600015307, 5.7291994219750038},
      {3, 3, 0, 1, 0, 1057, 38, 3.5},
      {3, 3, 0, 2, 0, 1003, 39, 3.5},
  };
  for (const Stored& st : stored) {
    const PlanningMap map = BuildPlanningMap(RandomMap(st.seed, st.dim), 0.1, false);
    PlannerConfig c = SmallConfig(static_cast<ControlOrder>(st.order));
    ASSERT_EQ(c.yaw.mode, YawMode::kNone);  // the default
    // The stored 2-D goal-at-rest rows were printed with the free-end bound on 2-D maps, which
    // planner.rest_bound auto keeps (the default, on, finds plans of the same lattice cost with
    // fewer expansions; the rest tail after them, and so r.cost, can differ).
    c.rest_bound = RestBound::kAuto;
    std::unique_ptr<Planner> planner = MakePlanner(c);
    PlanRequest rq;
    rq.start_p = st.dim == 2 ? Eigen::Vector3d(0.35, 0.35, 0) : Eigen::Vector3d(0.35, 0.35, 0.35);
    rq.goal_p = st.dim == 2 ? Eigen::Vector3d(5.6, 5.5, 0) : Eigen::Vector3d(2.6, 2.7, 1.1);
    rq.start_v = Eigen::Vector3d(0.5, 0.2, 0);
    rq.start_yaw = 1.0;  // ignored without planned yaw
    rq.start_yaw_rate = 0.5;
    rq.goal_at_rest = st.rest != 0;
    const PlanResult r = planner->Plan(rq, map);
    const std::string what = "dim " + std::to_string(st.dim) + " order " +
                             std::to_string(st.order) + " rest " + std::to_string(st.rest) +
                             " seed " + std::to_string(st.seed);
    EXPECT_EQ(static_cast<int>(r.status), st.status) << what;
    EXPECT_EQ(r.expanded, st.expanded) << what;
    EXPECT_EQ(r.cost, st.cost) << what;
    EXPECT_EQ(r.trajectory.duration(), st.duration) << what;
    EXPECT_FALSE(r.trajectory.has_yaw_profile()) << what;
    EXPECT_EQ(r.trajectory.Sample(1.0).yaw_rate, 0.0) << what;
  }
}

// (d) Bad yaw keys: the message names the key, the value and what is allowed.
TEST(YawPlanningTest, ConfigValidationNamesBadYawKeys) {
  auto message = [](const PlannerConfig& c) -> std::string {
    try {
      c.Validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(YawConfigured(ControlOrder::kAcc)), "");
  EXPECT_EQ(message(PlannerConfig{}), "");
  struct Bad {
    void (*set)(PlannerConfig*);
    const char* expect;
  };
  const Bad bad[] = {
      {[](PlannerConfig* c) { c->yaw.rate_max = -1.0; }, "yaw.rate_max: -1: allowed > 0"},
      {[](PlannerConfig* c) { c->yaw.acc_max = 0.0; }, "yaw.acc_max: 0: allowed > 0"},
      {[](PlannerConfig* c) { c->yaw.samples = 0; }, "yaw.samples: 0: allowed [1, 10]"},
      {[](PlannerConfig* c) { c->yaw.fov_deg = 400.0; }, "yaw.fov_deg: 400: allowed (0, 360]"},
      {[](PlannerConfig* c) { c->yaw.margin_deg = -2.0; }, "yaw.margin_deg: -2: allowed >= 0"},
      {[](PlannerConfig* c) { c->yaw.speed_threshold = 0.0; },
       "yaw.speed_threshold: 0: allowed > 0"},
      {[](PlannerConfig* c) { c->yaw.weight = -0.5; }, "yaw.weight: -0.5: allowed >= 0"},
      {[](PlannerConfig* c) {
         c->yaw.fov_deg = 60.0;
         c->yaw.margin_deg = 30.0;
       },
       "yaw.margin_deg: 30: allowed < yaw.fov_deg / 2 = 30"},
      {[](PlannerConfig* c) {
         c->yaw.mode = YawMode::kPlanned;
         c->variant = PlannerVariant::kPathBased;
       },
       "yaw.mode: planned: allowed none with variant path_based"},
  };
  for (const Bad& b : bad) {
    PlannerConfig c;
    b.set(&c);
    const std::string m = message(c);
    EXPECT_EQ(m.rfind(b.expect, 0), 0u) << "got: " << m << "\nwanted: " << b.expect;
    EXPECT_THROW(MakePlanner(c), std::invalid_argument);
  }
  // The mode is a choice key: read as its names.
  try {
    config::ParseChoice<YawMode>("yaw.mode", "sometimes");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("none | planned"), std::string::npos) << e.what();
  }
  EXPECT_EQ(config::ParseChoice<YawMode>("yaw.mode", "planned"), YawMode::kPlanned);
}

}  // namespace
}  // namespace quadloop::planner
