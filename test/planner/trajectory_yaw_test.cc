// The optional yaw profile of a Trajectory: Sample() without one is as before (constant yaw,
// rate 0), with one it follows the profile and holds its end; AppendTrajectory and the braking
// helpers keep the heading.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/trajectory.h"

namespace quadloop::planner {
namespace {

PolySegment Line(const Eigen::Vector3d& p0, const Eigen::Vector3d& v, double duration) {
  PolySegment s;
  s.duration = duration;
  s.coeffs.resize(3, 2);
  s.coeffs.col(0) = p0;
  s.coeffs.col(1) = v;
  return s;
}

YawSegment Quadratic(double psi0, double r0, double w, double duration) {
  YawSegment s;
  s.duration = duration;
  s.coeffs.resize(3);
  s.coeffs << psi0, r0, 0.5 * w;
  return s;
}

TEST(TrajectoryYawTest, WithoutProfileTheConstantYawAndZeroRate) {
  Trajectory t;
  t.Append(Line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 2.0));
  t.yaw = 0.7;
  EXPECT_FALSE(t.has_yaw_profile());
  for (const double time : {-1.0, 0.0, 0.3, 2.0, 5.0, std::nan("")}) {
    const TrajectorySample s = t.Sample(time);
    EXPECT_EQ(s.yaw, 0.7);
    EXPECT_EQ(s.yaw_rate, 0.0);
  }
  // An empty trajectory too.
  Trajectory e;
  e.yaw = -0.2;
  EXPECT_EQ(e.Sample(1.0).yaw, -0.2);
  EXPECT_EQ(e.Sample(1.0).yaw_rate, 0.0);
}

TEST(TrajectoryYawTest, ProfileIsSampledAndHeldAfterItsEnd) {
  Trajectory t;
  t.Append(Line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 3.0));
  t.yaw = 5.0;                                  // not used with a profile
  t.AppendYaw(Quadratic(0.1, 0.0, 2.0, 1.0));   // psi 0.1 -> 1.1, r 0 -> 2
  t.AppendYaw(Quadratic(1.1, 2.0, -2.0, 1.0));  // psi 1.1 -> 2.1, r 2 -> 0
  ASSERT_TRUE(t.has_yaw_profile());
  EXPECT_DOUBLE_EQ(t.yaw_duration(), 2.0);
  EXPECT_NEAR(t.Sample(0.0).yaw, 0.1, 1e-12);
  EXPECT_NEAR(t.Sample(0.5).yaw, 0.1 + 0.25, 1e-12);
  EXPECT_NEAR(t.Sample(0.5).yaw_rate, 1.0, 1e-12);
  EXPECT_NEAR(t.Sample(1.5).yaw, 1.1 + 1.0 - 0.25, 1e-12);
  EXPECT_NEAR(t.Sample(1.5).yaw_rate, 1.0, 1e-12);
  EXPECT_NEAR(t.Sample(2.0).yaw, 2.1, 1e-12);
  // After the profile's end (still inside the position segments) and after the trajectory's:
  // the end heading, held.
  for (const double time : {2.5, 3.0, 10.0}) {
    EXPECT_NEAR(t.Sample(time).yaw, 2.1, 1e-12);
    EXPECT_EQ(t.Sample(time).yaw_rate, 0.0);
  }
  EXPECT_NEAR(t.Sample(-1.0).yaw, 0.1, 1e-12);
  // Positions are unaffected by the profile.
  EXPECT_NEAR(t.Sample(1.5).p.x(), 1.5, 1e-12);
  EXPECT_THROW(t.AppendYaw(Quadratic(0, 0, 0, -1.0)), std::invalid_argument);
  EXPECT_THROW(t.AppendYaw(YawSegment{1.0, Eigen::VectorXd()}), std::invalid_argument);
}

TEST(TrajectoryYawTest, AppendKeepsTheHeading) {
  // Head with a profile, tail without: the tail holds head's end heading.
  Trajectory head;
  head.Append(Line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 1.0));
  head.AppendYaw(Quadratic(0.0, 1.0, 0.0, 1.0));  // 0 -> 1
  const Trajectory tail = MakeBrakingTrajectory(head.Sample(1.0), 2.0);
  EXPECT_FALSE(tail.has_yaw_profile());
  EXPECT_NEAR(tail.yaw, 1.0, 1e-12);  // braking holds the heading it starts with
  Trajectory a = head;
  AppendTrajectory(&a, tail);
  EXPECT_NEAR(a.duration(), 1.0 + tail.duration(), 1e-12);
  EXPECT_NEAR(a.Sample(1.0 + 0.5 * tail.duration()).yaw, 1.0, 1e-12);
  EXPECT_EQ(a.Sample(1.0 + 0.5 * tail.duration()).yaw_rate, 0.0);

  // Head without a profile, tail with one: head's constant yaw up to its end, then the tail's.
  Trajectory b;
  b.Append(Line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 1.0));
  b.yaw = 0.4;
  Trajectory t2;
  t2.Append(Line(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0), 1.0));
  t2.AppendYaw(Quadratic(0.4, 0.0, 1.0, 1.0));  // 0.4 -> 0.9
  AppendTrajectory(&b, t2);
  ASSERT_TRUE(b.has_yaw_profile());
  EXPECT_NEAR(b.yaw_duration(), 2.0, 1e-12);
  EXPECT_NEAR(b.Sample(0.5).yaw, 0.4, 1e-12);
  EXPECT_EQ(b.Sample(0.5).yaw_rate, 0.0);
  EXPECT_NEAR(b.Sample(2.0).yaw, 0.9, 1e-12);
  EXPECT_NEAR(b.Sample(1.5).yaw_rate, 0.5, 1e-12);

  // Neither has a profile: unchanged behaviour, head's yaw kept.
  Trajectory c;
  c.Append(Line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), 1.0));
  c.yaw = -0.3;
  Trajectory t3 = MakeBrakingTrajectory(c.Sample(1.0), 2.0);
  t3.yaw = 2.0;
  AppendTrajectory(&c, t3);
  EXPECT_FALSE(c.has_yaw_profile());
  EXPECT_EQ(c.Sample(1.2).yaw, -0.3);

  // Settle and quintic helpers hold the start sample's yaw too.
  TrajectorySample s;
  s.yaw = 1.3;
  s.yaw_rate = 0.5;
  EXPECT_EQ(MakeSettleTrajectory(s, Eigen::Vector3d(1, 0, 0), 1.0, 1.0).Sample(0.2).yaw, 1.3);
  EXPECT_EQ(MakeQuinticToRest(s, Eigen::Vector3d(1, 0, 0), 2.0).Sample(0.2).yaw_rate, 0.0);
}

}  // namespace
}  // namespace quadloop::planner
