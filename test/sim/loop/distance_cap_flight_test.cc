// map.distance_cap_m in the closed loop (planner/planning_map.h, PlanningMapFields): a capped
// distance field changes no decision, so the flight is the exact field's; only the plans' sampled
// min_clearance_m is capped.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"

namespace quadloop::sim {
namespace {

struct Flight {
  std::vector<LogRow> rows;
  std::vector<PlanRecord> plans;
  FlightSummary summary;
};

Flight Fly(std::vector<std::string> sets, const std::string& cap) {
  sets.push_back("map.distance_cap_m=" + cap);
  ClosedLoop loop(LoadScenario(DefaultConfigPath(), sets));
  Flight f;
  f.summary = loop.Run([&](const LogRow& row) { f.rows.push_back(row); },
                       [&](const PlanRecord& rec) {
                         f.plans.push_back(rec);
                         f.plans.back().queued = nullptr;
                       });
  return f;
}

// The flight with the field capped at `cap` (a map.distance_cap_m value that resolves to cap_m)
// against the exact one (1000 m), row for row and plan for plan; returns the number of plans
// whose clearance the cap cut.
int ExpectSameFlight(const std::vector<std::string>& sets, const std::string& cap, double cap_m) {
  const Flight capped = Fly(sets, cap);
  const Flight exact = Fly(sets, "1000");
  EXPECT_EQ(capped.summary.outcome, exact.summary.outcome);
  EXPECT_GT(exact.plans.size(), 10u);
  EXPECT_EQ(capped.rows.size(), exact.rows.size());
  EXPECT_EQ(capped.plans.size(), exact.plans.size());
  const std::size_t rows = std::min(capped.rows.size(), exact.rows.size());
  std::size_t differing = 0, first = rows;
  for (std::size_t i = 0; i < rows; ++i) {
    const LogRow& a = capped.rows[i];
    const LogRow& b = exact.rows[i];
    const bool same = a.t == b.t && a.state.p_W == b.state.p_W && a.state.v_W == b.state.v_W &&
                      a.ref.p_W == b.ref.p_W && a.thrust_N == b.thrust_N;
    if (!same && differing++ == 0) first = i;
  }
  EXPECT_EQ(differing, 0u) << "first at row " << first;
  int cut = 0;
  const std::size_t plans = std::min(capped.plans.size(), exact.plans.size());
  for (std::size_t i = 0; i < plans; ++i) {
    const PlanRecord& a = capped.plans[i];
    const PlanRecord& b = exact.plans[i];
    EXPECT_EQ(a.time, b.time) << "plan " << i;
    EXPECT_EQ(a.planner_status, b.planner_status) << "plan " << i;
    EXPECT_EQ(a.action, b.action) << "plan " << i;
    EXPECT_EQ(a.expanded, b.expanded) << "plan " << i;
    EXPECT_EQ(a.cost, b.cost) << "plan " << i;
    EXPECT_EQ(a.collision_cost, b.collision_cost) << "plan " << i;
    EXPECT_EQ(a.target, b.target) << "plan " << i;
    EXPECT_EQ(a.known_free_ahead_m, b.known_free_ahead_m) << "plan " << i;
    EXPECT_EQ(a.min_clearance_m, std::min(b.min_clearance_m, cap_m)) << "plan " << i;
    cut += b.min_clearance_m > cap_m;
  }
  return cut;
}

TEST(DistanceCapFlightTest, CappedFieldFliesTheExactFlight3d) {
  // Windows world (walls with openings, a low ceiling), the search and the collision cost; the
  // first 6 s (past the first wall).
  const std::vector<std::string> base = {"world=worlds/windows.xml", "loop.planning_dim=3",
                                         "mission.max_time=6"};
  ExpectSameFlight(base, "auto", 1.0);
  std::vector<std::string> cc = base;
  cc.push_back("planner.variant=search_collision_cost");
  ExpectSameFlight(cc, "auto", 1.0);
}

TEST(DistanceCapFlightTest, SmallestCapFliesTheExactFlight3d) {
  // The corridor, capped at 0.3 m: raised to the robot radius (0.4 m) + one cell, 0.5 m, where
  // the search's clearance shortcut is weakest. The plans' clearances (0.5 to 0.7 m) are cut.
  const int cut = ExpectSameFlight({"loop.planning_dim=3", "mission.max_time=10"}, "0.3", 0.5);
  EXPECT_GE(cut, 5);
}

}  // namespace
}  // namespace quadloop::sim
