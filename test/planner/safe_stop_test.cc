// Stopping in known-free space (planner/safe_stop.h): the stop check against hand-computed cases,
// the stop search (swerve where a straight brake hits), and the search planner's stop check on a
// vehicle that sees only 3 m ahead.
#include "planner/safe_stop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "planner/search_planner.h"

namespace quadloop::planner {
namespace {

// 2-D, res 0.125 (binary fractions: boundaries are exact), 40 x 40 cells, known free where
// pred(cell) holds.
template <typename Pred>
std::vector<std::uint8_t> Mask(const OccupancyGrid& g, Pred pred) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(g.num_cells()), 0);
  for (int y = 0; y < g.size().y(); ++y)
    for (int x = 0; x < g.size().x(); ++x) m[g.Index({x, y, 0})] = pred(x, y) ? 1 : 0;
  return m;
}

OccupancyGrid Grid8() {
  return OccupancyGrid(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(40, 40, 1), 0.125);
}

TrajectorySample State(double px, double py, double vx, double vy) {
  TrajectorySample s;
  s.p = Eigen::Vector3d(px, py, 0.0);
  s.v = Eigen::Vector3d(vx, vy, 0.0);
  return s;
}

TEST(SafeStopTest, DisplacementIsTheBrakingTrajectorysEndPlusLatency) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    TrajectorySample s;
    s.p = Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.v = Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.a = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double a_brake = 2.0 + 0.3 * k / 10.0;
    const Trajectory brake = MakeBrakingTrajectory(s, a_brake);
    const Eigen::Vector3d end = brake.Sample(brake.duration()).p;
    EXPECT_LT((s.p + BrakingDisplacement(s, a_brake) - end).norm(), 1e-9);
    EXPECT_LT((s.p + StopDisplacement(s, 0.2, a_brake) - end - 0.2 * s.v).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(brake.duration(), BrakingDuration(s, a_brake));
  }
  // Hand value: v = 1, a = 0, a_brake = 2: T = 1 s, displacement v T / 2 = 0.5 m.
  EXPECT_NEAR(BrakingDisplacement(State(0, 0, 1, 0), 2.0).x(), 0.5, 1e-15);
}

// v = 1 m/s, latency 0.125 s, a_brake 2: the stop reaches 0.125 + 0.5 = 0.625 m further.
TEST(SafeStopTest, StopInKnownFreeAtExactCellBoundaries) {
  const OccupancyGrid g = Grid8();
  // x < 3.0 known free.
  const auto ahead = Mask(g, [](int x, int) { return x < 24; });
  EXPECT_TRUE(StopInKnownFree(State(2.25, 1.0, 1, 0), 0.125, 2.0, g, ahead));  // ends at 2.875
  // Ends exactly at x = 3.0, which belongs to the unknown cell 24.
  EXPECT_FALSE(StopInKnownFree(State(2.375, 1.0, 1, 0), 0.125, 2.0, g, ahead));
  EXPECT_TRUE(StopInKnownFree(State(2.375 - 1e-9, 1.0, 1, 0), 0.125, 2.0, g, ahead));
  // Backwards: x >= 1.0 known free; ending exactly on x = 1.0 is inside cell 8.
  const auto behind = Mask(g, [](int x, int) { return x >= 8; });
  EXPECT_TRUE(StopInKnownFree(State(1.625, 1.0, -1, 0), 0.125, 2.0, g, behind));
  EXPECT_FALSE(StopInKnownFree(State(1.625 - 1e-9, 1.0, -1, 0), 0.125, 2.0, g, behind));
  // Latency alone: with none the same state stops 0.125 m shorter.
  EXPECT_TRUE(StopInKnownFree(State(2.375, 1.0, 1, 0), 0.0, 2.0, g, ahead));
}

TEST(SafeStopTest, StopInKnownFreeAtRestAndOutsideTheGrid) {
  const OccupancyGrid g = Grid8();
  const auto ahead = Mask(g, [](int x, int) { return x < 24; });
  EXPECT_TRUE(StopInKnownFree(State(2.99, 1.0, 0, 0), 0.5, 2.0, g, ahead));    // v = 0
  EXPECT_FALSE(StopInKnownFree(State(3.0, 1.0, 0, 0), 0.5, 2.0, g, ahead));    // unknown cell
  EXPECT_FALSE(StopInKnownFree(State(-0.01, 1.0, 0, 0), 0.5, 2.0, g, ahead));  // outside
  EXPECT_FALSE(StopInKnownFree(State(1.0, 5.0, 0, 0), 0.5, 2.0, g, ahead));    // outside (y)
  // Leaving the grid through its edge (all cells known free).
  const auto all = Mask(g, [](int, int) { return true; });
  EXPECT_FALSE(StopInKnownFree(State(4.7, 1.0, 1, 0), 0.0, 2.0, g, all));  // to 5.2 > 5.0
  EXPECT_TRUE(StopInKnownFree(State(4.4, 1.0, 1, 0), 0.0, 2.0, g, all));   // to 4.9
  // A state with an acceleration: the a T^2 / 12 term. v = 1, a = -1, a_brake = 2:
  // T = (2 + 1) / 2 = 1.5, displacement 0.75 - 2.25 / 12 = 0.5625.
  TrajectorySample s = State(2.4375 - 1e-9, 1.0, 1, 0);
  s.a.x() = -1.0;
  EXPECT_TRUE(StopInKnownFree(s, 0.0, 2.0, g, ahead));
  s.p.x() = 2.4375;
  EXPECT_FALSE(StopInKnownFree(s, 0.0, 2.0, g, ahead));
}

// Diagonal: the segment from (1.0625, 1.1) to (1.6875, 1.725) (v = (1, 1), latency 0.125,
// a_brake 2) crosses cell (9, 10) for only 0.053 m (less than half a cell: sampling could skip
// it) and never enters cell (10, 9).
TEST(SafeStopTest, StopInKnownFreeDiagonalTestsEveryCrossedCell) {
  const OccupancyGrid g = Grid8();
  const TrajectorySample s = State(1.0625, 1.1, 1, 1);
  EXPECT_TRUE(StopInKnownFree(s, 0.125, 2.0, g, Mask(g, [](int, int) { return true; })));
  EXPECT_FALSE(StopInKnownFree(s, 0.125, 2.0, g,
                               Mask(g, [](int x, int y) { return !(x == 9 && y == 10); })));
  EXPECT_TRUE(StopInKnownFree(s, 0.125, 2.0, g,
                              Mask(g, [](int x, int y) { return !(x == 10 && y == 9); })));
  // The end cell (13, 13) and one beyond it.
  EXPECT_FALSE(StopInKnownFree(s, 0.125, 2.0, g,
                               Mask(g, [](int x, int y) { return !(x == 13 && y == 13); })));
  EXPECT_TRUE(StopInKnownFree(s, 0.125, 2.0, g,
                              Mask(g, [](int x, int y) { return !(x == 14 && y == 14); })));
}

TEST(SafeStopTest, KnownFreeRangeHandCases) {
  const OccupancyGrid g = Grid8();
  const auto box = Mask(g, [](int x, int y) { return x < 24 && y < 8; });  // x < 3, y < 1
  const Eigen::Vector3d p(0.0625, 0.5, 0.0);
  EXPECT_NEAR(KnownFreeRange(p, {1, 0, 0}, g, box, 10.0), 2.9375, 1e-12);
  EXPECT_NEAR(KnownFreeRange(p, {5, 0, 7}, g, box, 10.0), 2.9375, 1e-12);   // 2-D: z ignored
  EXPECT_NEAR(KnownFreeRange(p, {-1, 0, 0}, g, box, 10.0), 0.0625, 1e-12);  // grid edge
  EXPECT_NEAR(KnownFreeRange(p, {1, 1, 0}, g, box, 10.0), 0.5 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(KnownFreeRange(p, {0, -1, 0}, g, box, 10.0), 0.5, 1e-12);
  EXPECT_NEAR(KnownFreeRange(p, {1, 0, 0}, g, box, 0.3), 0.3, 1e-15);      // capped
  EXPECT_EQ(KnownFreeRange({3.1, 0.5, 0}, {1, 0, 0}, g, box, 10.0), 0.0);  // not known free
  EXPECT_EQ(KnownFreeRange({-1, 0.5, 0}, {1, 0, 0}, g, box, 10.0), 0.0);   // outside
  // 3-D: up through a column known free for z < 1.5.
  const OccupancyGrid g3(3, Eigen::Vector3d(-1, -1, 0), Eigen::Vector3i(16, 16, 16), 0.125);
  std::vector<std::uint8_t> m3(static_cast<std::size_t>(g3.num_cells()), 0);
  for (int z = 0; z < 12; ++z) m3[g3.Index({8, 8, z})] = 1;
  EXPECT_NEAR(KnownFreeRange({0.0625, 0.0625, 0.25}, {0, 0, 1}, g3, m3, 10.0), 1.25, 1e-12);
  EXPECT_NEAR(KnownFreeRange({0.0625, 0.0625, 0.25}, {1, 0, 0}, g3, m3, 10.0), 0.0625, 1e-12);
}

TEST(SafeStopTest, KnownFreeMaskIsObservedAndFreeWhenInflated) {
  OccupancyGrid raw(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(20, 10, 1), 0.1);
  raw.Set({5, 5, 0}, kOccupied);
  for (int y = 0; y < 10; ++y) raw.Set({15, y, 0}, kUnknown);
  const PlanningMap map = BuildPlanningMap(raw, 0.1, false);
  const std::vector<std::uint8_t> m = KnownFreeMask(map);
  ASSERT_EQ(m.size(), raw.data().size());
  EXPECT_EQ(m[raw.Index({5, 5, 0})], 0);   // occupied
  EXPECT_EQ(m[raw.Index({6, 5, 0})], 0);   // in the inflation
  EXPECT_EQ(m[raw.Index({15, 3, 0})], 0);  // unknown (free on the planning map)
  EXPECT_EQ(map.inflated.At({15, 3, 0}), kFree);
  EXPECT_EQ(m[raw.Index({10, 2, 0})], 1);
  EXPECT_EQ(m[raw.Index({16, 3, 0})], 1);
}

// A straight line at 1 m/s from x = 0.0625: the stop (0.625 m further) first leaves x < 3.0
// at t = 2.3125 s.
TEST(SafeStopTest, TrajectoryStopsInKnownFreeFindsTheFirstFailure) {
  const OccupancyGrid g = Grid8();
  const auto ahead = Mask(g, [](int x, int) { return x < 24; });
  Trajectory line;
  for (int k = 0; k < 3; ++k) {  // three segments of 1 s
    PolySegment seg;
    seg.duration = 1.0;
    seg.coeffs.resize(3, 2);
    seg.coeffs.col(0) = Eigen::Vector3d(0.0625 + k, 1.0, 0.0);
    seg.coeffs.col(1) = Eigen::Vector3d(1.0, 0.0, 0.0);
    line.Append(seg);
  }
  double t_fail = 0.0;
  EXPECT_TRUE(TrajectoryStopsInKnownFree(line, 0.0, 2.3, 0.125, 2.0, g, ahead, &t_fail));
  EXPECT_EQ(t_fail, -1.0);
  EXPECT_FALSE(TrajectoryStopsInKnownFree(line, 0.0, 3.0, 0.125, 2.0, g, ahead, &t_fail));
  EXPECT_GE(t_fail, 2.3125);
  EXPECT_LE(t_fail, 2.3125 + kStopCheckMaxStep_s);
  EXPECT_FALSE(StopInKnownFree(line.Sample(t_fail), 0.125, 2.0, g, ahead));
  // A later start of the interval, and an empty one.
  EXPECT_FALSE(TrajectoryStopsInKnownFree(line, 2.5, 2.6, 0.125, 2.0, g, ahead, &t_fail));
  EXPECT_EQ(t_fail, 2.5);
  EXPECT_TRUE(TrajectoryStopsInKnownFree(line, 2.6, 2.5, 0.125, 2.0, g, ahead, &t_fail));
}

PlannerConfig StopConfig() {
  PlannerConfig c;
  c.u_max = 4.0;
  c.a_max = 4.0;
  c.v_max = 3.0;
  c.dt = 0.25;
  c.rho = 10.0;
  c.robot_radius = 0.0;
  c.max_time_ms = 1e6;  // the expansion budget binds, not the machine's load
  return c;
}

// A post of 1 x 3 cells 1.0 m ahead of a vehicle at 3 m/s, free on both sides. Braking
// straight needs at least v^2 / (2 a) = 1.125 m: it hits the post; the stop search swerves.
TEST(SafeStopTest, PlanStopSwervesWhereStraightBrakingHits) {
  OccupancyGrid raw(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(60, 100, 1), 0.1);
  for (int y = 49; y <= 51; ++y) raw.Set({20, y, 0}, kOccupied);  // x in [2.0, 2.1)
  const PlannerConfig c = StopConfig();
  const PlanningMap map = BuildPlanningMap(raw, c.robot_radius, false);
  const std::vector<std::uint8_t> known_free = KnownFreeMask(map);
  PlanRequest from;
  from.start_p = Eigen::Vector3d(1.0, 5.05, 0.0);
  from.start_v = Eigen::Vector3d(3.0, 0.0, 0.0);
  TrajectorySample s0;
  s0.p = from.start_p;
  s0.v = from.start_v;
  const Trajectory straight = MakeBrakingTrajectory(s0, c.a_max);
  EXPECT_FALSE(CheckTrajectoryDetailed(straight, map, c.v_max, c.a_max).collision_free);
  EXPECT_FALSE(StopInKnownFree(s0, 0.0, c.a_max, map.inflated, known_free));

  const PlanResult r = PlanStop(c, from, map, known_free);
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << ToString(r.status);
  EXPECT_LE(r.expanded, c.stop_max_expansions);
  const Trajectory& t = r.trajectory;
  const TrajectoryCheck check = CheckTrajectoryDetailed(t, map, c.v_max, c.a_max);
  EXPECT_TRUE(check.collision_free) << check.first_collision_t;
  EXPECT_TRUE(check.within_limits) << check.max_speed << " " << check.max_acc;
  const TrajectorySample s1 = t.Sample(t.duration());
  EXPECT_LT(s1.v.norm(), 1e-9);
  EXPECT_LT(s1.a.norm(), 1e-9);
  EXPECT_LT((t.Sample(0.0).p - from.start_p).norm(), 1e-12);
  EXPECT_LT((t.Sample(0.0).v - from.start_v).norm(), 1e-12);
  // It passes the post on a side.
  bool beside = false;
  for (double tt = 0.0; tt <= t.duration(); tt += 0.01) {
    const Eigen::Vector3d p = t.Sample(tt).p;
    if (p.x() >= 2.0 && p.x() < 2.1) beside = beside || p.y() < 4.9 || p.y() >= 5.2;
  }
  EXPECT_TRUE(beside);
  std::printf("stop search: %lld expanded, T %.2f s, %zu segments\n",
              static_cast<long long>(r.expanded), t.duration(), t.segments().size());
  // The lattice part ends at rest within the tolerance.
  const std::size_t n = t.segments().size();
  ASSERT_GE(n, 2u);
  double t_rest = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) t_rest += t.segments()[k].duration;
  double v_tol = 0.0, a_tol = 0.0;
  LatticeRestTolerances(AxisControlValues(c.u_max, c.samples, c.a_max), c.dt, ControlOrder::kAcc,
                        &v_tol, &a_tol);
  EXPECT_NEAR(v_tol, 0.5, 1e-8);
  EXPECT_LE(t.Sample(t_rest - 1e-12).v.cwiseAbs().maxCoeff(), v_tol);
}

TEST(SafeStopTest, PlanStopFromRestIsTrivial) {
  const OccupancyGrid raw(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(30, 30, 1), 0.1);
  const PlannerConfig c = StopConfig();
  const PlanningMap map = BuildPlanningMap(raw, c.robot_radius, false);
  PlanRequest from;
  from.start_p = Eigen::Vector3d(1.5, 1.5, 0.0);
  const PlanResult r = PlanStop(c, from, map, KnownFreeMask(map));
  ASSERT_EQ(r.status, PlanStatus::kSuccess);
  EXPECT_EQ(r.expanded, 1);
  EXPECT_LE(r.trajectory.duration(), 0.5);
  for (double tt = 0.0; tt <= r.trajectory.duration(); tt += 0.05) {
    EXPECT_LT((r.trajectory.Sample(tt).p - from.start_p).norm(), 1e-12);
  }
  // A start that is not known free is invalid.
  std::vector<std::uint8_t> none(static_cast<std::size_t>(raw.num_cells()), 0);
  EXPECT_EQ(PlanStop(c, from, map, none).status, PlanStatus::kInvalidStart);
}

// Known free only up to 0.8 m ahead of a vehicle at 3 m/s (x needs 1.125 m whatever y does).
TEST(SafeStopTest, PlanStopFailsInBoundedExpansionsWhenNoStopExists) {
  const OccupancyGrid raw(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(60, 60, 1), 0.1);
  PlannerConfig c = StopConfig();
  c.stop_max_expansions = 5000;
  const PlanningMap map = BuildPlanningMap(raw, c.robot_radius, false);
  std::vector<std::uint8_t> known_free(static_cast<std::size_t>(raw.num_cells()), 0);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 18; ++x) known_free[raw.Index({x, y, 0})] = 1;
  PlanRequest from;
  from.start_p = Eigen::Vector3d(1.0, 3.0, 0.0);
  from.start_v = Eigen::Vector3d(3.0, 0.0, 0.0);
  const PlanResult r = PlanStop(c, from, map, known_free);
  EXPECT_EQ(r.status, PlanStatus::kNoPath) << ToString(r.status);
  EXPECT_LE(r.expanded, c.stop_max_expansions);
  EXPECT_GT(r.expanded, 0);
  EXPECT_FALSE(r);
  // With more room (x < 2.5 known free) the same stop exists.
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 25; ++x) known_free[raw.Index({x, y, 0})] = 1;
  EXPECT_EQ(PlanStop(c, from, map, known_free).status, PlanStatus::kSuccess);
}

// The pitched vehicle: it has seen 3 m ahead (x < 4.0 known free, beyond unknown, which the
// planning map treats as free) and flies at 2.7 m/s toward a goal 10 m ahead.
struct Pitched {
  static constexpr double kLatency = 0.1, kABrake = 3.0, kKnownUpTo = 4.0, kCheckS = 0.5;
  OccupancyGrid raw{2, Eigen::Vector3d::Zero(), Eigen::Vector3i(140, 40, 1), 0.1};
  PlanningMap map;
  std::vector<std::uint8_t> known_free;
  PlanRequest rq;
  Pitched() {
    for (int y = 0; y < 40; ++y)
      for (int x = 40; x < 140; ++x) raw.Set({x, y, 0}, kUnknown);
    map = BuildPlanningMap(raw, 0.25, false);
    known_free = KnownFreeMask(map);
    rq.start_p = Eigen::Vector3d(1.0, 2.0, 0.0);
    rq.start_v = Eigen::Vector3d(2.7, 0.0, 0.0);
    rq.goal_p = Eigen::Vector3d(11.0, 2.0, 0.0);
    rq.known_free = &known_free;
    rq.latency_s = kLatency;
    rq.a_brake = kABrake;
  }
  static PlannerConfig Config(PlannerVariant variant, ControlOrder control, double u_max,
                              double dt) {
    PlannerConfig c;
    c.variant = variant;
    c.control = control;
    c.u_max = u_max;
    c.dt = dt;
    c.v_max = 4.0;
    c.a_max = kABrake;
    c.robot_radius = 0.25;
    c.max_time_ms = 1e6;
    return c;
  }
};

// The stop distance along x from speed v > 0 and acceleration a, written out here: v latency,
// then the braking quintic to rest over T = max(0.3, (2 v + |a|) / a_brake) with zero end
// velocity and acceleration, which covers v T / 2 + a T^2 / 12 (its closed-form integral).
double StopDistanceX(double v, double a) {
  const double T = std::max(0.3, (2.0 * v + std::abs(a)) / Pitched::kABrake);
  return v * Pitched::kLatency + 0.5 * v * T + a * T * T / 12.0;
}

// The speed bound at distance d before the unknown: the largest v with StopDistanceX(v, a) <= d
// (bisection; the distance grows with v for |a| <= a_brake).
double SpeedBound(double d, double a) {
  double lo = 0.0, hi = 10.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (StopDistanceX(mid, a) <= d ? lo : hi) = mid;
  }
  return lo;
}

TEST(SafeStopTest, SpeedBoundIsTheSqrtBoundWithoutAcceleration) {
  // a = 0: v lat + v^2 / a_b = d, v = a_b / 2 (sqrt(lat^2 + 4 d / a_b) - lat) (when T > 0.3).
  for (double d : {1.0, 2.0, 3.0}) {
    const double l = Pitched::kLatency, ab = Pitched::kABrake;
    EXPECT_NEAR(SpeedBound(d, 0.0), 0.5 * ab * (std::sqrt(l * l + 4.0 * d / ab) - l), 1e-9);
  }
}

// Samples of the plan over [0, kCheckS]: how many exceed the speed bound; every one must pass
// StopInKnownFree when `checked`.
int SamplesOverBound(const Trajectory& t, const Pitched& w, bool checked) {
  int over = 0;
  for (int k = 0; k <= 100; ++k) {
    const double tt = Pitched::kCheckS * k / 100.0;
    const TrajectorySample s = t.Sample(tt);
    const double d = Pitched::kKnownUpTo - s.p.x();
    if (s.v.x() > SpeedBound(d, s.a.x()) + 1e-9) ++over;
    if (checked) {
      EXPECT_TRUE(
          StopInKnownFree(s, Pitched::kLatency, Pitched::kABrake, w.map.inflated, w.known_free))
          << "t " << tt << " x " << s.p.x() << " v " << s.v.x() << " a " << s.a.x();
    }
  }
  return over;
}

TEST(SafeStopTest, PitchedVehicleSearchPlansStopInKnownFree) {
  Pitched w;
  struct Run {
    PlannerVariant variant;
    ControlOrder control;
    double u_max, dt;
  };
  // jrk: 12 m/s^3 for 0.25 s reaches a = -a_max in time (a jerk of 6 over 0.5 s does not).
  for (const Run& run : {Run{PlannerVariant::kSearch, ControlOrder::kAcc, 2.0, 0.5},
                         Run{PlannerVariant::kSearchCollisionCost, ControlOrder::kAcc, 2.0, 0.5},
                         Run{PlannerVariant::kSearch, ControlOrder::kJrk, 12.0, 0.25}}) {
    const std::string what = config::ToString(run.variant) + " " + config::ToString(run.control);
    const PlannerConfig c = Pitched::Config(run.variant, run.control, run.u_max, run.dt);
    auto planner = MakePlanner(c);
    PlanRequest off = w.rq;
    const PlanResult fast = planner->Plan(off, w.map);
    ASSERT_EQ(fast.status, PlanStatus::kSuccess) << what;
    EXPECT_GT(SamplesOverBound(fast.trajectory, w, false), 0) << what;  // the check matters
    EXPECT_FALSE(TrajectoryStopsInKnownFree(fast.trajectory, 0.0, Pitched::kCheckS,
                                            Pitched::kLatency, Pitched::kABrake, w.map.inflated,
                                            w.known_free, nullptr))
        << what;

    PlanRequest on = w.rq;
    on.stop_check_s = Pitched::kCheckS;
    const PlanResult safe = planner->Plan(on, w.map);
    ASSERT_EQ(safe.status, PlanStatus::kSuccess) << what << " " << ToString(safe.status);
    EXPECT_EQ(SamplesOverBound(safe.trajectory, w, true), 0) << what;
    EXPECT_TRUE(TrajectoryStopsInKnownFree(safe.trajectory, 0.0, Pitched::kCheckS,
                                           Pitched::kLatency, Pitched::kABrake, w.map.inflated,
                                           w.known_free, nullptr))
        << what;
    EXPECT_GT(safe.cost, fast.cost) << what;
    const TrajectoryCheck check = CheckTrajectoryDetailed(safe.trajectory, w.map, c.v_max, c.a_max);
    EXPECT_TRUE(check.collision_free && check.within_limits) << what;
    EXPECT_LE(
        (safe.trajectory.Sample(safe.trajectory.duration()).p - w.rq.goal_p).cwiseAbs().maxCoeff(),
        c.goal_tolerance + 1e-9)
        << what;
  }
}

TEST(SafeStopTest, PitchedVehicleFailuresAreOutrunsKnownFree) {
  Pitched w;
  PlanRequest on = w.rq;
  on.stop_check_s = Pitched::kCheckS;
  // jrk at 6 m/s^3 cannot brake hard enough within 0.5 s (a = -1.5 m/s^2 at t = 0.25 s, not
  // enough there).
  const PlanResult jrk =
      MakePlanner(Pitched::Config(PlannerVariant::kSearch, ControlOrder::kJrk, 6.0, 0.5))
          ->Plan(on, w.map);
  EXPECT_EQ(jrk.status, PlanStatus::kOutrunsKnownFree);
  EXPECT_STREQ(ToString(jrk.status), "outruns_known_free");
  // path_based: a post-check; it fails exactly when its unchecked plan fails the check.
  auto path =
      MakePlanner(Pitched::Config(PlannerVariant::kPathBased, ControlOrder::kAcc, 2.0, 0.5));
  const PlanResult plain = path->Plan(w.rq, w.map);
  ASSERT_EQ(plain.status, PlanStatus::kSuccess);
  const bool stops =
      TrajectoryStopsInKnownFree(plain.trajectory, 0.0, Pitched::kCheckS, Pitched::kLatency,
                                 Pitched::kABrake, w.map.inflated, w.known_free, nullptr);
  std::printf("path_based from 2.7 m/s stops in known free: %s\n", stops ? "yes" : "no");
  const PlanResult checked = path->Plan(on, w.map);
  EXPECT_EQ(checked.status, stops ? PlanStatus::kSuccess : PlanStatus::kOutrunsKnownFree);
  // A path-based plan that starts slower passes.
  on.start_v.x() = 0.5;
  const PlanResult slow = path->Plan(on, w.map);
  EXPECT_EQ(slow.status, PlanStatus::kSuccess) << ToString(slow.status);
}

// The stop check covers the plan's states over [0, stop_check_s] exactly, also when the first
// primitive outlasts it (dt 0.5 s, the loop's period 1/3 s). From rest at x0 = 0.985, known free
// up to x = K, acc control (inputs -2, 0, 2, v_max 4: the search's check samples every 0.0125 s;
// brake from zero acceleration, as the loop does under acc). The +2 primitive's state at t is
// x0 + t^2, v = 2 t; it stops v latency + v T / 2 further, T = max(0.3, 2 v / a_brake): from
// 0.325 s (the last sample before 1/3 s) at 1.2964, from 1/3 s at 1.3109, from its end state at
// 0.5 s (x 1.235, v 1, after the horizon) at 1.6683.
struct AtRest {
  static constexpr double kLatency = 0.1, kABrake = 3.0, kCheckS = 1.0 / 3.0, kX0 = 0.985;
  // The +2 primitive's state at time t.
  static TrajectorySample Accelerating(double t) { return State(kX0 + t * t, 2.0, 2.0 * t, 0.0); }
  OccupancyGrid raw{2, Eigen::Vector3d::Zero(), Eigen::Vector3i(140, 40, 1), 0.1};
  PlanningMap map;
  std::vector<std::uint8_t> known_free;
  PlanRequest rq;
  explicit AtRest(int known_cells) {
    for (int y = 0; y < 40; ++y)
      for (int x = known_cells; x < 140; ++x) raw.Set({x, y, 0}, kUnknown);
    map = BuildPlanningMap(raw, 0.25, false);
    known_free = KnownFreeMask(map);
    rq.start_p = Eigen::Vector3d(kX0, 2.0, 0.0);
    rq.goal_p = Eigen::Vector3d(11.0, 2.0, 0.0);
    rq.known_free = &known_free;
    rq.latency_s = kLatency;
    rq.a_brake = kABrake;
    rq.stop_check_s = kCheckS;
    rq.brake_keeps_acceleration = false;
  }
};

TEST(SafeStopTest, StopCheckEndsAtItsHorizonInsideAPrimitive) {
  PlannerConfig c = Pitched::Config(PlannerVariant::kSearch, ControlOrder::kAcc, 2.0, 0.5);
  c.stop_check_until = StopCheckUntil::kHorizon;
  auto planner = MakePlanner(c);
  // Known free up to 1.5: every state up to 1/3 s of the +2 primitive stops inside, its end
  // state (after the horizon) would not. The plan starts to move at once (v 1 after 0.5 s);
  // a check of the end state as well would defer the motion to the second primitive.
  {
    AtRest w(15);
    ASSERT_TRUE(StopInKnownFree(AtRest::Accelerating(AtRest::kCheckS), AtRest::kLatency,
                                AtRest::kABrake, w.map.inflated, w.known_free));
    ASSERT_FALSE(StopInKnownFree(AtRest::Accelerating(0.5), AtRest::kLatency, AtRest::kABrake,
                                 w.map.inflated, w.known_free));
    const PlanResult r = planner->Plan(w.rq, w.map);
    ASSERT_EQ(r.status, PlanStatus::kSuccess) << ToString(r.status);
    EXPECT_NEAR(r.trajectory.Sample(0.5).v.x(), 1.0, 1e-9);
    EXPECT_TRUE(TrajectoryStopsInKnownFree(r.trajectory, 0.0, AtRest::kCheckS, AtRest::kLatency,
                                           AtRest::kABrake, w.map.inflated, w.known_free, nullptr,
                                           false));
    // primitive_end (and auto, on this 2-D map) tests the end state too: the plan rests first.
    for (StopCheckUntil until : {StopCheckUntil::kPrimitiveEnd, StopCheckUntil::kAuto}) {
      PlannerConfig strict = c;
      strict.stop_check_until = until;
      const PlanResult deferred = MakePlanner(strict)->Plan(w.rq, w.map);
      ASSERT_EQ(deferred.status, PlanStatus::kSuccess) << ToString(deferred.status);
      EXPECT_NEAR(deferred.trajectory.Sample(0.5).v.x(), 0.0, 1e-9);
      EXPECT_GT(deferred.cost, r.cost);
    }
  }
  // Known free up to 1.3: the +2 primitive passes at every sample up to 0.325 s but not at 1/3 s
  // itself, so it is refused; the plan's states up to 1/3 s all stop inside.
  {
    AtRest w(13);
    ASSERT_TRUE(StopInKnownFree(AtRest::Accelerating(0.325), AtRest::kLatency, AtRest::kABrake,
                                w.map.inflated, w.known_free));
    ASSERT_FALSE(StopInKnownFree(AtRest::Accelerating(AtRest::kCheckS), AtRest::kLatency,
                                 AtRest::kABrake, w.map.inflated, w.known_free));
    const PlanResult r = planner->Plan(w.rq, w.map);
    ASSERT_EQ(r.status, PlanStatus::kSuccess) << ToString(r.status);
    EXPECT_LT(r.trajectory.Sample(0.5).v.x(), 1.0 - 1e-6);
    EXPECT_TRUE(TrajectoryStopsInKnownFree(r.trajectory, 0.0, AtRest::kCheckS, AtRest::kLatency,
                                           AtRest::kABrake, w.map.inflated, w.known_free, nullptr,
                                           false));
  }
}

}  // namespace
}  // namespace quadloop::planner
