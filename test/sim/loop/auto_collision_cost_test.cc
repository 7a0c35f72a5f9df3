// collision_cost.d_thr: auto and tunnel_radius: auto (sim/loop/closed_loop.h AutoCollisionCostOf):
// resolved with the scenario to the hull radius + the predicted 3-sigma funnel of its wind, and
// twice that; the planner never sees `auto`.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config/param.h"
#include "planner/planner.h"
#include "sim/core/simulator.h"
#include "sim/loop/closed_loop.h"
#include "sim/loop/flight_io.h"
#include "sim/loop/funnel_analysis.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

std::vector<std::string> GapsSets(const std::vector<std::string>& wind) {
  std::vector<std::string> sets = {
      "world=worlds/gaps.xml", "planner.a_max=2", "planner.variant=search_collision_cost",
      "planner.collision_cost.d_thr=auto", "planner.collision_cost.tunnel_radius=auto"};
  sets.insert(sets.end(), wind.begin(), wind.end());
  return sets;
}

const std::vector<std::string> kCalm = {"wind.model=none"};
const std::vector<std::string> kLight = {"wind.model=dryden_field", "wind.preset=light_air",
                                         "wind.direction_deg=90"};
const std::vector<std::string> kBreeze = {"wind.model=dryden_field", "wind.w20_mps=2.5",
                                          "wind.direction_deg=90"};

ScenarioConfig Load(const std::vector<std::string>& wind) {
  return LoadScenario(ResolveDataPath("config/default.yaml", "scenario"), GapsSets(wind));
}

// The predicted 3-sigma radius of the scenario as ClosedLoop's analysis computes it.
double Predicted3Sigma(const ScenarioConfig& resolved, double* hull) {
  const Simulator sim(resolved);
  *hull = sim.hull_radius_m();
  const Eigen::Vector3d start = sim.mission_start();
  Eigen::Vector3d goal = sim.mission_goal();
  goal.z() = resolved.loop.altitude_m;
  return AnalyseFunnel(resolved, sim.vehicle(), resolved.loop.altitude_m, start, goal)
      .predicted.radius_3sigma_m;
}

TEST(AutoCollisionCostTest, ReadsAutoAndKeepsItUntilResolved) {
  const ScenarioConfig c = Load(kCalm);
  EXPECT_TRUE(config::IsAuto(c.planner.collision_cost.d_thr));
  EXPECT_TRUE(config::IsAuto(c.planner.collision_cost.tunnel_radius));
  // The planner refuses an unresolved key, naming it.
  try {
    planner::MakePlanner(c.planner);
    FAIL() << "MakePlanner took d_thr: auto";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collision_cost.d_thr: auto"), std::string::npos)
        << e.what();
  }
}

TEST(AutoCollisionCostTest, DThrIsHullPlusPredicted3SigmaAndTunnelTwiceThat) {
  const ScenarioConfig r = ResolveScenario(Load(kBreeze));
  double hull = 0.0;
  const double r3 = Predicted3Sigma(r, &hull);
  EXPECT_NEAR(hull, 0.35, 1e-9);  // models/pelican.xml
  EXPECT_GT(r3, 0.0);
  EXPECT_DOUBLE_EQ(r.planner.collision_cost.d_thr, hull + r3);
  EXPECT_DOUBLE_EQ(r.planner.collision_cost.tunnel_radius,
                   kAutoTunnelPerDThr * r.planner.collision_cost.d_thr);
  // The planner takes the resolved numbers.
  EXPECT_NO_THROW(planner::MakePlanner(r.planner));
  // The record is the number: its YAML reads back as the same scenario.
  const std::string yaml = ScenarioToYaml(r, "");
  EXPECT_NE(yaml.find("d_thr: " + nlohmann::json(r.planner.collision_cost.d_thr).dump()),
            std::string::npos)
      << yaml;
}

TEST(AutoCollisionCostTest, GrowsWithTheWindAndIsTheHullPlusTheDragBiasInCalmAir) {
  const double calm = ResolveScenario(Load(kCalm)).planner.collision_cost.d_thr;
  const double light = ResolveScenario(Load(kLight)).planner.collision_cost.d_thr;
  const double breeze = ResolveScenario(Load(kBreeze)).planner.collision_cost.d_thr;
  EXPECT_LT(calm, light);
  EXPECT_LT(light, breeze);
  // Calm: no turbulence, only the bias of the mean drag at cruise (no floor other than the
  // hull radius): between the hull radius and the hull radius + 10 cm.
  EXPECT_GT(calm, 0.35);
  EXPECT_LT(calm, 0.45);
  // Without drag the funnel is zero in calm air and d_thr is the hull radius itself.
  ScenarioConfig no_drag = Load(kCalm);
  no_drag.vehicle.rotor_drag_xy = no_drag.vehicle.rotor_drag_z = 0.0;
  no_drag.vehicle.body_drag_quadratic = 0.0;
  EXPECT_DOUBLE_EQ(ResolveScenario(no_drag).planner.collision_cost.d_thr, 0.35);
}

TEST(AutoCollisionCostTest, AGivenNumberStaysAndOnlyTheTunnelFollowsIt) {
  ScenarioConfig c = Load(kBreeze);
  c.planner.collision_cost.d_thr = 0.6;
  const ScenarioConfig r = ResolveScenario(c);
  EXPECT_EQ(r.planner.collision_cost.d_thr, 0.6);
  EXPECT_DOUBLE_EQ(r.planner.collision_cost.tunnel_radius, kAutoTunnelPerDThr * 0.6);
}

TEST(AutoCollisionCostTest, AutoOnAKeyWithoutItIsAnErrorNamingTheKey) {
  try {
    LoadScenario(ResolveDataPath("config/default.yaml", "scenario"), {"planner.v_max=auto"});
    FAIL() << "planner.v_max took auto";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.v_max"), std::string::npos) << e.what();
  }
}

TEST(AutoCollisionCostTest, RuleByHand) {
  const AutoCollisionCost a = AutoCollisionCostOf(0.35, 0.1);
  EXPECT_DOUBLE_EQ(a.d_thr_m, 0.45);
  EXPECT_DOUBLE_EQ(a.tunnel_radius_m, 0.9);
  EXPECT_DOUBLE_EQ(AutoCollisionCostOf(0.35, 0.0).d_thr_m, 0.35);
}

}  // namespace
}  // namespace quadloop::sim
