// Primitives: closed-form states, extrema and limits against dense sampling.
#include "planner/primitive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace quadloop::planner {
namespace {

TEST(PrimitiveTest, EvaluateMatchesSegment) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  for (ControlOrder order : {ControlOrder::kAcc, ControlOrder::kJrk}) {
    for (int k = 0; k < 50; ++k) {
      Primitive pr;
      pr.order = order;
      pr.dt = 0.3 + 0.1 * (k % 7);
      pr.start.p = Eigen::Vector3d(d(rng), d(rng), d(rng));
      pr.start.v = Eigen::Vector3d(d(rng), d(rng), d(rng));
      if (order == ControlOrder::kJrk) pr.start.a = Eigen::Vector3d(d(rng), d(rng), d(rng));
      pr.u = Eigen::Vector3d(d(rng), d(rng), d(rng));
      const PolySegment seg = pr.ToSegment();
      for (double t : {0.0, 0.37 * pr.dt, pr.dt}) {
        const PrimitiveState s = pr.Evaluate(t);
        EXPECT_LT((s.p - EvaluateSegment(seg, t, 0)).norm(), 1e-12);
        EXPECT_LT((s.v - EvaluateSegment(seg, t, 1)).norm(), 1e-12);
        EXPECT_LT((s.a - EvaluateSegment(seg, t, 2)).norm(), 1e-12);
      }
      // Velocity is the derivative of position (finite difference).
      const double h = 1e-6, t = 0.5 * pr.dt;
      const Eigen::Vector3d fd = (pr.Evaluate(t + h).p - pr.Evaluate(t - h).p) / (2 * h);
      EXPECT_LT((fd - pr.Evaluate(t).v).norm(), 1e-6);
    }
  }
}

TEST(PrimitiveTest, ClosedFormExtremaMatchDenseSampling) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (ControlOrder order : {ControlOrder::kAcc, ControlOrder::kJrk}) {
    for (int k = 0; k < 500; ++k) {
      const double v0 = d(rng), a0 = order == ControlOrder::kJrk ? d(rng) : 0.0, u = d(rng);
      const double dt = 1.0;
      double vmax = 0.0, amax = 0.0;
      for (int j = 0; j <= 20000; ++j) {
        const double t = dt * j / 20000.0;
        vmax = std::max(vmax, std::abs(AxisVelocity(v0, a0, u, t, order)));
        amax = std::max(amax, std::abs(AxisAcceleration(a0, u, t, order)));
      }
      const double vcf = AxisMaxAbsVelocity(v0, a0, u, dt, order);
      const double acf = AxisMaxAbsAcceleration(a0, u, dt, order);
      EXPECT_GE(vcf, vmax - 1e-12);
      EXPECT_LE(vcf, vmax + 1e-6);
      EXPECT_GE(acf, amax - 1e-12);
      EXPECT_LE(acf, amax + 1e-6);
      // Limits exactly at the closed-form extremum pass, slightly below fail.
      EXPECT_TRUE(AxisWithinLimits(v0, a0, u, dt, order, vcf, acf));
      if (vcf > 1e-3) {
        EXPECT_FALSE(AxisWithinLimits(v0, a0, u, dt, order, vcf - 1e-6, acf));
      }
    }
  }
}

TEST(PrimitiveTest, StationaryTimesZeroTheVelocity) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  int found = 0;
  for (ControlOrder order : {ControlOrder::kAcc, ControlOrder::kJrk}) {
    for (int k = 0; k < 500; ++k) {
      const double v0 = d(rng), a0 = order == ControlOrder::kJrk ? d(rng) : 0.0, u = d(rng);
      double ts[2];
      const int n = AxisStationaryTimes(v0, a0, u, 1.0, order, ts);
      for (int i = 0; i < n; ++i) {
        EXPECT_GT(ts[i], 0.0);
        EXPECT_LT(ts[i], 1.0);
        EXPECT_NEAR(AxisVelocity(v0, a0, u, ts[i], order), 0.0, 1e-9);
        ++found;
      }
      if (n == 2) {
        EXPECT_LE(ts[0], ts[1]);
      }
      // No sign change of v between consecutive samples without a reported time.
      int changes = 0;
      double prev = v0;
      for (int j = 1; j <= 1000; ++j) {
        const double vj = AxisVelocity(v0, a0, u, j / 1000.0, order);
        if ((prev < 0) != (vj < 0) && prev != 0.0) ++changes;
        prev = vj;
      }
      EXPECT_LE(changes, n);
    }
  }
  EXPECT_GT(found, 100);
}

TEST(PrimitiveTest, ControlSetIsTheGridProduct) {
  EXPECT_EQ(ControlSet(2, 1.0, 1, 10.0).size(), 9u);
  EXPECT_EQ(ControlSet(3, 1.0, 1, 10.0).size(), 27u);
  EXPECT_EQ(ControlSet(3, 1.0, 2, 10.0).size(), 125u);
  const std::vector<double> axis = AxisControlValues(2.0, 2, 10.0);
  ASSERT_EQ(axis.size(), 5u);
  EXPECT_DOUBLE_EQ(axis.front(), -2.0);
  EXPECT_DOUBLE_EQ(axis[1], -1.0);
  EXPECT_DOUBLE_EQ(axis[2], 0.0);
  // A limit below u_max drops the outer values.
  EXPECT_EQ(AxisControlValues(2.0, 2, 1.5).size(), 3u);
  for (const Eigen::Vector3d& u : ControlSet(2, 1.0, 1, 10.0)) EXPECT_EQ(u.z(), 0.0);
}

TEST(PrimitiveTest, ControlCostIsSquaredInputTimesDuration) {
  Primitive pr;
  pr.u = Eigen::Vector3d(1.0, -2.0, 0.5);
  pr.dt = 0.5;
  EXPECT_DOUBLE_EQ(pr.ControlCost(), (1 + 4 + 0.25) * 0.5);
}

}  // namespace
}  // namespace quadloop::planner
