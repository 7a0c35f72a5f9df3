// The smoothness meters (sim/loop/smoothness.h) on analytic trajectories sampled at the
// controller rate (500 Hz): a circle at constant speed (curvature 1/R, acceleration v^2/R,
// jerk integral w^6 R^2 T), cubics (constant jerk: the second difference is exact), the speed
// floor of the curvature, and an acceleration step (a jump da counts |da|^2 / T, T = 20 ms).
#include "sim/loop/smoothness.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>

namespace quadloop::sim {
namespace {

constexpr double kControlDt = 0.002;  // s, 500 Hz

// Feeds v(t), a(t) for t in [0, duration] at the controller rate to a reference meter and v(t)
// to a flown meter.
struct Meters {
  SmoothnessMeter ref, flown;
};
Meters Feed(double duration, const std::function<Eigen::Vector3d(double)>& v,
            const std::function<Eigen::Vector3d(double)>& a) {
  Meters m;
  const int n = static_cast<int>(std::lround(duration / kControlDt));
  for (int i = 0; i <= n; ++i) {
    const double t = i * kControlDt;
    m.ref.AddReference(t, v(t), a(t));
    m.flown.AddFlown(t, v(t));
  }
  return m;
}

TEST(Smoothness, CircleAtConstantSpeed) {
  const double R = 2.0, w = 1.5, duration = 8.0;  // speed 3 m/s
  const Meters m = Feed(
      duration,
      [&](double t) {
        return Eigen::Vector3d(-w * R * std::sin(w * t), w * R * std::cos(w * t), 0);
      },
      [&](double t) {
        return Eigen::Vector3d(-w * w * R * std::cos(w * t), -w * w * R * std::sin(w * t), 0);
      });
  const Smoothness ref = m.ref.Result(), flown = m.flown.Result();
  // The reference's own acceleration: exact.
  EXPECT_NEAR(ref.curvature_max, 1.0 / R, 1e-12);
  EXPECT_NEAR(ref.accel_max, w * w * R, 1e-12);
  // |j| = w^3 R all along; the second difference of samples 20 ms apart loses (w T)^2 / 12.
  const double jerk_sq = std::pow(w, 6) * R * R * duration;
  EXPECT_NEAR(ref.jerk_sq_integral, jerk_sq, 1e-3 * jerk_sq);
  EXPECT_NEAR(flown.jerk_sq_integral, ref.jerk_sq_integral, 1e-12 * jerk_sq);
  // The flown acceleration is the central difference of the velocity: (w T)^2 / 6 low.
  EXPECT_NEAR(flown.accel_max, w * w * R, 1e-3 * w * w * R);
  EXPECT_NEAR(flown.curvature_max, 1.0 / R, 1e-3 / R);
  // Continuous acceleration: steps of w^3 R dt between updates only.
  EXPECT_NEAR(ref.accel_step_max, std::pow(w, 3) * R * kControlDt, 1e-6);
  EXPECT_EQ(flown.accel_step_max, 0.0);
}

TEST(Smoothness, CubicHasItsExactJerkIntegral) {
  // p(t) = (t^3, -2 t^3 + t^2, 0.5 t^3): jerk (6, -12, 3), |j|^2 = 189, over 3 s: 567.
  const double duration = 3.0;
  const Meters m = Feed(
      duration,
      [](double t) { return Eigen::Vector3d(3 * t * t, -6 * t * t + 2 * t, 1.5 * t * t); },
      [](double t) { return Eigen::Vector3d(6 * t, -12 * t + 2, 3 * t); });
  EXPECT_NEAR(m.ref.Result().jerk_sq_integral, 189.0 * duration, 1e-7);
  EXPECT_NEAR(m.flown.Result().jerk_sq_integral, 189.0 * duration, 1e-7);
  // The largest acceleration is at the end: |(18, -34, 9)|.
  const double a_end = std::sqrt(18.0 * 18 + 34.0 * 34 + 9.0 * 9);
  EXPECT_NEAR(m.ref.Result().accel_max, a_end, 1e-9);
  // The flown one is the central difference at the last sample but one (exact for quadratic v).
  const double t1 = duration - kSmoothnessSampleS;
  EXPECT_NEAR(m.flown.Result().accel_max, Eigen::Vector3d(6 * t1, -12 * t1 + 2, 3 * t1).norm(),
              1e-7);
}

TEST(Smoothness, StraightCubicHasNoCurvature) {
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, -0.5).normalized();
  const Meters m = Feed(
      4.0, [&](double t) -> Eigen::Vector3d { return 3 * t * t * dir; },
      [&](double t) -> Eigen::Vector3d { return 6 * t * dir; });
  EXPECT_NEAR(m.ref.Result().curvature_max, 0.0, 1e-12);
  EXPECT_NEAR(m.flown.Result().curvature_max, 0.0, 1e-9);
  EXPECT_NEAR(m.ref.Result().jerk_sq_integral, 36.0 * 4.0, 1e-7);
}

TEST(Smoothness, CurvatureOnlyAboveTheSpeedFloor) {
  // A circle of radius 1 cm at 0.4 m/s (curvature 100 /m, below the 0.5 m/s floor) is not
  // counted; the same circle at 0.6 m/s is.
  const double R = 0.01;
  for (const double speed : {0.4, 0.6}) {
    SCOPED_TRACE(speed);
    const double w = speed / R;
    const Meters m = Feed(
        1.0,
        [&](double t) {
          return Eigen::Vector3d(-w * R * std::sin(w * t), w * R * std::cos(w * t), 0);
        },
        [&](double t) {
          return Eigen::Vector3d(-w * w * R * std::cos(w * t), -w * w * R * std::sin(w * t), 0);
        });
    if (speed < kCurvatureSpeedFloorMps) {
      EXPECT_EQ(m.ref.Result().curvature_max, 0.0);
      EXPECT_EQ(m.flown.Result().curvature_max, 0.0);
    } else {
      EXPECT_NEAR(m.ref.Result().curvature_max, 1.0 / R, 1e-9);
      // 60 rad/s is beyond what 20 ms samples resolve (w T = 1.2): the flown estimate is low,
      // yet above the floor it counts.
      EXPECT_GT(m.flown.Result().curvature_max, 0.0);
    }
  }
}

TEST(Smoothness, AccelerationStepCountsAsItsSquareOverThePeriod) {
  // a = +1 before t = 1 s, -1 after (acc-control primitives): v = t, then 2 - t. The jump of 2
  // m/s^2 is an impulse of jerk; the second difference at T gives |da|^2 / T = 4 / 0.02 = 200.
  const Meters m = Feed(
      2.0, [](double t) { return Eigen::Vector3d(t < 1.0 ? t : 2.0 - t, 0, 0); },
      [](double t) { return Eigen::Vector3d(t < 1.0 ? 1.0 : -1.0, 0, 0); });
  EXPECT_NEAR(m.ref.Result().jerk_sq_integral, 4.0 / kSmoothnessSampleS, 1e-6);
  EXPECT_NEAR(m.ref.Result().accel_step_max, 2.0, 1e-12);
  EXPECT_NEAR(m.ref.Result().accel_max, 1.0, 1e-12);
  EXPECT_NEAR(m.flown.Result().accel_max, 1.0, 1e-9);
}

TEST(Smoothness, TooFewSamplesGiveZeroJerk) {
  SmoothnessMeter meter;
  meter.AddFlown(0.0, Eigen::Vector3d(1, 0, 0));
  meter.AddFlown(0.02, Eigen::Vector3d(2, 0, 0));
  EXPECT_EQ(meter.Result().jerk_sq_integral, 0.0);
  meter.AddFlown(0.04, Eigen::Vector3d(4, 0, 0));  // second difference 1 / 0.0004 = 2500
  EXPECT_NEAR(meter.Result().jerk_sq_integral, 2500.0 * 2500.0 * 0.04, 1e-3);
}

}  // namespace
}  // namespace quadloop::sim
