// The failure paths of re-planning (ClosedLoop::Decide, issue 16): a failed plan keeps the
// current trajectory while it is safe, else brakes straight inside the known free space, else
// flies a planned stop; each flown here on a small world where it is known to happen, with the
// reference checked sample by sample (limits, continuity, at rest at the end). The stop search
// itself (planner::PlanStop) is tested in test/planner/safe_stop_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "planner/planner.h"
#include "planner/trajectory.h"
#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

struct Recorded {
  FlightSummary summary;
  std::vector<PlanRecord> plans;
  std::vector<LogRow> rows;
};

Recorded Fly(const std::vector<std::string>& sets) {
  Recorded r;
  ClosedLoop loop(LoadScenario(DefaultConfigPath(), sets));
  r.summary = loop.Run([&](const LogRow& row) { r.rows.push_back(row); },
                       [&](const PlanRecord& p) { r.plans.push_back(p); });
  return r;
}

// The reference at (the first row at or after) time t.
const LogRow& RowAt(const Recorded& r, double t) {
  for (const LogRow& row : r.rows) {
    if (row.t >= t - 1e-9) return row;
  }
  return r.rows.back();
}

// Per axis |a_ref| <= a_max and no jump of the reference between rows (continuity at every
// switch to a kept, braking or stopping trajectory).
void ExpectReferenceWithinLimitsAndContinuous(const Recorded& r, double a_max) {
  double a_worst = 0.0, dp_worst = 0.0;
  for (size_t i = 0; i < r.rows.size(); ++i) {
    a_worst = std::max(a_worst, r.rows[i].ref.a_W.head<2>().cwiseAbs().maxCoeff());
    if (i == 0) continue;
    const double dt = r.rows[i].t - r.rows[i - 1].t;
    const double v = std::max(r.rows[i].ref.v_W.norm(), r.rows[i - 1].ref.v_W.norm());
    dp_worst = std::max(dp_worst, (r.rows[i].ref.p_W - r.rows[i - 1].ref.p_W).norm() - v * dt);
  }
  EXPECT_LE(a_worst, a_max + 1e-6);
  EXPECT_LT(dp_worst, 1e-3);
}

// A closed room around the goal, seen only on the way: the trajectory to the goal runs into its
// wall, the planner finds no way in (budget exhausted), the current trajectory is no longer safe
// to keep: the straight brake, inside the known free space; at rest, every later failure keeps
// the trajectory at rest. (ClosedLoopTest.UnreachableGoal... flies the same room with the full
// expansion budget.)
TEST(ReplanFailureTest, UnsafeTrajectoryBrakesStraightToRestThenKeepsRest) {
  const auto dir = test::TempDir("replan_room");
  const std::string world = test::WriteFile(
      dir / "room.xml", test::WorldXml("<geom type=\"plane\" size=\"30 30 .1\"/>"
                                       "<geom type=\"box\" pos=\"10 2 1.5\" size=\"2.1 .1 1.5\"/>"
                                       "<geom type=\"box\" pos=\"10 -2 1.5\" size=\"2.1 .1 1.5\"/>"
                                       "<geom type=\"box\" pos=\"8 0 1.5\" size=\".1 2.1 1.5\"/>"
                                       "<geom type=\"box\" pos=\"12 0 1.5\" size=\".1 2.1 1.5\"/>",
                                       "-10 -10 -1 30 10 10"));
  const Recorded r =
      Fly({"world=\"" + world + "\"", "mission.start=[0,0,1.5]", "mission.goal=[10,0,1.5]",
           "mission.max_time=40", "loop.stuck_time_s=8", "planner.max_expansions=20000"});
  EXPECT_EQ(r.summary.outcome, Outcome::kGoalUnreachable) << r.summary.outcome_detail;
  EXPECT_GT(r.summary.min_clearance_m, 0.35);
  ASSERT_FALSE(r.plans.empty());
  // The first failure: the brake, from a moving reference, inside the known free space.
  auto first_fail = std::find_if(r.plans.begin(), r.plans.end(), [](const PlanRecord& p) {
    return p.action != PlanAction::kReplace && p.action != PlanAction::kHold;
  });
  ASSERT_NE(first_fail, r.plans.end());
  EXPECT_EQ(first_fail->action, PlanAction::kBrake);
  EXPECT_TRUE(first_fail->stop_known_free);
  const double t_brake = first_fail->time + DefaultScenario().loop.planning_budget_s;
  EXPECT_GT(RowAt(r, t_brake).ref.v_W.norm(), 0.3) << "the brake starts from rest";
  // Every later cycle fails (no way in) and keeps, the reference at rest once the brake ends.
  int keeps = 0;
  for (auto it = first_fail + 1; it != r.plans.end(); ++it) {
    EXPECT_NE(it->action, PlanAction::kReplace) << "a plan into the closed room at " << it->time;
    keeps += it->action == PlanAction::kKeep;
  }
  EXPECT_GT(keeps, 5);
  EXPECT_EQ(r.summary.brakes, 1);
  EXPECT_EQ(r.summary.unchecked_brakes, 0);
  EXPECT_EQ(r.summary.keeps, keeps);
  // Braking from the speed v at a_max per axis takes at most v / a_max: at rest 2 s later.
  const double a_max = DefaultScenario().planner.a_max;
  for (const LogRow& row : r.rows) {
    if (row.t < t_brake + 2.0) continue;
    EXPECT_LT(row.ref.v_W.norm(), 1e-6) << row.t;
    EXPECT_LT(row.ref.a_W.norm(), 1e-6) << row.t;
  }
  EXPECT_LT(r.rows.back().state.v_W.norm(), 0.05);
  ExpectReferenceWithinLimitsAndContinuous(r, a_max);
  std::filesystem::remove_all(dir);
}

// A tight expansion budget: the plan from the first moving state runs out of nodes while the
// trajectory flown is still safe: it is kept (no brake, no jump), and the flight goes on to the
// goal on later plans. (1000 nodes: with the full budget the plans of this flight expand 565,
// 1582, then at most 384 nodes; 3000 before planner.rest_bound on, whose bound is tighter.)
TEST(ReplanFailureTest, SafeTrajectoryIsKeptWhenAPlanFailsInFlight) {
  const Recorded r = Fly({"world=worlds/single_obstacle.xml", "planner.max_expansions=1000"});
  EXPECT_EQ(r.summary.outcome, Outcome::kGoal) << r.summary.outcome_detail;
  int moving_keeps = 0;
  for (const PlanRecord& p : r.plans) {
    if (p.action == PlanAction::kKeep && RowAt(r, p.time).ref.v_W.norm() > 0.3) ++moving_keeps;
    EXPECT_NE(p.action, PlanAction::kBrake) << p.time;
  }
  EXPECT_GE(moving_keeps, 1);
  EXPECT_EQ(r.summary.keeps, r.summary.plan_failures);
  EXPECT_EQ(r.summary.brakes + r.summary.stops, 0);
  ExpectReferenceWithinLimitsAndContinuous(r, DefaultScenario().planner.a_max);
}

// The corridor planned with unknown cells as obstacles (a 360 degree lidar, so that the start is
// seen) and a tight budget: at 8 s a plan outruns the known free space while the state at t_s
// cannot brake straight inside it (stop_known_free false): the loop flies a planned stop on
// known-free cells (PlanStop), not the straight brake. Then the vehicle stays short of the first
// gate, whose far side it cannot see (known to get stuck on the corridor): no crash.
// planner.rest_bound auto: the flight of the free-end bound, which meets that situation at 8 s
// (with the default rest bound the 20000-node plans succeed longer and the flight passes it).
TEST(ReplanFailureTest, StraightBrakeOutOfTheKnownFreeSpaceBecomesAPlannedStop) {
  const Recorded r =
      Fly({"planner.unknown_is_occupied=true", "lidar.fov_deg=360", "planner.max_expansions=20000",
           "mission.max_time=12", "planner.rest_bound=auto"});
  EXPECT_EQ(r.summary.outcome, Outcome::kTimeout) << r.summary.outcome_detail;
  int stops = 0;
  for (const PlanRecord& p : r.plans) {
    if (p.action != PlanAction::kStop) continue;
    ++stops;
    EXPECT_FALSE(p.stop_known_free) << p.time;
    EXPECT_GT(RowAt(r, p.time).ref.v_W.norm(), 0.1) << "a planned stop from rest at " << p.time;
  }
  EXPECT_GE(stops, 1);
  EXPECT_EQ(r.summary.stops, stops);
  EXPECT_EQ(r.summary.stops_in_unknown, 0);
  EXPECT_EQ(r.summary.unchecked_brakes, 0);
  EXPECT_GT(r.summary.min_clearance_m, 0.35);
  EXPECT_LT(r.rows.back().ref.v_W.norm(), 1e-6);
  ExpectReferenceWithinLimitsAndContinuous(r, DefaultScenario().planner.a_max);
}

// A planner that ignores the map: from the request's start, one quintic straight to the goal at
// 3 m/s, ending at rest there (on the corridor: through gate 1's lower post and the pillar at
// x = 15.2 m on the centre line, and into space the lidar has not seen).
class StraightToGoalPlanner : public planner::Planner {
 public:
  planner::PlanResult Plan(const planner::PlanRequest& rq, const planner::PlanningMap&) override {
    planner::TrajectorySample s;
    s.p = rq.start_p;
    s.v = rq.start_v;
    s.a = rq.start_a;
    planner::PlanResult r;
    r.status = planner::PlanStatus::kSuccess;
    r.trajectory = planner::MakeSettleTrajectory(s, rq.goal_p, 3.0, 3.0);
    return r;
  }
};

// The loop checks every plan itself (ClosedLoop::Decide), whatever the planner says: a plan
// whose first period cannot stop inside the known free space is refused (outruns_known_free), and
// the loop keeps, brakes or stops instead. Flown with the straight-line planner above: plans are
// refused, and the vehicle neither crashes nor enters, at speed, a cell it had not seen free.
TEST(ReplanFailureTest, TheLoopRefusesPlansThatOutrunTheKnownFreeSpace) {
  ClosedLoop loop(LoadScenario(DefaultConfigPath(), {"mission.max_time=20"}));
  loop.ReplacePlanner(std::make_unique<StraightToGoalPlanner>());
  Recorded r;
  r.summary = loop.Run([&](const LogRow& row) { r.rows.push_back(row); },
                       [&](const PlanRecord& p) { r.plans.push_back(p); });
  EXPECT_NE(r.summary.outcome, Outcome::kCrash) << r.summary.outcome_detail;
  int refused = 0;
  for (const PlanRecord& p : r.plans) refused += p.verdict == PlanVerdict::kOutrunsKnownFree;
  EXPECT_GT(refused, 0);
  EXPECT_EQ(refused, r.summary.outruns);
  EXPECT_EQ(r.summary.seen.unseen_fast_entries, 0);
  // Not vacuous: some straight plans were flown (the vehicle got under way toward gate 1).
  EXPECT_GT(r.summary.path_length_m, 2.0);
}

}  // namespace
}  // namespace quadloop::sim
