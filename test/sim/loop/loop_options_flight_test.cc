// One flight each with the loop options no other flight sets (issue 16): sim.integrator = rk4,
// planner.unknown_is_occupied and loop.planning_dim = 3, asserting what is true of them today.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"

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

// RK4 flies the obstacle flight to the goal, and it is a different integration: the logged
// states part from the semi-implicit Euler flight's.
TEST(LoopOptionsFlightTest, Rk4IntegratorFliesToTheGoal) {
  const std::vector<std::string> base = {"world=worlds/single_obstacle.xml"};
  std::vector<std::string> rk4 = base;
  rk4.push_back("sim.integrator=rk4");
  const Recorded euler = Fly(base), r = Fly(rk4);
  EXPECT_EQ(r.summary.outcome, Outcome::kGoal) << r.summary.outcome_detail;
  EXPECT_GT(r.summary.min_clearance_m, 0.35);
  EXPECT_EQ(euler.summary.outcome, Outcome::kGoal);
  // Same references (the plans see nearly the same states) but not the same flight.
  ASSERT_GT(r.rows.size(), 100u);
  ASSERT_GT(euler.rows.size(), 100u);
  double max_diff = 0.0;
  for (size_t i = 0; i < std::min(r.rows.size(), euler.rows.size()); ++i) {
    max_diff = std::max(max_diff, (r.rows[i].state.p_W - euler.rows[i].state.p_W).norm());
  }
  EXPECT_GT(max_diff, 1e-9) << "sim.integrator=rk4 did not reach the simulator";
  EXPECT_LT(r.summary.tracking_error_max_m, 0.2);
}

// Unknown cells as obstacles: with the default 270 degree lidar the cells behind the vehicle are
// never seen, the inflation around them covers the start, and no plan can start (invalid_start
// at every cycle): the vehicle brakes in place, stays there, and the flight ends stuck, not a
// crash.
TEST(LoopOptionsFlightTest, UnknownIsOccupiedWithTheDefaultLidarNeverStarts) {
  const Recorded r = Fly({"world=worlds/single_obstacle.xml", "planner.unknown_is_occupied=true"});
  EXPECT_EQ(r.summary.outcome, Outcome::kStuck) << r.summary.outcome_detail;
  ASSERT_FALSE(r.plans.empty());
  for (const PlanRecord& p : r.plans) {
    EXPECT_EQ(p.planner_status, planner::PlanStatus::kInvalidStart) << p.time;
  }
  EXPECT_LT(r.summary.path_length_m, 0.05);
}

// ... with a 360 degree lidar the surroundings are seen, and the obstacle flight reaches the goal
// on plans through observed cells; the option changes the plans (it reaches the planner).
TEST(LoopOptionsFlightTest, UnknownIsOccupiedWithAFullCircleLidarFliesToTheGoal) {
  const Recorded r = Fly({"world=worlds/single_obstacle.xml", "planner.unknown_is_occupied=true",
                          "lidar.fov_deg=360"});
  EXPECT_EQ(r.summary.outcome, Outcome::kGoal) << r.summary.outcome_detail;
  EXPECT_GT(r.summary.min_clearance_m, 0.35);
  int replaced = 0;
  for (const PlanRecord& p : r.plans) replaced += p.action == PlanAction::kReplace;
  EXPECT_GT(replaced, 3);
  // The same flight with unknown cells free plans differently.
  const Recorded free_unknown = Fly({"world=worlds/single_obstacle.xml", "lidar.fov_deg=360"});
  ASSERT_FALSE(free_unknown.plans.empty());
  EXPECT_NE(free_unknown.plans.front().cost, r.plans.front().cost);
}

// 3-D planning from a planar lidar: the 3-D map above and below the scan plane stays unknown, so
// at the start no cell ahead is known free but the hull's own (map.body_free, on in 3-D). With
// the search's stop check up to the primitive's end (planner.stop_check_until=primitive_end)
// every plan outruns the known free space and the vehicle never leaves the start, even in the
// empty world: the flight ends stuck, not a crash. With the default (auto: horizon in 3-D) the
// first plan starts all the same: its states up to the first re-plan (1/3 s) can stop inside the
// hull's 0.35 m; in flight the tilted scan plane then sweeps the layer ahead. (`lidar.model:
// auto` flies the VLP-16 in 3-D, which observes the volume; this forces planar.)
TEST(LoopOptionsFlightTest, PlanningDim3WithAPlanarLidarStartsOnlyInsideTheHullsCells) {
  const Recorded strict = Fly({"world=worlds/empty.xml", "loop.planning_dim=3",
                               "lidar.model=planar", "planner.stop_check_until=primitive_end"});
  EXPECT_EQ(strict.summary.outcome, Outcome::kStuck) << strict.summary.outcome_detail;
  ASSERT_FALSE(strict.plans.empty());
  for (const PlanRecord& p : strict.plans) {
    EXPECT_EQ(StatusText(p), std::string("outruns_known_free")) << p.time;
    // The hull's cells: radius 0.35 m, so at most 0.35 m plus one 0.1 m cell ahead.
    EXPECT_LE(p.known_free_ahead_m, 0.35 + 0.1) << p.time;
  }
  EXPECT_LT(strict.summary.path_length_m, 0.05);

  const Recorded r = Fly({"world=worlds/empty.xml", "loop.planning_dim=3", "lidar.model=planar"});
  ASSERT_FALSE(r.plans.empty());
  EXPECT_EQ(StatusText(r.plans.front()), std::string("success"));
  EXPECT_LE(r.plans.front().known_free_ahead_m, 0.35 + 0.1);
  EXPECT_TRUE(r.plans.front().stop_known_free);
  EXPECT_EQ(r.summary.outcome, Outcome::kGoal) << r.summary.outcome_detail;
  EXPECT_EQ(r.summary.outruns, 0);
}

}  // namespace
}  // namespace quadloop::sim
