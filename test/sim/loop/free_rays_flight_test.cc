// map.free_rays in the closed loop (planner/scan_insertion.h, FreeRays): at each scan one beam
// per last cell frees cells; with full_at_replan (the default) the rest of the latest scan is
// inserted before each re-plan, so that the map every plan is made on holds every beam of the
// latest scan, as with every_beam.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "planner/scan_insertion.h"
#include "sim/loop/closed_loop.h"
#include "sim/scenario/config.h"
#include "sim/sensors/lidar.h"

namespace quadloop::sim {
namespace {

struct Replans {
  int plans = 0;
  int missing = 0;  // re-plans whose map lacks cells of the latest scan's every beam
  FlightSummary summary;
  std::vector<Eigen::Vector3d> path;  // the vehicle's position at every log row
  std::vector<double> costs;          // each plan's cost
};

// Flies `sets`; at each re-plan (its record comes after the plan) inserts the latest scan again
// with every beam into a copy of the map, and counts the re-plans at which that changed a cell.
Replans Fly(const std::vector<std::string>& sets) {
  ClosedLoop loop(LoadScenario(DefaultConfigPath(), sets));
  Replans r;
  r.summary = loop.Run([&](const LogRow& row) { r.path.push_back(row.state.p_W); },
                       [&](const PlanRecord& rec) {
                         r.costs.push_back(rec.cost);
                         const LidarScan* scan = loop.last_scan();
                         ASSERT_NE(scan, nullptr);
                         planner::OccupancyGrid full = loop.map().grid();
                         planner::InsertScan(&full, scan->p_WS, MapRays(*scan, loop.config()),
                                             planner::FreeRays::kEveryBeam);
                         ++r.plans;
                         r.missing += full.data() != loop.map().grid().data();
                       });
  return r;
}

TEST(FreeRaysFlightTest, EveryPlanSeesEveryBeamOfTheLatestScan2d) {
  const Replans r = Fly({"mission.max_time=8"});
  ASSERT_GT(r.plans, 20);
  EXPECT_EQ(r.missing, 0);
  // Without the completion the maps of some re-plans lack cells of the latest scan (9 of the 24
  // here; the earlier scans cross most of the cells the skipped beams cross).
  const Replans one = Fly({"mission.max_time=8", "map.free_rays=one_per_end_cell"});
  ASSERT_GT(one.plans, 20);
  EXPECT_GE(one.missing, 3);
  const Replans every = Fly({"mission.max_time=8", "map.free_rays=every_beam"});
  EXPECT_EQ(every.missing, 0);
}

// batch_at_replan (hits at every scan, the free cells of the scans since the last re-plan in one
// batch): every plan's map holds every beam of the latest scan, and the flight is full_at_replan's
// (the default corridor flight, and in 3-D the windows world), although the batch traces fewer
// beams of the older scans.
TEST(FreeRaysFlightTest, BatchAtReplanFliesTheFullAtReplanFlight) {
  for (const std::vector<std::string>& base :
       {std::vector<std::string>{"mission.max_time=8"},
        std::vector<std::string>{"world=worlds/windows.xml", "loop.planning_dim=3",
                                 "mission.max_time=5"},
        // A 90 degree lidar heading across the route (fov_flight_test.cc): the vehicle enters
        // cells seen only by the scans since the last re-plan, so the seen-path meter has the
        // pending scans inserted.
        std::vector<std::string>{"lidar.fov_deg=90", "mission.start_yaw=1.5707963267948966",
                                 "mission.goal=[6,0,1.5]", "mission.max_time=20",
                                 "loop.yaw_mode=fixed"}}) {
    std::vector<std::string> batch_sets = base, full_sets = base;
    batch_sets.push_back("map.free_rays=batch_at_replan");
    full_sets.push_back("map.free_rays=full_at_replan");
    const Replans batch = Fly(batch_sets);
    const Replans full = Fly(full_sets);
    ASSERT_GT(batch.plans, 10);
    EXPECT_EQ(batch.missing, 0);
    EXPECT_EQ(batch.summary.outcome, full.summary.outcome);
    EXPECT_EQ(batch.summary.seen.entries, full.summary.seen.entries);
    EXPECT_EQ(batch.summary.seen.unseen_entries, full.summary.seen.unseen_entries);
    EXPECT_EQ(batch.costs, full.costs);
    ASSERT_EQ(batch.path.size(), full.path.size());
    EXPECT_TRUE(batch.path == full.path) << "the flights differ";
  }
}

TEST(FreeRaysFlightTest, EveryPlanSeesEveryBeamOfTheLatestScan3d) {
  const std::vector<std::string> base = {"world=worlds/windows.xml", "loop.planning_dim=3",
                                         "mission.max_time=5"};
  const Replans r = Fly(base);
  ASSERT_GT(r.plans, 10);
  EXPECT_EQ(r.missing, 0);
  std::vector<std::string> one = base;
  one.push_back("map.free_rays=one_per_end_cell");
  const Replans o = Fly(one);  // 3-D: every re-plan's map lacks some
  EXPECT_GT(o.missing, o.plans / 2);
}

}  // namespace
}  // namespace quadloop::sim
