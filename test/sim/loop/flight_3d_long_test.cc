// 3-D flight in the loop: with loop.planning_dim 3 the loop flies the VLP-16-class spinning lidar
// (lidar.model auto), maps in 3-D and reaches the goal in still air on the corridor: the search
// under acceleration and jerk control, the collision-cost search and the path-based baseline under
// acceleration control.
#include <gtest/gtest.h>

#include <string>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"
#include "sim/sensors/lidar.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

class Flight3dTest : public ::testing::TestWithParam<std::string> {};

TEST_P(Flight3dTest, ReachesTheCorridorGoalInStillAir) {
  const std::string param = GetParam();  // variant:control
  const std::string variant = param.substr(0, param.find(':'));
  const std::string control = param.substr(param.find(':') + 1);
  const ScenarioConfig config = LoadScenario(
      DefaultConfigPath(),
      {"loop.planning_dim=3", "planner.variant=" + variant, "planner.control=" + control});
  ClosedLoop loop(config);
  const FlightSummary s = loop.Run();
  EXPECT_EQ(s.outcome, Outcome::kGoal) << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_GT(s.min_clearance_m, 0.35) << "closer than the hull radius";
  EXPECT_GT(s.replans, 3);
  EXPECT_LT(s.switch_jump_p_max_m, 1e-6);
  const Eigen::Vector3d p = loop.simulator().TrueState().p_W;
  EXPECT_LT((p - loop.simulator().mission_goal()).norm(), config.mission.goal_radius + 1e-9);
  // the sensor was the spinning lidar: 16 x 1800 beams per scan
  ASSERT_NE(loop.last_scan(), nullptr);
  EXPECT_EQ(loop.last_scan()->beams.size(), 16u * 1800u);
}

INSTANTIATE_TEST_SUITE_P(VariantControl, Flight3dTest,
                         ::testing::Values("search:acc", "search:jrk", "search_collision_cost:acc",
                                           "path_based:acc"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& ch : name) ch = ch == ':' ? '_' : ch;
                           return name;
                         });

// The windows world (worlds/windows.xml: walls with windows at different heights, a ceiling slab
// over a sill), default settings but the variant and control: the search under acceleration and
// jerk control, the collision-cost search and the path-based baseline under acceleration control
// reach the goal (session 11: the grid-path target, the stop check up to its horizon, the fence at
// the world's bounds; session 12: the known-space fallback, without which the search under
// acceleration control stops in front of the third wall: Flight3dKnownFallbackTest).
class Flight3dWindowsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(Flight3dWindowsTest, ReachesTheGoalInStillAir) {
  const std::string param = GetParam();  // variant:control
  const std::string variant = param.substr(0, param.find(':'));
  const std::string control = param.substr(param.find(':') + 1);
  const ScenarioConfig config = LoadScenario(
      DefaultConfigPath(), {"world=worlds/windows.xml", "loop.planning_dim=3",
                            "planner.variant=" + variant, "planner.control=" + control});
  ClosedLoop loop(config);
  const FlightSummary s = loop.Run();
  EXPECT_EQ(s.outcome, Outcome::kGoal) << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_GT(s.min_clearance_m, 0.35) << "closer than the hull radius";
  const Eigen::Vector3d p = loop.simulator().TrueState().p_W;
  EXPECT_LT((p - loop.simulator().mission_goal()).norm(), config.mission.goal_radius + 1e-9);
  // The search under acc control passes the third wall on plans of the known-space fallback.
  if (param == "search:acc") {
    EXPECT_GT(s.known_space_plans, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(VariantControl, Flight3dWindowsTest,
                         ::testing::Values("search:acc", "search:jrk", "search_collision_cost:acc",
                                           "path_based:acc"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& ch : name) ch = ch == ':' ? '_' : ch;
                           return name;
                         });

// Why the known-space fallback: without it the search under acc control never passes the third
// wall of windows.xml. Its plans run over the wall's top, which the +-15 deg lidar has not seen;
// their first period cannot stop in known-free space, so every re-plan rests (the loop's stop
// check) until loop.stuck_time_s ends the flight.
TEST(Flight3dKnownFallbackTest, WithoutItTheSearchUnderAccStopsBeforeTheThirdWall) {
  const ScenarioConfig config =
      LoadScenario(DefaultConfigPath(), {"world=worlds/windows.xml", "loop.planning_dim=3",
                                         "planner.control=acc", "loop.known_fallback=off"});
  ClosedLoop loop(config);
  const FlightSummary s = loop.Run();
  EXPECT_EQ(s.outcome, Outcome::kStuck) << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_EQ(s.known_space_plans, 0);
  const Eigen::Vector3d p = loop.simulator().TrueState().p_W;
  EXPECT_GT(p.x(), 26.5) << "past the second wall";
  EXPECT_LT(p.x(), 32.85) << "before the third wall's face";
}

}  // namespace
}  // namespace quadloop::sim
