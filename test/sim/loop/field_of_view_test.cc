// The parts of sim/loop/field_of_view.h on their own: the velocity-aligned heading (its limits,
// its target, the short way round, holding at rest) and the seen-before-entered meter on hand-made
// maps.
#include "sim/loop/field_of_view.h"

#include <gtest/gtest.h>

#include <cmath>

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.002;  // s, the controller's update period at 500 Hz

double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// Turning toward a velocity 90 degrees off: the rate never exceeds its limit, changes by at most
// acc_max dt per update, and the heading settles on the velocity's direction without overshoot.
TEST(YawFollowerTest, TurnsTowardTheVelocityWithinItsLimits) {
  const double rate_max = 1.5, acc_max = 3.0;
  YawFollower f(0.0, rate_max, acc_max, 0.3, 0.0);
  const Eigen::Vector3d v(0.0, 2.0, 0.0);  // toward +y: heading pi/2
  double prev_rate = 0.0, max_rate = 0.0, max_yaw = -1.0;
  for (int i = 0; i < 4000; ++i) {
    f.Update(v, kDt);
    EXPECT_LE(std::abs(f.yaw_rate()), rate_max + 1e-12) << i;
    EXPECT_LE(std::abs(f.yaw_rate() - prev_rate), acc_max * kDt + 1e-12) << i;
    prev_rate = f.yaw_rate();
    max_rate = std::max(max_rate, f.yaw_rate());
    max_yaw = std::max(max_yaw, f.yaw());
  }
  EXPECT_NEAR(f.yaw(), 0.5 * kPi, 1e-6);
  EXPECT_NEAR(f.yaw_rate(), 0.0, 1e-6);
  EXPECT_LE(max_yaw, 0.5 * kPi + 1e-3);  // no overshoot beyond a milliradian
  EXPECT_GT(max_rate, 0.9 * rate_max);   // and it did turn at (nearly) its full rate
}

// The sensor's offset: the field of view's centre (heading + offset) is what looks along the
// velocity.
TEST(YawFollowerTest, PointsTheSensorOffsetAlongTheVelocity) {
  const double offset = 0.5 * kPi;  // the sensor looks to the body's left
  YawFollower f(0.0, 2.0, 5.0, 0.3, offset);
  for (int i = 0; i < 3000; ++i) f.Update(Eigen::Vector3d(1.0, 0.0, 0.0), kDt);
  EXPECT_NEAR(Wrap(f.yaw() + offset), 0.0, 1e-6);
}

// From heading 170 degrees to a velocity at -170 degrees: 20 degrees the short way (through
// 180), not 340 degrees back; the heading stays wrapped to [-pi, pi].
TEST(YawFollowerTest, TurnsTheShortWayAcrossPi) {
  const double from = 170.0 * kPi / 180.0, to = -170.0 * kPi / 180.0;
  YawFollower f(from, 1.5, 3.0, 0.3, 0.0);
  const Eigen::Vector3d v(std::cos(to), std::sin(to), 0.0);
  f.Update(v, kDt);
  EXPECT_GT(f.yaw_rate(), 0.0);  // counter-clockwise, through 180
  double turned = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double before = f.yaw();
    f.Update(v, kDt);
    EXPECT_LE(std::abs(f.yaw()), kPi + 1e-12);
    turned += std::abs(Wrap(f.yaw() - before));
  }
  EXPECT_NEAR(Wrap(f.yaw() - to), 0.0, 1e-6);
  EXPECT_LT(turned, 21.0 * kPi / 180.0);
}

// Below the hold speed the velocity has no direction worth following: the heading stays (after
// any rate left brakes to zero), whichever way the slow velocity points.
TEST(YawFollowerTest, HoldsTheHeadingWhenSlow) {
  YawFollower f(0.3, 1.5, 3.0, 0.5, 0.0);
  for (int i = 0; i < 500; ++i) f.Update(Eigen::Vector3d(-0.4, 0.2, 3.0), kDt);  // |v_xy| < 0.5
  EXPECT_DOUBLE_EQ(f.yaw(), 0.3);
  EXPECT_DOUBLE_EQ(f.yaw_rate(), 0.0);
  // Just above it, it turns.
  f.Update(Eigen::Vector3d(-0.6, 0.0, 0.0), kDt);
  EXPECT_NE(f.yaw_rate(), 0.0);
}

// A 2-D map of 10 x 10 cells of 0.5 m from (0, 0): row y in [0, 0.5) known free for x < 2.5 m,
// unknown beyond. A path along it is seen up to x = 2.5, unseen after; the fast share counts
// only the steps above the threshold.
TEST(SeenPathMeterTest, CountsThePathThroughCellsKnownFreeAtEntry) {
  planner::OccupancyGrid map(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 10, 1), 0.5,
                             planner::kUnknown);
  for (int x = 0; x < 5; ++x) map.Set(Eigen::Vector3i(x, 0, 0), planner::kFree);
  SeenPathMeter meter(1.0);
  Eigen::Vector3d p(0.1, 0.25, 1.5);
  meter.Start(p, map);
  // 4 m along +x in 1 mm steps: slow (0.5 m/s) up to x = 2, fast (2 m/s) after.
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d next = p + Eigen::Vector3d(0.001, 0.0, 0.0);
    meter.Step(p, next, next.x() < 2.0 ? 0.5 : 2.0, map);
    p = next;
  }
  const SeenPath& s = meter.result();
  EXPECT_NEAR(s.path_m, 4.0, 1e-9);
  EXPECT_NEAR(s.seen_m, 2.4, 2e-3);       // from 0.1 to the edge of cell 4 at 2.5
  EXPECT_NEAR(s.fast_path_m, 2.1, 2e-3);  // from 2.0 (the first fast step ends at 2.001)
  EXPECT_NEAR(s.fast_seen_m, 0.5, 2e-3);  // 2.0 to 2.5
  EXPECT_EQ(s.entries, 8);                // cells 1..8 (x = 0.5 ... 4.0)
  EXPECT_EQ(s.unseen_entries, 4);         // cells 5..8
  EXPECT_EQ(s.unseen_fast_entries, 4);
  EXPECT_NEAR(s.fraction(), 0.6, 1e-3);
  EXPECT_NEAR(s.fast_fraction(), 0.5 / 2.1, 1e-3);
}

// What the map learns while the vehicle is inside a cell does not make the cell seen: only the
// state at entry counts. And an occupied cell is not a free one.
TEST(SeenPathMeterTest, OnlyTheMapAtEntryCounts) {
  planner::OccupancyGrid map(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 10, 1), 0.5,
                             planner::kUnknown);
  map.Set(Eigen::Vector3i(0, 0, 0), planner::kFree);
  SeenPathMeter meter(1.0);
  meter.Start(Eigen::Vector3d(0.25, 0.25, 0.0), map);
  meter.Step(Eigen::Vector3d(0.25, 0.25, 0.0), Eigen::Vector3d(0.6, 0.25, 0.0), 2.0, map);
  map.Set(Eigen::Vector3i(1, 0, 0), planner::kFree);  // seen only after the entry
  meter.Step(Eigen::Vector3d(0.6, 0.25, 0.0), Eigen::Vector3d(0.9, 0.25, 0.0), 2.0, map);
  map.Set(Eigen::Vector3i(2, 0, 0), planner::kOccupied);
  meter.Step(Eigen::Vector3d(0.9, 0.25, 0.0), Eigen::Vector3d(1.1, 0.25, 0.0), 2.0, map);
  const SeenPath& s = meter.result();
  EXPECT_EQ(s.entries, 2);
  EXPECT_EQ(s.unseen_entries, 2);
  EXPECT_DOUBLE_EQ(s.seen_m, 0.0);
  EXPECT_NEAR(s.path_m, 0.85, 1e-12);
  EXPECT_NEAR(s.fraction(), 0.0, 1e-12);
}

// The sliding window moves the grid's origin by whole cells: a path that stays in one world cell
// makes no entry when the window slides under it.
TEST(SeenPathMeterTest, AWindowShiftIsNoEntry) {
  planner::OccupancyGrid before(2, Eigen::Vector3d::Zero(), Eigen::Vector3i(10, 10, 1), 0.5,
                                planner::kUnknown);
  planner::OccupancyGrid after(2, Eigen::Vector3d(1.0, -0.5, 0.0), Eigen::Vector3i(10, 10, 1), 0.5,
                               planner::kUnknown);
  SeenPathMeter meter(1.0);
  const Eigen::Vector3d p(2.2, 1.2, 0.0), q(2.3, 1.3, 0.0);  // one cell of both windows
  meter.Start(p, before);
  meter.Step(p, q, 2.0, after);
  EXPECT_EQ(meter.result().entries, 0);
  EXPECT_DOUBLE_EQ(meter.result().fraction(), 1.0);
}

}  // namespace
}  // namespace quadloop::sim
