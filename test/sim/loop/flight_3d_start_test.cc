// 3-D planning from the start (fast, in CI): every planner variant's first re-plans from the
// hover at the start succeed. Until map.body_free, every path-based 3-D plan was refused there
// (outruns_known_free): the vehicle hovers on the face between two cell layers, the minimum-snap
// polynomial dips 1e-7 m into the layer below in its first 0.05 s, and a +-15 deg multi-beam lidar
// 0.13 m above the hull never sees that layer next to the vehicle. With map.body_free (auto: on in
// 3-D) the cells the hull occupies count as observed free.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

struct Flown {
  FlightSummary summary;
  std::vector<PlanRecord> plans;
  double start_x = 0.0, end_x = 0.0;
};

Flown Fly(const std::vector<std::string>& sets) {
  ClosedLoop loop(LoadScenario(DefaultConfigPath(), sets));
  Flown f;
  f.start_x = loop.simulator().TrueState().p_W.x();
  f.summary = loop.Run(nullptr, [&](const PlanRecord& p) { f.plans.push_back(p); });
  f.end_x = loop.simulator().TrueState().p_W.x();
  return f;
}

class Flight3dStartTest : public ::testing::TestWithParam<std::string> {};

TEST_P(Flight3dStartTest, FirstPlansFromTheStartSucceedAndFly) {
  const Flown f =
      Fly({"loop.planning_dim=3", "planner.variant=" + GetParam(), "mission.max_time=1.5"});
  ASSERT_GE(f.plans.size(), 4u);
  for (const PlanRecord& p : f.plans) {
    EXPECT_EQ(p.planner_status, planner::PlanStatus::kSuccess)
        << "t " << p.time << ": " << StatusText(p);
    EXPECT_EQ(p.verdict, PlanVerdict::kPlanner) << "t " << p.time << ": " << StatusText(p);
  }
  EXPECT_NE(f.summary.outcome, Outcome::kCrash) << f.summary.outcome_detail;
  EXPECT_GT(f.end_x - f.start_x, 0.5) << "the vehicle left the start";
}

INSTANTIATE_TEST_SUITE_P(Variant, Flight3dStartTest,
                         ::testing::Values("search", "search_collision_cost", "path_based"),
                         [](const auto& info) { return info.param; });

// The cause, shown: with the body's cells left unknown the path-based plans from the start are
// refused by their own stop check (the planner returns outruns_known_free).
TEST(Flight3dStartTest, WithoutBodyFreeThePathBasedPlansFromTheStartAreRefused) {
  const Flown f = Fly({"loop.planning_dim=3", "planner.variant=path_based", "mission.max_time=1.0",
                       "map.body_free=off"});
  ASSERT_GE(f.plans.size(), 3u);
  for (const PlanRecord& p : f.plans) {
    EXPECT_EQ(p.planner_status, planner::PlanStatus::kOutrunsKnownFree) << "t " << p.time;
  }
}

// Jerk control on the windows world (a wall with a low and a high window 7 m ahead): asked for
// the goal projected into the window (loop.target=goal), 11 m ahead behind the wall, every
// search from the start spends its budget (the obstacle-blind heuristic does not see the detour
// through a window); asked for the point 6 m along the grid path (loop.target auto = grid_path
// in 3-D, the thesis's local goal), the first plans succeed within it and the vehicle leaves.
TEST(Flight3dStartTest, JerkPlansOnTheWindowsWorldNeedTheGridPathTarget) {
  const std::vector<std::string> sets = {"loop.planning_dim=3", "world=worlds/windows.xml",
                                         "planner.control=jrk", "planner.max_expansions=100000",
                                         "mission.max_time=1.5"};
  const Flown along = Fly(sets);
  ASSERT_GE(along.plans.size(), 4u);
  for (const PlanRecord& p : along.plans) {
    EXPECT_EQ(p.planner_status, planner::PlanStatus::kSuccess)
        << "t " << p.time << ": " << StatusText(p);
    EXPECT_LT(p.target.x(), 9.0) << "t " << p.time;  // not the projected goal at x = 12
  }
  EXPECT_GT(along.end_x - along.start_x, 0.5) << "the vehicle left the start";

  std::vector<std::string> to_goal = sets;
  to_goal.back() = "mission.max_time=0.7";
  to_goal.push_back("loop.target=goal");
  const Flown direct = Fly(to_goal);
  ASSERT_GE(direct.plans.size(), 2u);
  for (const PlanRecord& p : direct.plans) {
    EXPECT_EQ(p.planner_status, planner::PlanStatus::kBudgetExhausted) << "t " << p.time;
  }
  EXPECT_LT(std::abs(direct.end_x - direct.start_x), 0.05);
}

}  // namespace
}  // namespace quadloop::sim
