// At the reference implementation's settings (worlds/maps/README.md: point robot, unknown = free,
// cheap heuristic, point samples, dt 1, rho 10, tol 0.5, epsilon 1), the search expands no more
// nodes than the reference's recorded counts on the six benchmark cases, at a cost no higher.
// (The reference's figures are those `quadloop bench planner` prints beside ours.)
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "planner/map_file.h"
#include "planner/planner.h"
#include "planner/planning_map.h"

namespace quadloop::planner {
namespace {

struct ReferenceCase {
  const char* map;
  ControlOrder control;
  double u;
  long ref_expanded;
  double ref_cost;
};

TEST(ReferenceExpansionsTest, NoMoreThanTheReferenceAtNoHigherCost) {
  const ReferenceCase cases[] = {{"corridor", ControlOrder::kAcc, 0.5, 615, 351.5},
                                 {"corridor", ControlOrder::kJrk, 0.5, 3598, 363},
                                 {"corridor", ControlOrder::kJrk, 1.0, 849, 368},
                                 {"skir", ControlOrder::kAcc, 1.0, 1162, 60},
                                 {"skir", ControlOrder::kJrk, 1.0, 8977, 78},
                                 {"skir", ControlOrder::kJrk, 0.5, 11158, 62.75}};
  for (const ReferenceCase& rc : cases) {
    const MapFile f = LoadMapFile(std::string(QUADLOOP_MAPS_DIR) + "/" + rc.map + ".yaml");
    const bool three = f.grid.dim() == 3;
    PlannerConfig c;
    c.variant = PlannerVariant::kSearch;
    c.control = rc.control;
    c.u_max = rc.u;
    c.samples = 1;
    c.dt = 1.0;
    c.rho = 10.0;
    c.goal_tolerance = 0.5;
    c.epsilon = 1.0;
    c.heuristic = HeuristicKind::kCheap;
    c.robot_radius = 0.0;
    c.unknown_is_occupied = false;
    c.v_max = three ? 2.0 : 1.0;
    c.a_max = 1.0;
    c.max_expansions = 100000000;
    c.max_time_ms = 600000;
    c.collision_check = CollisionCheck::kSamples;
    const PlanningMap map = BuildPlanningMap(f.grid, 0.0, false);
    PlanRequest q;
    q.start_p = f.start;
    q.goal_p = f.goal;
    if (three) q.start_v = Eigen::Vector3d(1.0, 0.0, 0.0);
    const PlanResult r = MakePlanner(c)->Plan(q, map);
    ASSERT_EQ(r.status, PlanStatus::kSuccess) << rc.map;
    EXPECT_LE(r.expanded, rc.ref_expanded) << rc.map << " u " << rc.u;
    EXPECT_LE(r.cost, rc.ref_cost + 1e-9) << rc.map << " u " << rc.u;
    std::printf("%s %s u %.1f: expanded %lld (reference %ld), cost %.2f (reference %.2f)\n", rc.map,
                config::NameOf(rc.control), rc.u, static_cast<long long>(r.expanded),
                rc.ref_expanded, r.cost, rc.ref_cost);
  }
}

}  // namespace
}  // namespace quadloop::planner
