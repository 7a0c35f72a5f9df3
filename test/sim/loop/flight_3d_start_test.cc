// 3-D planning from the start (fast, in CI): every planner variant's first re-plans from the
// hover at the start succeed. Until map.body_free, every path-based 3-D plan was refused there
// (outruns_known_free): the vehicle hovers on the face between two cell layers, the minimum-snap
// polynomial dips 1e-7 m into the layer below in its first 0.05 s, and a +-15 deg multi-beam lidar
// 0.13 m above the hull never sees that layer next to the vehicle. With map.body_free (auto: on in
// 3-D) the cells the hull occupies count as observed free.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace quadloop::sim
