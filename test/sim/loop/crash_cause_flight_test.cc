// Real crashes get the cause their definitions give (sim/loop/crash_cause.h). The obstacles of each
// flight are glass to the lidar (rgba alpha 0: mj_ray, and so the lidar, do not see them; they
// still collide), so the planner sees an empty hall and plans straight along the x axis from
// (0, 0) to (10, 0) whatever the world holds: where the reference goes is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/loop/crash_cause.h"
#include "sim/loop/flight_io.h"
#include "sim/scenario/config.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

constexpr double kHull = 0.35;  // m, models/pelican.xml (Simulator::hull_radius_m)

// A flight from (0, 0, 1.5) to (10, 0, 1.5) through `geoms` (besides the ground), made glass to
// the lidar, with `sets` on top.
ScenarioConfig BlindFlight(const std::string& name, std::string geoms,
                           std::vector<std::string> sets = {}) {
  for (std::size_t at = geoms.find("<geom "); at != std::string::npos;
       at = geoms.find("<geom ", at + 1)) {
    geoms.insert(at + 6, "rgba=\"0 0 0 0\" ");
  }
  const auto dir = test::TempDir(name);
  const std::string world = test::WriteFile(
      dir / "world.xml", test::WorldXml("<geom type=\"plane\" size=\"30 30 .1\"/>" + geoms));
  sets.insert(sets.end(), {"world=\"" + world + "\"", "mission.start=[0,0,1.5]",
                           "mission.goal=[10,0,1.5]", "mission.max_time=20"});
  return LoadScenario(DefaultConfigPath(), sets);
}

// A wall across the route at x = 5, still air: the reference flies through it and the vehicle
// follows it in.
TEST(CrashCauseFlightTest, ReferenceThroughAWallIsReferenceUnsafe) {
  const ScenarioConfig config = BlindFlight(
      "cause_wall", "<geom name=\"wall\" type=\"box\" pos=\"5 0 1.5\" size=\".05 3 3\"/>");
  ClosedLoop loop(config);
  EXPECT_DOUBLE_EQ(loop.simulator().hull_radius_m(), kHull);
  const FlightSummary s = loop.Run();
  ASSERT_EQ(s.outcome, Outcome::kCrash) << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_NE(s.outcome_detail.find("wall"), std::string::npos) << s.outcome_detail;
  EXPECT_EQ(s.crash_cause, CrashCause::kReferenceUnsafe) << ToString(s.crash_cause);
  EXPECT_LT(s.crash_ref_clearance_m, kHull);
  EXPECT_GE(s.crash_saturated_fraction, 0.0);
  EXPECT_LE(s.crash_saturated_fraction, 1.0);
  // The record says so.
  const nlohmann::ordered_json j = SummaryToJson(s);
  EXPECT_EQ(j["crash_cause"], "reference_unsafe");
  EXPECT_EQ(j["crash_ref_clearance_m"].get<double>(), s.crash_ref_clearance_m);
  EXPECT_EQ(j["crash_saturated_fraction"].get<double>(), s.crash_saturated_fraction);

  // Without clearances (LoopParts) the reference's clearance is unknown: never reference_unsafe.
  LoopParts parts;
  parts.clearance = false;
  const FlightSummary blind = ClosedLoop(config, parts).Run();
  ASSERT_EQ(blind.outcome, Outcome::kCrash);
  EXPECT_NE(blind.crash_cause, CrashCause::kReferenceUnsafe) << ToString(blind.crash_cause);
  EXPECT_TRUE(std::isinf(blind.crash_ref_clearance_m));
  EXPECT_TRUE(SummaryToJson(blind)["crash_ref_clearance_m"].is_null());
}

// A wall beside the route (its face 1.45 m from the reference) and a 20 m/s crosswind toward it:
// drag of 0.4 * 20 + 0.025 * 20^2 = 18 N wants 14 m/s^2 sideways, twice what the 35 degree tilt
// limit gives (9.81 tan 35 = 6.9 m/s^2), so the controller is at its limit while the wind pushes
// the vehicle in, and the reference stays clear.
TEST(CrashCauseFlightTest, CrosswindBeyondTheTiltLimitIsOverpowered) {
  const ScenarioConfig config = BlindFlight(
      "cause_gale", "<geom name=\"wall\" type=\"box\" pos=\"5 -1.5 1.5\" size=\"8 .05 3\"/>",
      {"wind.model=constant", "wind.mean=[0,-20,0]"});
  const FlightSummary s = ClosedLoop(config).Run();
  ASSERT_EQ(s.outcome, Outcome::kCrash) << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_EQ(s.crash_cause, CrashCause::kOverpowered) << ToString(s.crash_cause);
  EXPECT_GT(s.crash_ref_clearance_m, 1.4);  // the reference never left the x axis
  EXPECT_GE(s.crash_saturated_fraction, kOverpoweredFraction);
  EXPECT_GT(s.min_ref_clearance_m, 1.4);
}

// The same kind of wall, its face 0.45 m from the reference (clear of the 0.35 m hull), from
// x = 4 on, and an 8 m/s crosswind: drag 0.4 * 8 + 0.025 * 8^2 = 4.8 N needs a 21 degree tilt,
// inside the limit, but the PD loop holds it only at an offset of about F / (m kp) =
// 4.8 / (1.27 * 25) = 0.15 m downwind, so the hull reaches the wall once the vehicle gets there.
TEST(CrashCauseFlightTest, SteadyCrosswindWithinTheLimitsIsTracking) {
  const ScenarioConfig config = BlindFlight(
      "cause_breeze", "<geom name=\"wall\" type=\"box\" pos=\"8 -0.5 1.5\" size=\"4 .05 3\"/>",
      {"wind.model=constant", "wind.mean=[0,-8,0]"});
  const FlightSummary s = ClosedLoop(config).Run();
  ASSERT_EQ(s.outcome, Outcome::kCrash) << ToString(s.outcome) << ": " << s.outcome_detail;
  EXPECT_EQ(s.crash_cause, CrashCause::kTracking) << ToString(s.crash_cause);
  EXPECT_GE(s.crash_ref_clearance_m, kHull);
  EXPECT_LT(s.crash_saturated_fraction, kOverpoweredFraction);
  EXPECT_GT(s.sim_time_s, 1.0) << "crashed before reaching the wall at x = 4";

  // Without the wind the same flight reaches the goal: the wall alone is no danger.
  const FlightSummary calm =
      ClosedLoop(
          BlindFlight("cause_calm",
                      "<geom name=\"wall\" type=\"box\" pos=\"8 -0.5 1.5\" size=\"4 .05 3\"/>"))
          .Run();
  EXPECT_EQ(calm.outcome, Outcome::kGoal) << ToString(calm.outcome) << ": " << calm.outcome_detail;
  EXPECT_EQ(calm.crash_cause, CrashCause::kNone);
  EXPECT_TRUE(std::isnan(calm.crash_ref_clearance_m));
  const nlohmann::ordered_json j = SummaryToJson(calm);
  EXPECT_EQ(j["crash_cause"], "none");
  EXPECT_TRUE(j["crash_ref_clearance_m"].is_null());
  EXPECT_TRUE(j["crash_saturated_fraction"].is_null());
}

}  // namespace
}  // namespace quadloop::sim
