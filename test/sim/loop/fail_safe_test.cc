// The loop fails safe (issue 13): plans end at rest at the goal, speed is bounded by the space the
// lidar has seen free, a stop close to an obstacle is not a dead end, and the windy flight of the
// issue's example seed does not crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

const char* const kVariants[] = {"search", "search_collision_cost", "path_based"};

// A floor and an end wall whose face is 1 m beyond the goal (x = 10): a vehicle that reaches the
// goal box at speed, as the any-velocity goal test allowed, flies on into it.
std::string WallBehindGoalWorld() {
  const auto dir = test::TempDir("wall_behind_goal");
  return test::WriteFile(dir / "wall.xml",
                         test::WorldXml("<geom type=\"plane\" size=\"30 30 .1\"/>"
                                        "<geom type=\"box\" pos=\"11.1 0 1.5\" size=\".1 4 1.5\"/>",
                                        "-10 -10 -1 30 10 10"));
}

TEST(FailSafeTest, StillAirFlightToAGoalOneMetreBeforeAWallArrivesAtRest) {
  const std::string world = WallBehindGoalWorld();
  for (const char* variant : kVariants) {
    const ScenarioConfig config =
        LoadScenario(DefaultConfigPath(),
                     {"world=\"" + world + "\"", "mission.start=[0,0,1.5]",
                      "mission.goal=[10,0,1.5]", std::string("planner.variant=") + variant});
    ClosedLoop loop(config);
    double max_speed = 0.0;
    const FlightSummary s =
        loop.Run([&](const LogRow& r) { max_speed = std::max(max_speed, r.state.v_W.norm()); });
    EXPECT_EQ(s.outcome, Outcome::kGoal)
        << variant << ": " << ToString(s.outcome) << ": " << s.outcome_detail;
    EXPECT_GT(s.min_clearance_m, 0.35) << variant;
    EXPECT_LT(loop.simulator().TrueState().v_W.norm(), config.mission.goal_speed) << variant;
    // It did fly: the stop at the goal is not bought by crawling the whole way.
    EXPECT_GT(max_speed, 1.5) << variant;
  }
}

// The braking distance of planner::MakeBrakingTrajectory from speed v along an axis with per-axis
// deceleration a: duration 2 v / a, distance v T / 2 = v^2 / a.
double BrakingDistance(double v, double a) { return v * v / a; }

TEST(FailSafeTest, SpeedIsBoundedByTheKnownFreeRangeOfAShortSightedLidar) {
  // An empty hall and a lidar that sees 2 m: the known free space never reaches farther ahead,
  // so the plans may not command a speed from which a brake (after one planning budget of
  // latency) would leave it. Without the bound the vehicle flies at planner.v_max = 3 m/s.
  const auto dir = test::TempDir("short_sight");
  const std::string world = test::WriteFile(
      dir / "hall.xml",
      test::WorldXml("<geom type=\"plane\" size=\"40 40 .1\"/>", "-10 -10 -1 40 10 10"));
  const double range = 2.0;
  const ScenarioConfig config = LoadScenario(
      DefaultConfigPath(), {"world=\"" + world + "\"", "mission.start=[0,0,1.5]",
                            "mission.goal=[25,0,1.5]", "lidar.range_max=" + std::to_string(range)});
  ClosedLoop loop(config);
  double max_ref_speed = 0.0;
  const FlightSummary s =
      loop.Run([&](const LogRow& r) { max_ref_speed = std::max(max_ref_speed, r.ref.v_W.norm()); });
  EXPECT_EQ(s.outcome, Outcome::kGoal) << ToString(s.outcome) << ": " << s.outcome_detail;
  // Largest v with v * latency + v^2 / a <= range (+ one cell of rounding), solved here.
  const double a = config.planner.a_max;
  const double latency = config.loop.planning_budget_s;
  const double d = range + config.map.resolution;
  const double v_bound = 0.5 * a * (-latency + std::sqrt(latency * latency + 4.0 * d / a));
  EXPECT_NEAR(v_bound * latency + BrakingDistance(v_bound, a), d, 1e-9);
  EXPECT_LT(max_ref_speed, v_bound + 1e-6);
  EXPECT_GT(max_ref_speed, 0.5 * v_bound) << "flew, not crawled";
  EXPECT_EQ(s.unchecked_brakes, 0);
  EXPECT_LT(s.known_free_ahead_mean_m, range + 1.0);
}

TEST(FailSafeTest, AStopInsideTheInflationButClearOfTheHullIsNotADeadEnd) {
  // The vehicle starts at rest 0.47 m from a pillar's surface: inside the planner's 0.4 m
  // inflation plus a cell, clear of the 0.35 m hull. Every plan from there fails invalid_start
  // unless the loop plans its way out.
  const auto dir = test::TempDir("dead_end");
  const std::string world =
      test::WriteFile(dir / "pillar.xml",
                      test::WorldXml("<geom type=\"plane\" size=\"30 30 .1\"/>"
                                     "<geom type=\"cylinder\" pos=\"2 0.57 1.5\" size=\".1 1.5\"/>",
                                     "-10 -10 -1 30 10 10"));
  for (const char* variant : kVariants) {
    const ScenarioConfig config = LoadScenario(
        DefaultConfigPath(), {"world=\"" + world + "\"", "mission.start=[2,0,1.5]",
                              "mission.goal=[8,0,1.5]", std::string("planner.variant=") + variant});
    ClosedLoop loop(config);
    const FlightSummary s = loop.Run();
    EXPECT_EQ(s.outcome, Outcome::kGoal)
        << variant << ": " << ToString(s.outcome) << ": " << s.outcome_detail;
    EXPECT_GE(s.escapes, 1) << variant;
    EXPECT_GT(s.min_clearance_m, 0.35) << variant;
  }
}

TEST(FailSafeTest, TheIssuesWindyExampleSeedDoesNotCrash) {
  // quadloop run --seed 13757245211066428519 --set planner.variant=search --set
  // wind.model=dryden --set wind.preset=mil_moderate_30kt --set "wind.mean=[0,2,0]": crashed
  // at 6.12 s after a failed plan and an unchecked brake.
  const ScenarioConfig config =
      LoadScenario(DefaultConfigPath(),
                   {"seed=13757245211066428519", "planner.variant=search", "wind.model=dryden",
                    "wind.preset=mil_moderate_30kt", "wind.mean=[0,2,0]"});
  ClosedLoop loop(config);
  const FlightSummary s = loop.Run();
  EXPECT_NE(s.outcome, Outcome::kCrash) << s.outcome_detail;
  EXPECT_EQ(s.unchecked_brakes, 0);
}

TEST(FailSafeTest, AGoalInsideAnObstacleEndsGoalUnreachable) {
  const auto dir = test::TempDir("goal_unreachable");
  const std::string world = test::WriteFile(
      dir / "block.xml", test::WorldXml("<geom type=\"plane\" size=\"30 30 .1\"/>"
                                        "<geom type=\"box\" pos=\"6 0 1.5\" size=\".5 .5 1.5\"/>",
                                        "-10 -10 -1 30 10 10"));
  const ScenarioConfig config =
      LoadScenario(DefaultConfigPath(),
                   {"world=\"" + world + "\"", "mission.start=[0,0,1.5]", "mission.goal=[6,0,1.5]",
                    "mission.max_time=60", "loop.stuck_time_s=6"});
  ClosedLoop loop(config);
  const FlightSummary s = loop.Run();
  EXPECT_EQ(s.outcome, Outcome::kGoalUnreachable)
      << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_GT(s.min_clearance_m, 0.35);
}

}  // namespace
}  // namespace quadloop::sim
