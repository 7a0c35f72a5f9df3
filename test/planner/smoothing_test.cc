// Minimum-jerk / minimum-snap polynomials (planner/polynomial_smoothing.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "planner/polynomial_smoothing.h"

namespace quadloop::planner {
namespace {

struct Problem {
  std::vector<Eigen::Vector3d> waypoints;
  std::vector<double> times;
  SmoothingStart start;
};

Problem RandomProblem(int n_seg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-3.0, 3.0), ut(0.3, 3.0);
  Problem p;
  for (int i = 0; i <= n_seg; ++i) p.waypoints.emplace_back(u(rng), u(rng), u(rng));
  for (int i = 0; i < n_seg; ++i) p.times.push_back(ut(rng));
  p.start.v = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.5;
  p.start.a = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.5;
  return p;
}

double Scale(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return 1.0 + std::max(a.norm(), b.norm());
}

TEST(SmoothingTest, OneSegmentRestToRestIsTheClosedFormQuintic) {
  const Eigen::Vector3d p0(1, -2, 0.5), p1(4, 2, -1);
  const double T = 2.5;
  const Trajectory t =
      SmoothThroughWaypoints({p0, p1}, {T}, SmoothingStart{}, SmoothingOrder::kMinJerk);
  ASSERT_EQ(t.segments().size(), 1u);
  EXPECT_EQ(t.segments()[0].coeffs.cols(), 6);
  for (double tt = 0; tt <= T; tt += 0.05) {
    const double s = tt / T;
    const Eigen::Vector3d expected =
        p0 + (p1 - p0) * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
    EXPECT_LT((t.Sample(tt).p - expected).norm(), 1e-10) << tt;
  }
}

TEST(SmoothingTest, OneSegmentMovingStartMatchesBoundaryConditions) {
  SmoothingStart start;
  start.v = Eigen::Vector3d(1.0, -0.5, 0.2);
  start.a = Eigen::Vector3d(-0.3, 0.4, 0.0);
  for (SmoothingOrder order : {SmoothingOrder::kMinJerk, SmoothingOrder::kMinSnap}) {
    const Trajectory t = SmoothThroughWaypoints({{0, 0, 0}, {3, 1, 2}}, {2.0}, start, order);
    EXPECT_LT((t.Sample(0).v - start.v).norm(), 1e-10);
    EXPECT_LT((t.Sample(0).a - start.a).norm(), 1e-10);
    EXPECT_LT((t.Sample(2.0).p - Eigen::Vector3d(3, 1, 2)).norm(), 1e-10);
    EXPECT_LT(t.Sample(2.0).v.norm(), 1e-10);
    EXPECT_LT(t.Sample(2.0).a.norm(), 1e-10);
  }
}

// Through the waypoints, boundary conditions, and continuity C^(2r-2) at the interior joints:
// imposed up to r-1, the rest is the optimality condition, so it checks the solve.
TEST(SmoothingTest, ManySegmentsInterpolateAndAreSmooth) {
  for (SmoothingOrder order : {SmoothingOrder::kMinJerk, SmoothingOrder::kMinSnap}) {
    const int r = static_cast<int>(order);
    for (int n_seg : {1, 2, 5, 12, 30}) {
      const Problem p = RandomProblem(n_seg, 10 * n_seg + r);
      const Trajectory t = SmoothThroughWaypoints(p.waypoints, p.times, p.start, order);
      ASSERT_EQ(static_cast<int>(t.segments().size()), n_seg);
      const auto& segs = t.segments();
      for (int i = 0; i < n_seg; ++i) {
        EXPECT_EQ(segs[i].coeffs.cols(), 2 * r);
        EXPECT_DOUBLE_EQ(segs[i].duration, p.times[i]);
        EXPECT_LT((EvaluateSegment(segs[i], 0, 0) - p.waypoints[i]).norm(), 1e-9);
        EXPECT_LT((EvaluateSegment(segs[i], p.times[i], 0) - p.waypoints[i + 1]).norm(), 1e-8);
      }
      EXPECT_LT((EvaluateSegment(segs[0], 0, 1) - p.start.v).norm(), 1e-9);
      EXPECT_LT((EvaluateSegment(segs[0], 0, 2) - p.start.a).norm(), 1e-9);
      EXPECT_LT(EvaluateSegment(segs.back(), p.times.back(), 1).norm(), 1e-8);
      EXPECT_LT(EvaluateSegment(segs.back(), p.times.back(), 2).norm(), 1e-8);
      for (int i = 0; i + 1 < n_seg; ++i) {
        for (int m = 0; m <= 2 * r - 2; ++m) {
          const Eigen::Vector3d left = EvaluateSegment(segs[i], p.times[i], m);
          const Eigen::Vector3d right = EvaluateSegment(segs[i + 1], 0, m);
          EXPECT_LT((left - right).norm(), 1e-6 * Scale(left, right))
              << "order " << r << " n_seg " << n_seg << " joint " << i << " derivative " << m;
        }
      }
    }
  }
}

// Each solution minimises its own cost over functions that satisfy both problems' constraints.
TEST(SmoothingTest, EachOrderIsOptimalForItsOwnCost) {
  for (int n_seg : {1, 3, 8}) {
    const Problem p = RandomProblem(n_seg, 77 + n_seg);
    const Trajectory jerk =
        SmoothThroughWaypoints(p.waypoints, p.times, p.start, SmoothingOrder::kMinJerk);
    const Trajectory snap =
        SmoothThroughWaypoints(p.waypoints, p.times, p.start, SmoothingOrder::kMinSnap);
    EXPECT_LE(IntegralSquaredDerivative(jerk, 3), IntegralSquaredDerivative(snap, 3) * (1 + 1e-9));
    EXPECT_LE(IntegralSquaredDerivative(snap, 4), IntegralSquaredDerivative(jerk, 4) * (1 + 1e-9));
  }
}

TEST(SmoothingTest, WideRangeOfSegmentTimesStaysAccurate) {
  Problem p = RandomProblem(6, 5);
  p.times = {0.05, 8.0, 0.2, 20.0, 1.0, 0.1};
  const Trajectory t =
      SmoothThroughWaypoints(p.waypoints, p.times, p.start, SmoothingOrder::kMinSnap);
  for (std::size_t i = 0; i < p.times.size(); ++i) {
    EXPECT_LT((EvaluateSegment(t.segments()[i], p.times[i], 0) - p.waypoints[i + 1]).norm(), 1e-6);
  }
  for (std::size_t i = 0; i + 1 < p.times.size(); ++i) {
    for (int m = 1; m <= 3; ++m) {
      const Eigen::Vector3d left = EvaluateSegment(t.segments()[i], p.times[i], m);
      const Eigen::Vector3d right = EvaluateSegment(t.segments()[i + 1], 0, m);
      EXPECT_LT((left - right).norm(), 1e-6 * Scale(left, right)) << i << " " << m;
    }
  }
}

TEST(SmoothingTest, RejectsBadInput) {
  const SmoothingStart s;
  EXPECT_THROW(SmoothThroughWaypoints({{0, 0, 0}}, {}, s, SmoothingOrder::kMinJerk),
               std::invalid_argument);
  EXPECT_THROW(
      SmoothThroughWaypoints({{0, 0, 0}, {1, 0, 0}}, {1.0, 2.0}, s, SmoothingOrder::kMinJerk),
      std::invalid_argument);
  EXPECT_THROW(SmoothThroughWaypoints({{0, 0, 0}, {1, 0, 0}}, {0.0}, s, SmoothingOrder::kMinSnap),
               std::invalid_argument);
  EXPECT_THROW(config::ParseChoice<SmoothingOrder>("order", "min_crackle"), std::invalid_argument);
  EXPECT_EQ(config::ParseChoice<SmoothingOrder>("order", "min_snap"), SmoothingOrder::kMinSnap);
}

TEST(SmoothingTest, TrapezoidalTime) {
  EXPECT_DOUBLE_EQ(TrapezoidalTime(0.0, 1.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(TrapezoidalTime(10.0, 2.0, 1.0), 10.0 / 2.0 + 2.0);  // cruise phase
  EXPECT_DOUBLE_EQ(TrapezoidalTime(1.0, 2.0, 1.0), 2.0);                // triangular: 2 sqrt(L/a)
  // Continuous at the switch L = v^2 / a.
  EXPECT_NEAR(TrapezoidalTime(4.0 - 1e-9, 2.0, 1.0), TrapezoidalTime(4.0, 2.0, 1.0), 1e-6);
}

}  // namespace
}  // namespace quadloop::planner
