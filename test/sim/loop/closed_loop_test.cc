// The closed loop: corridor and single-obstacle flights by each planner variant in still air,
// continuity of re-planning from a moving state, an unreachable goal.
#include "sim/loop/closed_loop.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/scenario/config.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

struct Flight {
  std::string world;
  std::string variant;
};

class StillAirFlightTest : public ::testing::TestWithParam<Flight> {};

TEST_P(StillAirFlightTest, ReachesTheGoalWithoutCrashing) {
  const Flight& f = GetParam();
  const ScenarioConfig config =
      LoadScenario(DefaultConfigPath(), {"world=" + f.world, "planner.variant=" + f.variant});
  ClosedLoop loop(config);
  const FlightSummary s = loop.Run();
  EXPECT_EQ(s.outcome, Outcome::kGoal) << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_GT(s.min_clearance_m, 0.35) << "closer than the hull radius";
  EXPECT_GT(s.replans, 3);
  EXPECT_LT(s.switch_jump_p_max_m, 1e-6);
  // The goal is reached at low speed, within the mission's radius.
  const Eigen::Vector3d p = loop.simulator().TrueState().p_W;
  EXPECT_LT((p - loop.simulator().mission_goal()).norm(), config.mission.goal_radius + 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Worlds, StillAirFlightTest,
                         ::testing::Values(Flight{"worlds/corridor.xml", "search"},
                                           Flight{"worlds/corridor.xml", "search_collision_cost"},
                                           Flight{"worlds/corridor.xml", "path_based"},
                                           Flight{"worlds/single_obstacle.xml", "search"},
                                           Flight{"worlds/single_obstacle.xml",
                                                  "search_collision_cost"},
                                           Flight{"worlds/single_obstacle.xml", "path_based"}),
                         [](const auto& info) {
                           std::string w = info.param.world.find("corridor") != std::string::npos
                                               ? "corridor"
                                               : "single_obstacle";
                           return w + "_" + info.param.variant;
                         });

TEST(ClosedLoopTest, ReplanningFromAMovingStateSwitchesWithoutAJump) {
  for (const char* variant : {"search", "path_based"}) {
    const ScenarioConfig config =
        LoadScenario(DefaultConfigPath(),
                     {"world=worlds/single_obstacle.xml", "mission.start_velocity=[1.5,0,0]",
                      std::string("planner.variant=") + variant});
    ClosedLoop loop(config);
    const FlightSummary s = loop.Run();
    EXPECT_GT(s.switches, 5) << variant;
    EXPECT_LT(s.switch_jump_p_max_m, 1e-6) << variant;
    EXPECT_LT(s.switch_jump_v_max_mps, 1e-6) << variant;
    EXPECT_EQ(s.outcome, Outcome::kGoal) << variant << ": " << ToString(s.outcome);
  }
}

TEST(ClosedLoopTest, UnreachableGoalEndsAsGoalUnreachableNotACrash) {
  // The goal sits inside a closed room: no plan reaches it.
  const auto dir = test::TempDir("unreachable");
  const std::string world = test::WriteFile(
      dir / "room.xml", test::WorldXml("<geom type=\"plane\" size=\"30 30 .1\"/>"
                                       "<geom type=\"box\" pos=\"10 2 1.5\" size=\"2.1 .1 1.5\"/>"
                                       "<geom type=\"box\" pos=\"10 -2 1.5\" size=\"2.1 .1 1.5\"/>"
                                       "<geom type=\"box\" pos=\"8 0 1.5\" size=\".1 2.1 1.5\"/>"
                                       "<geom type=\"box\" pos=\"12 0 1.5\" size=\".1 2.1 1.5\"/>",
                                       "-10 -10 -1 30 10 10"));
  const ScenarioConfig config =
      LoadScenario(DefaultConfigPath(),
                   {"world=\"" + world + "\"", "mission.start=[0,0,1.5]", "mission.goal=[10,0,1.5]",
                    "mission.max_time=40", "loop.stuck_time_s=8"});
  ClosedLoop loop(config);
  const FlightSummary s = loop.Run();
  EXPECT_EQ(s.outcome, Outcome::kGoalUnreachable)
      << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_GT(s.plan_failures, 0);
  EXPECT_GT(s.min_clearance_m, 0.35);
}

TEST(ClosedLoopTest, SameSeedSameFlightUnderTurbulence) {
  const std::vector<std::string> sets = {"world=worlds/single_obstacle.xml", "wind.model=dryden",
                                         "wind.preset=mil_light_15kt", "wind.mean_profile=false",
                                         "seed=7"};
  const FlightSummary a = ClosedLoop(LoadScenario(DefaultConfigPath(), sets)).Run();
  const FlightSummary b = ClosedLoop(LoadScenario(DefaultConfigPath(), sets)).Run();
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  EXPECT_EQ(a.path_length_m, b.path_length_m);
  EXPECT_EQ(a.tracking_error_max_m, b.tracking_error_max_m);
  EXPECT_EQ(a.replans, b.replans);
}

}  // namespace
}  // namespace quadloop::sim
