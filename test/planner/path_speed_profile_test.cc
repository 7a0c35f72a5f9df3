// The path-based baseline's time allocation along the whole path (PathSpeedProfile): corner
// limits from the turn angles, a_max-feasible passes, v_max on a straight line, rest at the end.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "planner/polynomial_smoothing.h"

namespace quadloop::planner {
namespace {

constexpr double kVMax = 3.0, kAMax = 2.0;

// Property checks every profile must satisfy.
void ExpectConsistent(const std::vector<Eigen::Vector3d>& w, const PathProfile& pr,
                      double start_speed) {
  ASSERT_EQ(pr.speed.size(), w.size());
  ASSERT_EQ(pr.corner_limit.size(), w.size());
  ASSERT_EQ(pr.segment_times.size(), w.size() - 1);
  EXPECT_EQ(pr.speed.front(), start_speed);
  EXPECT_EQ(pr.speed.back(), 0.0);  // ends at rest
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_LE(pr.speed[i], pr.corner_limit[i] + 1e-12) << i;
    EXPECT_LE(pr.speed[i], std::max(kVMax, start_speed) + 1e-12) << i;
  }
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double len = (w[i + 1] - w[i]).norm();
    // Joinable within a_max (after the start, which may be too fast to brake in time).
    if (i > 0) {
      EXPECT_LE(std::abs(pr.speed[i + 1] * pr.speed[i + 1] - pr.speed[i] * pr.speed[i]),
                2.0 * kAMax * len + 1e-9)
          << i;
    }
    // No faster on average than v_max (or than a start faster than v_max, on the first).
    const double fastest = i == 0 ? std::max(kVMax, start_speed) : kVMax;
    EXPECT_GE(pr.segment_times[i], len / fastest - 1e-12) << i;
  }
}

TEST(PathSpeedProfileTest, StraightPathReachesVmaxAndEndsAtRest) {
  // 20 m in 10 collinear pieces: no corner slows it, and it cruises at v_max in the middle.
  std::vector<Eigen::Vector3d> w;
  for (int i = 0; i <= 10; ++i) w.emplace_back(2.0 * i, 0.0, 1.0);
  const PathProfile pr = PathSpeedProfile(w, 0.0, kVMax, kAMax);
  ExpectConsistent(w, pr, 0.0);
  for (std::size_t i = 1; i + 1 < w.size(); ++i) EXPECT_EQ(pr.corner_limit[i], kVMax);
  EXPECT_DOUBLE_EQ(pr.speed[5], kVMax);
  // The whole path takes what one rest-to-rest trapezoid over 20 m takes, far less than ten.
  double total = 0.0;
  for (double t : pr.segment_times) total += t;
  EXPECT_NEAR(total, TrapezoidalTime(20.0, kVMax, kAMax), 1e-9);
  EXPECT_LT(total, 0.6 * 10 * TrapezoidalTime(2.0, kVMax, kAMax));
  // One segment: the rest-to-rest trapezoid itself.
  const PathProfile one = PathSpeedProfile({w[0], w[1]}, 0.0, kVMax, kAMax);
  EXPECT_NEAR(one.segment_times[0], TrapezoidalTime(2.0, kVMax, kAMax), 1e-12);
}

TEST(PathSpeedProfileTest, CornerLimitsFollowTheTurnAngle) {
  // A right angle with 4 m legs: the arc tangent 2 m from the corner has R = 2 / tan(45 deg) =
  // 2 m, so v <= sqrt(a_max R) = 2 m/s.
  const std::vector<Eigen::Vector3d> right = {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}};
  const PathProfile pr = PathSpeedProfile(right, 0.0, kVMax, kAMax);
  ExpectConsistent(right, pr, 0.0);
  EXPECT_NEAR(pr.corner_limit[1], 2.0, 1e-12);
  EXPECT_NEAR(pr.speed[1], 2.0, 1e-12);
  // Sharper turns are slower; a reversal stops.
  double last = kVMax;
  for (double deg : {10.0, 45.0, 90.0, 135.0, 170.0, 180.0}) {
    const double a = deg * M_PI / 180.0;
    const std::vector<Eigen::Vector3d> w = {
        {0, 0, 0}, {10, 0, 0}, {10 + 10 * std::cos(a), 10 * std::sin(a), 0}};
    const PathProfile p = PathSpeedProfile(w, 0.0, kVMax, kAMax);
    ExpectConsistent(w, p, 0.0);
    EXPECT_LE(p.corner_limit[1], last + 1e-12) << deg;
    last = p.corner_limit[1];
  }
  EXPECT_NEAR(last, 0.0, 1e-6);
}

TEST(PathSpeedProfileTest, RandomPathsAndMovingStarts) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> coord(-5.0, 5.0), speed(0.0, 4.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector3d> w;
    const int n = 2 + trial % 8;
    for (int i = 0; i < n; ++i) w.emplace_back(coord(rng), coord(rng), trial % 2 ? coord(rng) : 0);
    const double v0 = speed(rng);
    const PathProfile pr = PathSpeedProfile(w, v0, kVMax, kAMax, 0.05);
    ExpectConsistent(w, pr, v0);
    for (double t : pr.segment_times) EXPECT_GE(t, 0.05);
  }
  EXPECT_THROW(PathSpeedProfile({{0, 0, 0}}, 0.0, kVMax, kAMax), std::invalid_argument);
  EXPECT_THROW(PathSpeedProfile({{0, 0, 0}, {1, 0, 0}}, 0.0, 0.0, kAMax), std::invalid_argument);
}

}  // namespace
}  // namespace quadloop::planner
