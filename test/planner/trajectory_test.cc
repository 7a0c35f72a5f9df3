// Trajectory evaluation and checks (planner/trajectory.h).
#include "planner/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "planner/planning_map.h"

namespace quadloop::planner {
namespace {

PolySegment RandomSegment(std::mt19937_64& rng, int degree, double duration) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PolySegment s;
  s.duration = duration;
  s.coeffs.resize(3, degree + 1);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k <= degree; ++k) s.coeffs(r, k) = u(rng);
  }
  return s;
}

TEST(TrajectoryTest, SampleMatchesNaivePowerSumAndDifferences) {
  std::mt19937_64 rng(1);
  const PolySegment s = RandomSegment(rng, 7, 1.7);
  for (double t : {0.0, 0.3, 1.1, 1.7}) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = p, a = p, j = p;
    for (int k = 0; k <= 7; ++k) {
      p += s.coeffs.col(k) * std::pow(t, k);
      if (k >= 1) v += k * s.coeffs.col(k) * std::pow(t, k - 1);
      if (k >= 2) a += k * (k - 1) * s.coeffs.col(k) * std::pow(t, k - 2);
      if (k >= 3) j += k * (k - 1) * (k - 2) * s.coeffs.col(k) * std::pow(t, k - 3);
    }
    EXPECT_LT((EvaluateSegment(s, t, 0) - p).norm(), 1e-12);
    EXPECT_LT((EvaluateSegment(s, t, 1) - v).norm(), 1e-12);
    EXPECT_LT((EvaluateSegment(s, t, 2) - a).norm(), 1e-11);
    EXPECT_LT((EvaluateSegment(s, t, 3) - j).norm(), 1e-10);
    // Central differences agree with the analytic derivative.
    const double h = 1e-5;
    const Eigen::Vector3d fd =
        (EvaluateSegment(s, t + h, 0) - EvaluateSegment(s, t - h, 0)) / (2 * h);
    EXPECT_LT((fd - v).norm(), 1e-6);
  }
}

TEST(TrajectoryTest, PiecewiseLookupClampingAndYaw) {
  Trajectory traj;
  EXPECT_TRUE(traj.empty());
  EXPECT_EQ(traj.Sample(1.0).p, Eigen::Vector3d::Zero());
  // Segment 1: p = (t, 0, 0) for 2 s; segment 2: p = (2 + t + t^2, 0, 0) for 1 s.
  PolySegment a, b;
  a.duration = 2.0;
  a.coeffs = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 2);
  a.coeffs(0, 1) = 1.0;
  b.duration = 1.0;
  b.coeffs = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 3);
  b.coeffs(0, 0) = 2.0;
  b.coeffs(0, 1) = 1.0;
  b.coeffs(0, 2) = 1.0;
  traj.Append(a);
  traj.Append(b);
  traj.yaw = 0.7;
  EXPECT_DOUBLE_EQ(traj.duration(), 3.0);
  EXPECT_DOUBLE_EQ(traj.Sample(1.5).p.x(), 1.5);
  EXPECT_DOUBLE_EQ(traj.Sample(2.0).p.x(), 2.0);  // boundary belongs to the next segment
  EXPECT_DOUBLE_EQ(traj.Sample(2.0).a.x(), 2.0);
  EXPECT_DOUBLE_EQ(traj.Sample(2.5).p.x(), 2.75);
  EXPECT_DOUBLE_EQ(traj.Sample(-1.0).p.x(), 0.0);  // clamped
  const TrajectorySample end = traj.Sample(10.0);  // past the end: end of the last segment
  EXPECT_DOUBLE_EQ(end.p.x(), 4.0);
  EXPECT_DOUBLE_EQ(end.v.x(), 3.0);
  EXPECT_DOUBLE_EQ(end.a.x(), 2.0);
  EXPECT_DOUBLE_EQ(end.yaw, 0.7);
  EXPECT_EQ(end.yaw_rate, 0.0);
  EXPECT_EQ(traj.segments().size(), 2u);
  PolySegment bad;
  bad.duration = -1.0;
  bad.coeffs = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 1);
  EXPECT_THROW(traj.Append(bad), std::invalid_argument);
}

TEST(TrajectoryTest, IntegralSquaredDerivativeMatchesQuadrature) {
  std::mt19937_64 rng(2);
  Trajectory traj;
  traj.Append(RandomSegment(rng, 5, 1.3));
  traj.Append(RandomSegment(rng, 7, 0.6));
  for (int order : {0, 1, 2, 3}) {
    double num = 0.0;
    for (const PolySegment& s : traj.segments()) {
      const int n = 20000;
      for (int i = 0; i < n; ++i) {  // midpoint rule
        num += EvaluateSegment(s, (i + 0.5) * s.duration / n, order).squaredNorm() * s.duration / n;
      }
    }
    EXPECT_NEAR(IntegralSquaredDerivative(traj, order), num, 1e-6 * (1 + num)) << order;
  }
}

PlanningMap WallMap() {
  // 10 x 10 m, 0.1 m cells, a wall at x in [5, 5.1), y < 6.
  OccupancyGrid g(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(100, 100, 1), 0.1);
  for (int y = 0; y < 60; ++y) g.Set(Eigen::Vector3i(50, y, 0), kOccupied);
  return BuildPlanningMap(g, 0.0, false);
}

Trajectory Line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double duration) {
  PolySegment s;
  s.duration = duration;
  s.coeffs.resize(3, 2);
  s.coeffs.col(0) = from;
  s.coeffs.col(1) = (to - from) / duration;
  Trajectory t;
  t.Append(s);
  return t;
}

TEST(TrajectoryTest, CheckFindsCollisionsAndLimits) {
  const PlanningMap map = WallMap();
  double clearance = -1;
  // Crosses the one-cell wall fast: sampling at <= half a cell per step cannot jump over it.
  const Trajectory through = Line({1, 3, 0}, {9, 3, 0}, 1.0);
  EXPECT_FALSE(CheckTrajectory(through, map, 100.0, 100.0, &clearance));
  EXPECT_EQ(clearance, 0.0);
  const TrajectoryCheck c = CheckTrajectoryDetailed(through, map, 100.0, 100.0);
  EXPECT_FALSE(c.collision_free);
  EXPECT_NEAR(c.first_collision_t, (5.0 - 1.0) / 8.0, 0.01);
  // Above the wall: free; clearance = distance of the closest cell centre to the wall top.
  const Trajectory above = Line({1, 8, 0}, {9, 8, 0}, 8.0);
  EXPECT_TRUE(CheckTrajectory(above, map, 1.0, 1.0, &clearance));
  EXPECT_NEAR(clearance, 8.05 - 5.95, 1e-9);
  // Same path, too fast for v_max = 0.9 (per axis speed is 1).
  EXPECT_FALSE(CheckTrajectory(above, map, 0.9, 1.0, nullptr));
  const TrajectoryCheck lim = CheckTrajectoryDetailed(above, map, 0.9, 1.0);
  EXPECT_TRUE(lim.collision_free);
  EXPECT_FALSE(lim.within_limits);
  EXPECT_NEAR(lim.max_speed, 1.0, 1e-12);
  // Leaving the map is a collision.
  EXPECT_FALSE(CheckTrajectory(Line({1, 8, 0}, {11, 8, 0}, 10.0), map, 2.0, 2.0, nullptr));
}

// Largest per-axis |a| over n + 1 evenly spaced samples of `t`, both ends included.
double PeakAcceleration(const Trajectory& t, int n = 4000) {
  double peak = 0.0;
  for (int i = 0; i <= n; ++i) {
    peak = std::max(peak, t.Sample(t.duration() * i / n).a.cwiseAbs().maxCoeff());
  }
  return peak;
}

// A state with per-axis |v| <= v_max and |a| <= a_max.
TrajectorySample RandomState(std::mt19937_64& rng, double v_max, double a_max) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TrajectorySample s;
  s.p = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10.0;
  s.v = Eigen::Vector3d(u(rng), u(rng), u(rng)) * v_max;
  s.a = Eigen::Vector3d(u(rng), u(rng), u(rng)) * a_max;
  s.yaw = u(rng);
  return s;
}

TEST(TrajectoryTest, BrakingStartsAtTheStateEndsAtRestWithinAMax) {
  std::mt19937_64 rng(7);
  const double v_max = 3.0, a_max = 2.0;
  for (int k = 0; k < 200; ++k) {
    TrajectorySample s = RandomState(rng, v_max, a_max);
    if (k == 0) s.v = s.a = Eigen::Vector3d::Zero();  // already at rest: holds still
    if (k == 1) s.v = Eigen::Vector3d(v_max, -v_max, v_max), s.a.setZero();  // fastest
    const Trajectory brake = MakeBrakingTrajectory(s, a_max);
    ASSERT_EQ(brake.segments().size(), 1u);
    EXPECT_EQ(brake.yaw, s.yaw);
    // p, v and a continuous with the state it starts from.
    const TrajectorySample b = brake.Sample(0.0);
    EXPECT_LT((b.p - s.p).norm(), 1e-12) << k;
    EXPECT_LT((b.v - s.v).norm(), 1e-12) << k;
    EXPECT_LT((b.a - s.a).norm(), 1e-12) << k;
    // At rest at the end.
    const TrajectorySample e = brake.Sample(brake.duration());
    EXPECT_LT(e.v.norm(), 1e-9) << k;
    EXPECT_LT(e.a.norm(), 1e-9) << k;
    // Per-axis acceleration within a_max at every sample (it has no jerk limit to respect).
    EXPECT_LE(PeakAcceleration(brake), a_max + 1e-9) << k;
  }
}

TEST(TrajectoryTest, SettleEndsAtRestAtItsEndPoint) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double v_max = 3.0, a_max = 2.0;
  for (int k = 0; k < 200; ++k) {
    const TrajectorySample s = RandomState(rng, v_max, a_max);
    const Eigen::Vector3d goal = s.p + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 5.0;
    const Trajectory settle = MakeSettleTrajectory(s, goal, v_max, a_max);
    EXPECT_EQ(settle.yaw, s.yaw);
    const TrajectorySample b = settle.Sample(0.0);
    EXPECT_LT((b.p - s.p).norm(), 1e-12) << k;
    EXPECT_LT((b.v - s.v).norm(), 1e-12) << k;
    EXPECT_LT((b.a - s.a).norm(), 1e-12) << k;
    const TrajectorySample e = settle.Sample(settle.duration());
    EXPECT_LT((e.p - goal).norm(), 1e-9) << k;
    EXPECT_LT(e.v.norm(), 1e-9) << k;
    EXPECT_LT(e.a.norm(), 1e-9) << k;
  }
  // From rest, the duration keeps it within v_max and a_max (per axis, hence in norm too).
  for (int k = 0; k < 100; ++k) {
    TrajectorySample s = RandomState(rng, v_max, a_max);
    s.v = s.a = Eigen::Vector3d::Zero();
    const Eigen::Vector3d goal = s.p + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20.0;
    const Trajectory settle = MakeSettleTrajectory(s, goal, v_max, a_max);
    double speed = 0.0;
    for (int i = 0; i <= 4000; ++i) {
      speed = std::max(speed, settle.Sample(settle.duration() * i / 4000).v.norm());
    }
    EXPECT_LE(speed, v_max + 1e-9) << k;
    EXPECT_LE(PeakAcceleration(settle), a_max + 1e-9) << k;
  }
}

TEST(TrajectoryTest, AppendKeepsTheHeadAndContinuesWithTheTail) {
  TrajectorySample s;
  s.p = Eigen::Vector3d(1, 2, 3);
  s.v = Eigen::Vector3d(1, -1, 0.5);
  Trajectory head = MakeBrakingTrajectory(s, 2.0);
  head.yaw = 0.7;
  const double head_end = head.duration();
  const TrajectorySample stop = head.Sample(head_end);
  const Trajectory tail = MakeSettleTrajectory(stop, Eigen::Vector3d(4, 4, 3), 3.0, 2.0);
  AppendTrajectory(&head, tail);
  EXPECT_EQ(head.segments().size(), 2u);
  EXPECT_NEAR(head.duration(), head_end + tail.duration(), 1e-12);
  EXPECT_EQ(head.yaw, 0.7);
  EXPECT_LT((head.Sample(head_end).p - stop.p).norm(), 1e-12);
  EXPECT_LT((head.Sample(head.duration()).p - Eigen::Vector3d(4, 4, 3)).norm(), 1e-9);
}

}  // namespace
}  // namespace quadloop::planner
