// The simulation core: hover, free fall, rotor lag, drag, crash and the other outcomes.
#include "sim/core/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/core/drag.h"
#include "test/sim/mujoco_warnings.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

using test::ExpectMuJoCoWarnings;
using test::ScenarioWithWorld;
using test::TempDir;
using test::WorldXml;
using test::WriteFile;

ScenarioConfig EmptyWorld(std::vector<std::string> sets = {}) {
  sets.push_back("world=worlds/empty.xml");
  return LoadScenario("", sets);
}

TEST(SimulatorTest, VehicleParametersComeFromTheModel) {
  Simulator sim(EmptyWorld());
  const auto& v = sim.vehicle();
  EXPECT_NEAR(v.mass_kg, 1.27, 1e-12);
  EXPECT_NEAR(v.thrust_max_N, 7.0, 1e-12);
  EXPECT_NEAR(v.thrust_min_N, 0.0, 1e-12);
  // Airframe 0.01/0.01/0.02 plus the lidar (0.27 kg, 0.08 m above) by the parallel-axis theorem.
  const double dz_air = 0.27 * 0.08 / 1.27, dz_lidar = 0.08 - dz_air;
  EXPECT_NEAR(v.inertia_B(0, 0),
              0.01 + 0.00012 + 1.0 * dz_air * dz_air + 0.27 * dz_lidar * dz_lidar, 1e-9);
  EXPECT_NEAR(v.inertia_B(2, 2), 0.02 + 0.00008, 1e-9);
  EXPECT_NEAR(v.rotor_p_B[0].x(), 0.21, 1e-12);
  EXPECT_NEAR(v.rotor_p_B[1].y(), 0.21, 1e-12);
  EXPECT_NEAR(v.rotor_p_B[2].x(), -0.21, 1e-12);
  EXPECT_NEAR(v.rotor_p_B[3].y(), -0.21, 1e-12);
  EXPECT_NEAR(v.rotor_p_B[0].z(), -dz_air, 1e-12);
  EXPECT_DOUBLE_EQ(v.yaw_moment_per_thrust[0], -0.016);
  EXPECT_DOUBLE_EQ(v.yaw_moment_per_thrust[1], 0.016);
  EXPECT_DOUBLE_EQ(v.yaw_moment_per_thrust[2], -0.016);
  EXPECT_DOUBLE_EQ(v.yaw_moment_per_thrust[3], 0.016);
  EXPECT_DOUBLE_EQ(sim.timestep(), 0.001);
}

TEST(SimulatorTest, HoverThrustHoldsTheVehicleFor5s) {
  Simulator sim(EmptyWorld());
  const Eigen::Vector3d p0(0, 0, 1.5);
  sim.Reset(p0);
  const double hover = sim.vehicle().mass_kg * sim.vehicle().gravity / 4.0;
  sim.SetRotorThrustCommand(Eigen::Vector4d::Constant(hover));
  double max_dev = 0.0;
  while (sim.time() < 5.0) {
    sim.Step();
    max_dev = std::max(max_dev, (sim.TrueState().p_W - p0).norm());
  }
  EXPECT_LT(max_dev, 0.01);
  EXPECT_EQ(sim.outcome(), Outcome::kRunning);
}

TEST(SimulatorTest, FreeFallMatchesGravity) {
  Simulator sim(EmptyWorld(
      {"vehicle.rotor_drag_xy=0", "vehicle.rotor_drag_z=0", "vehicle.body_drag_quadratic=0"}));
  const Eigen::Vector3d p0(0, 0, 20.0);
  sim.Reset(p0, Eigen::Vector3d::Zero(), 0.0, /*rotors_at_hover=*/false);
  sim.SetRotorThrustCommand(Eigen::Vector4d::Zero());
  while (sim.time() < 1.0 - 1e-9) sim.Step();
  const double t = sim.time();
  const double g = 9.81;
  // Semi-implicit Euler: z_n = z0 - g dt^2 n(n+1)/2, within dt of the continuous fall.
  EXPECT_NEAR(sim.TrueState().p_W.z(), p0.z() - 0.5 * g * t * t, g * t * sim.timestep());
  EXPECT_NEAR(sim.TrueState().v_W.z(), -g * t, 1e-9);
  EXPECT_NEAR(sim.TrueState().p_W.x(), 0.0, 1e-12);
}

// Time for the actual thrust to cover 63.2 % of a command step.
double TimeTo63Percent(Simulator* sim, double from, double to) {
  sim->Reset({0, 0, 1.5}, Eigen::Vector3d::Zero(), 0.0, true);
  // Settle at `from` first (hover is the reset value; go to `from` and wait 0.5 s).
  sim->SetRotorThrustCommand(Eigen::Vector4d::Constant(from));
  for (int i = 0; i < 500; ++i) sim->Step();
  const double t0 = sim->time();
  sim->SetRotorThrustCommand(Eigen::Vector4d::Constant(to));
  const double target = from + (1.0 - std::exp(-1.0)) * (to - from);
  while (sim->time() - t0 < 1.0) {
    const double before = sim->RotorThrust()[0];
    sim->Step();
    const double after = sim->RotorThrust()[0];
    if ((to > from && after >= target) || (to < from && after <= target)) {
      // Interpolate inside the step.
      const double frac = (target - before) / (after - before);
      return sim->time() - sim->timestep() * (1.0 - frac) - t0;
    }
  }
  return -1.0;
}

TEST(SimulatorTest, RotorLagReaches63PercentInItsTimeConstant) {
  Simulator sim(EmptyWorld({"world=worlds/empty.xml", "mission.max_time=100"}));
  const double up = TimeTo63Percent(&sim, 2.0, 6.0);
  EXPECT_NEAR(up, kRotorTauUp, 0.1 * kRotorTauUp);
  const double down = TimeTo63Percent(&sim, 6.0, 2.0);
  EXPECT_NEAR(down, kRotorTauDown, 0.1 * kRotorTauDown);
}

TEST(SimulatorTest, ConstantWindOnAVehicleHeldStillGivesThePredictedDrag) {
  ScenarioConfig c = EmptyWorld({"wind.model=constant", "wind.mean=[5,0,0]"});
  Simulator sim(c);
  const double hover = sim.vehicle().mass_kg * sim.vehicle().gravity / 4.0;
  const DragConfig& k = c.vehicle;
  // Level vehicle at rest, air moving at 5 m/s along x: F = (k_xy 5 + c_q 25) x.
  const double expected = k.rotor_drag_xy * 5.0 + k.body_drag_quadratic * 25.0;
  ASSERT_GT(expected, 0.0);
  for (int trial = 0; trial < 3; ++trial) {
    sim.Reset({0, 0, 1.5});  // held still: back to rest before every step
    sim.SetRotorThrustCommand(Eigen::Vector4d::Constant(hover));
    sim.Step();
    EXPECT_NEAR(sim.AppliedForce().x(), expected, 1e-9);
    EXPECT_NEAR(sim.AppliedForce().y(), 0.0, 1e-12);
    EXPECT_NEAR(sim.AppliedForce().z(), 0.0, 1e-12);
    EXPECT_NEAR(sim.AirVelocity().x(), 5.0, 1e-12);
    // The physics feels it: one step's velocity change is F/m dt.
    EXPECT_NEAR(sim.TrueState().v_W.x(), expected / sim.vehicle().mass_kg * sim.timestep(), 1e-9);
  }
  // Yawed by 90 degrees the body y axis takes the wind: same force (x/y drag is symmetric).
  sim.Reset({0, 0, 1.5}, Eigen::Vector3d::Zero(), M_PI / 2);
  sim.Step();
  EXPECT_NEAR(sim.AppliedForce().x(), expected, 1e-9);
}

TEST(SimulatorTest, DroppedOntoAnObstacleIsACrashAtTheRightTime) {
  auto dir = TempDir("crash");
  const std::string world =
      WriteFile(dir / "box.xml",
                WorldXml("<geom name=\"table\" type=\"box\" pos=\"0 0 0.5\" size=\"1 1 0.5\"/>"));
  Simulator sim(ScenarioWithWorld(world));
  const Eigen::Vector3d p0(0, 0, 2.0);
  sim.Reset(p0, Eigen::Vector3d::Zero(), 0.0, false);
  sim.SetRotorThrustCommand(Eigen::Vector4d::Zero());
  while (sim.outcome() == Outcome::kRunning && sim.time() < 3.0) sim.Step();
  ASSERT_EQ(sim.outcome(), Outcome::kCrash);
  EXPECT_NE(sim.outcome_detail().find("table"), std::string::npos) << sim.outcome_detail();
  // The hull's bottom (0.04 m below the airframe origin, which is below the CoM) meets z = 1.
  const double com_above_origin = 0.27 * 0.08 / 1.27;
  const double fall = p0.z() - com_above_origin - 0.04 - 1.0;
  const double expected = std::sqrt(2.0 * fall / 9.81);
  EXPECT_NEAR(sim.outcome_time(), expected, 0.01) << "drag slows the fall a little";
}

TEST(SimulatorTest, LeavingTheWorldIsAFlyAway) {
  Simulator sim(EmptyWorld());
  sim.Reset({0, 0, 9.5}, Eigen::Vector3d(0, 0, 5.0));
  while (sim.outcome() == Outcome::kRunning && sim.time() < 2.0) sim.Step();
  EXPECT_EQ(sim.outcome(), Outcome::kFlyAway);
}

TEST(SimulatorTest, NonFiniteStateIsDiverged) {
  Simulator sim(EmptyWorld());
  sim.SetExtraForce(Eigen::Vector3d(std::nan(""), 0, 0));
  ExpectMuJoCoWarnings expect;  // MuJoCo warns of the bad state; the outcome must say diverged
  sim.Step();
  sim.Step();
  EXPECT_EQ(sim.outcome(), Outcome::kDiverged);
  EXPECT_GE(expect.count(), 1);
}

TEST(SimulatorTest, MaxTimeIsATimeout) {
  Simulator sim(EmptyWorld({"mission.max_time=0.05"}));
  while (sim.outcome() == Outcome::kRunning && sim.time() < 1.0) sim.Step();
  EXPECT_EQ(sim.outcome(), Outcome::kTimeout);
  EXPECT_NEAR(sim.outcome_time(), 0.05, 1.5e-3);
}

TEST(SimulatorTest, ResetReproducesARunUnderTurbulence) {
  Simulator sim(EmptyWorld(
      {"wind.model=dryden", "wind.preset=mil_moderate_30kt", "wind.mean_profile=false"}));
  const double hover = sim.vehicle().mass_kg * sim.vehicle().gravity / 4.0;
  auto fly = [&] {
    sim.Reset({0, 0, 1.5});
    sim.SetRotorThrustCommand(Eigen::Vector4d::Constant(hover));
    for (int i = 0; i < 500; ++i) sim.Step();
    return sim.TrueState().p_W;
  };
  const Eigen::Vector3d a = fly();
  const Eigen::Vector3d b = fly();
  EXPECT_EQ(a, b);
  EXPECT_GT((a - Eigen::Vector3d(0, 0, 1.5)).norm(), 1e-6) << "turbulence moved the vehicle";
}

// The shipped Pelican: its hull is an upright cylinder of radius 0.35 m centred on the body
// origin; the lidar case, a 0.06 m box 0.08 m above it, reaches 0.03 * sqrt(2) = 0.042 m
// horizontally, inside the hull. The visual-only props (contype 0) do not count.
TEST(SimulatorTest, HullRadiusOfTheShippedModel) {
  Simulator sim(EmptyWorld());
  const double hull = 0.35, lidar_case = 0.03 * std::sqrt(2.0);
  EXPECT_NEAR(sim.hull_radius_m(), std::max(hull, lidar_case), 1e-12);
}

// The Pelican with its collision geoms replaced (text of models/pelican.xml, edited).
std::string VehicleWithGeoms(const std::string& dir, const std::string& name,
                             const std::string& hull_geoms, const std::string& lidar_geom) {
  std::ifstream in(std::string(QUADLOOP_SOURCE_DIR) + "/models/pelican.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    if (at == std::string::npos) {
      ADD_FAILURE() << "not in pelican.xml: " << from;
      return;
    }
    const size_t end = text.find("/>", at) + 2;
    text.replace(at, end - at, to);
  };
  replace("<geom name=\"pelican_hull\"", hull_geoms);
  replace("<geom name=\"lidar_case\"", lidar_geom);
  return WriteFile(std::filesystem::path(dir) / name, text);
}

// Each geom type the hull radius handles, offset and turned, plus a large visual-only geom that
// does not count; every expected extent is worked out by hand.
TEST(SimulatorTest, HullRadiusOfInlineCollisionGeoms) {
  const auto dir = TempDir("hull_radius").string();
  // A box of half sizes 0.3 x 0.1 turned 45 degrees about z at x = 0.05: its corner (0.3, -0.1)
  // goes to (0.3 c + 0.1 s, 0.3 s - 0.1 c) = (0.28284, 0.14142), + 0.05 in x: |(0.33284,
  // 0.14142)| = 0.36164, the largest of the four (the others: 0.34153, 0.29725, 0.27243).
  const double c45 = std::sqrt(0.5);
  const double box = std::hypot(0.05 + 0.3 * c45 + 0.1 * c45, 0.3 * c45 - 0.1 * c45);
  const std::string boxes =
      "<geom name=\"hull_box\" class=\"pelican_collision\" type=\"box\" size=\"0.3 0.1 0.04\" "
      "pos=\"0.05 0 0\" euler=\"0 0 0.7853981633974483\" mass=\"0\"/>"
      "<geom name=\"ghost\" class=\"pelican_visual\" type=\"sphere\" size=\"1.0\"/>";
  // A sphere of radius 0.05 at y = -0.3 on the lidar body: 0.35.
  const std::string sphere =
      "<geom name=\"lidar_ball\" class=\"pelican_collision\" type=\"sphere\" size=\"0.05\" "
      "pos=\"0 -0.3 0\" mass=\"0\"/>";
  Simulator a(EmptyWorld({"model=\"" + VehicleWithGeoms(dir, "a.xml", boxes, sphere) + "\""}));
  EXPECT_NEAR(box, 0.361641, 1e-6);
  EXPECT_NEAR(a.hull_radius_m(), box, 1e-9);

  // A capsule lying along y (half length 0.3, radius 0.08) at x = 0.1: its end sphere at
  // (0.1, 0.3) reaches |(0.1, 0.3)| + 0.08 = 0.39623, beyond the box.
  const std::string capsule =
      "<geom name=\"rod\" class=\"pelican_collision\" type=\"capsule\" size=\"0.08 0.3\" "
      "pos=\"0.1 0 0\" zaxis=\"0 1 0\" mass=\"0\"/>";
  Simulator b(
      EmptyWorld({"model=\"" + VehicleWithGeoms(dir, "b.xml", boxes + capsule, sphere) + "\""}));
  EXPECT_NEAR(b.hull_radius_m(), std::hypot(0.1, 0.3) + 0.08, 1e-9);

  // An upright cylinder of radius 0.5 at (0.1, 0.1) on the lidar body: 0.14142 + 0.5.
  const std::string cylinder =
      "<geom name=\"drum\" class=\"pelican_collision\" type=\"cylinder\" size=\"0.5 0.02\" "
      "pos=\"0.1 0.1 0\" mass=\"0\"/>";
  Simulator c(EmptyWorld({"model=\"" + VehicleWithGeoms(dir, "c.xml", boxes, cylinder) + "\""}));
  EXPECT_NEAR(c.hull_radius_m(), std::hypot(0.1, 0.1) + 0.5, 1e-9);

  // A geom type it does not handle: an error naming the model, the geom and its type.
  const std::string ellipsoid =
      "<geom name=\"egg\" class=\"pelican_collision\" type=\"ellipsoid\" size=\"0.3 0.2 0.1\" "
      "mass=\"0\"/>";
  const std::string bad = VehicleWithGeoms(dir, "d.xml", ellipsoid, sphere);
  try {
    Simulator d(EmptyWorld({"model=\"" + bad + "\""}));
    ADD_FAILURE() << "no error for an ellipsoid hull";
  } catch (const WorldError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(bad), std::string::npos) << msg;
    EXPECT_NE(msg.find("'egg'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ellipsoid"), std::string::npos) << msg;
  }
}

TEST(SimulatorTest, MissionDefaultsComeFromTheWorld) {
  Simulator corridor(LoadScenario(""));
  EXPECT_EQ(corridor.mission_start(), Eigen::Vector3d(1, 0, 1.5));
  EXPECT_EQ(corridor.mission_goal(), Eigen::Vector3d(39, 0, 1.5));
  Simulator given(LoadScenario("", {"mission.goal=[30,1,1.5]"}));
  EXPECT_EQ(given.mission_goal(), Eigen::Vector3d(30, 1, 1.5));
  EXPECT_NEAR(corridor.TrueState().p_W.z(), 1.5, 1e-12);
}

}  // namespace
}  // namespace quadloop::sim
