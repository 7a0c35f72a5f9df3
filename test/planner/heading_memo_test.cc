// The heading check's memo (planner/heading_memo.h) returns PrimitiveKeepsHeading's own verdict
// for every primitive: start states that differ in any one value the verdict reads get their own
// verdicts, and a change of constraint or duration is not answered from the old entries.
#include "planner/heading_memo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "planner/primitive.h"

namespace quadloop::planner {
namespace {

HeadingConstraint Constraint(double half_angle_deg) {
  HeadingConstraint hc;
  hc.half_angle = half_angle_deg * M_PI / 180.0;
  hc.speed_threshold = 0.5;
  hc.pieces = HeadingCheckPieces(4, 0.5, 2.0, hc.speed_threshold);
  return hc;
}

Primitive Moving(double vx, double vy, double yaw, double yaw_rate, ControlOrder order) {
  Primitive pr;
  pr.dt = 0.5;
  pr.order = order;
  pr.start.v = Eigen::Vector3d(vx, vy, 0.0);
  pr.has_yaw = true;
  pr.start.yaw = yaw;
  pr.start.yaw_rate = yaw_rate;
  return pr;
}

constexpr std::array<std::uint64_t, 3> kInputs = {1, 2, 3};

// Pairs that differ in one start value only, with different verdicts: the memo answers each.
TEST(HeadingMemo, EachStartValueTheVerdictReadsHasItsOwnEntry) {
  const HeadingConstraint hc = Constraint(35.0);
  const Primitive along = Moving(1.0, 0.0, 0.0, 0.0, ControlOrder::kAcc);
  Primitive turning = along;  // the yaw rate turns the heading 0.75 rad off the velocity
  turning.start.yaw_rate = 1.5;
  Primitive off = along;  // heading 0.8 rad off the velocity
  off.start.yaw = 0.8;
  Primitive sideways = along;  // velocity 90 degrees off the heading
  sideways.start.v = Eigen::Vector3d(0.0, 1.0, 0.0);
  Primitive jerky = Moving(1.0, 0.0, 0.0, 0.0, ControlOrder::kJrk);
  jerky.start.a = Eigen::Vector3d(0.0, 4.0, 0.0);  // jrk: the start acceleration turns v away
  const Primitive jerk_along = Moving(1.0, 0.0, 0.0, 0.0, ControlOrder::kJrk);
  ASSERT_TRUE(PrimitiveKeepsHeading(along, hc));
  ASSERT_FALSE(PrimitiveKeepsHeading(turning, hc));
  ASSERT_FALSE(PrimitiveKeepsHeading(off, hc));
  ASSERT_FALSE(PrimitiveKeepsHeading(sideways, hc));
  ASSERT_TRUE(PrimitiveKeepsHeading(jerk_along, hc));
  ASSERT_FALSE(PrimitiveKeepsHeading(jerky, hc));
  HeadingMemo memo;
  for (int round = 0; round < 2; ++round) {  // the second round is answered from the memo
    EXPECT_TRUE(memo.Keeps(along, hc, 0, 4, kInputs));
    EXPECT_FALSE(memo.Keeps(turning, hc, 0, 4, kInputs));
    EXPECT_FALSE(memo.Keeps(off, hc, 0, 4, kInputs));
    EXPECT_FALSE(memo.Keeps(sideways, hc, 0, 4, kInputs));
    EXPECT_TRUE(memo.Keeps(jerk_along, hc, 0, 4, kInputs));
    EXPECT_FALSE(memo.Keeps(jerky, hc, 0, 4, kInputs));
  }
  // Under acc control the start acceleration is not read: one row for both.
  Primitive acc_with_a = along;
  acc_with_a.start.a = Eigen::Vector3d(0.0, 4.0, 0.0);
  EXPECT_TRUE(memo.Keeps(acc_with_a, hc, 0, 4, kInputs));
}

// A wider constraint or another duration is not answered from the narrower one's entries.
TEST(HeadingMemo, AnotherConstraintOrDurationIsNotAnsweredFromOldEntries) {
  const Primitive off = Moving(1.0, 0.0, 0.8, 0.0, ControlOrder::kAcc);
  HeadingMemo memo;
  EXPECT_FALSE(memo.Keeps(off, Constraint(35.0), 0, 1, kInputs));
  EXPECT_TRUE(memo.Keeps(off, Constraint(60.0), 0, 1, kInputs));
  Primitive longer = Moving(1.0, 0.0, 0.5, 1.0, ControlOrder::kAcc);  // 0.5 + 0.5 rad at 0.5 s
  longer.dt = 0.05;
  const HeadingConstraint hc = Constraint(35.0);
  ASSERT_TRUE(PrimitiveKeepsHeading(longer, hc));
  EXPECT_TRUE(memo.Keeps(longer, hc, 0, 1, kInputs));
  longer.dt = 0.5;
  ASSERT_FALSE(PrimitiveKeepsHeading(longer, hc));
  EXPECT_FALSE(memo.Keeps(longer, hc, 0, 1, kInputs));
}

// Random primitives from a few values each (so that states repeat often, in both orders of
// control): the memo's verdict is always the direct one.
TEST(HeadingMemo, RandomPrimitivesGetTheDirectVerdict) {
  const HeadingConstraint hc = Constraint(35.0);
  const double vs[] = {-1.0, 0.0, 0.5, 1.0};
  const double yaws[] = {-0.6, 0.0, 0.3, 1.2};
  const double rates[] = {-1.5, 0.0, 1.5};
  const double us[] = {-2.0, 0.0, 2.0};
  std::mt19937_64 rng(19);
  auto pick = [&](const auto& a) { return a[rng() % (sizeof(a) / sizeof(a[0]))]; };
  HeadingMemo memo;
  int keeps = 0, refused = 0;
  for (int k = 0; k < 20000; ++k) {
    const ControlOrder order = rng() % 2 ? ControlOrder::kAcc : ControlOrder::kJrk;
    Primitive pr = Moving(pick(vs), pick(vs), pick(yaws), pick(rates), order);
    pr.start.a = Eigen::Vector3d(pick(us), pick(us), 0.0);
    const int ux = static_cast<int>(rng() % 3), uy = static_cast<int>(rng() % 3);
    const int yu = static_cast<int>(rng() % 3);
    pr.u = Eigen::Vector3d(us[ux], us[uy], 0.0);
    pr.yaw_u = us[yu] * 1.5;
    const int entry = (ux * 3 + uy) * 3 + yu;
    const bool direct = PrimitiveKeepsHeading(pr, hc);
    ASSERT_EQ(memo.Keeps(pr, hc, entry, 27, kInputs), direct) << k;
    (direct ? keeps : refused)++;
  }
  EXPECT_GT(keeps, 1000);  // both verdicts occur often
  EXPECT_GT(refused, 1000);
  EXPECT_LT(memo.rows(), 2000u);  // and states repeat (4 * 4 * 4 * 3 * 3 * 3 start states)
}

}  // namespace
}  // namespace quadloop::planner
