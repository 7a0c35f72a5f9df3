// The path-based baseline is a fair one: in calm air on the corridor (config/default.yaml,
// wind.model=none) it reaches the goal at a mean speed within 10 % of the search planner's.
// Measured (Dec 2026, this commit): search 40.36 m in 20.75 s (1.945 m/s); path_based with the
// speed profile 39.5 m in 20.78 s (1.90 m/s, ratio 0.98); with rest-to-rest times 38.8 m in
// 29.15 s (1.33 m/s, ratio 0.68), which this test would fail.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

FlightSummary CalmCorridorFlight(const std::string& variant) {
  const ScenarioConfig config =
      LoadScenario(DefaultConfigPath(), {"planner.variant=" + variant, "wind.model=none"});
  return ClosedLoop(config).Run();
}

TEST(FairBaselineSpeedTest, PathBasedFliesTheCalmCorridorWithinTenPercentOfSearch) {
  const FlightSummary search = CalmCorridorFlight("search");
  const FlightSummary path = CalmCorridorFlight("path_based");
  ASSERT_EQ(search.outcome, Outcome::kGoal);
  ASSERT_EQ(path.outcome, Outcome::kGoal);
  const double v_search = search.path_length_m / search.sim_time_s;
  const double v_path = path.path_length_m / path.sim_time_s;
  std::printf(
      "[fair-baseline] search %.2f m in %.2f s (%.3f m/s), path_based %.2f m in %.2f s "
      "(%.3f m/s), ratio %.3f\n",
      search.path_length_m, search.sim_time_s, v_search, path.path_length_m, path.sim_time_s,
      v_path, v_path / v_search);
  EXPECT_GE(v_path / v_search, 0.9);
}

}  // namespace
}  // namespace quadloop::sim
