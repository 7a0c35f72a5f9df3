// The simulation core: hover, free fall, rotor lag, drag, crash and the other outcomes.
#include "sim/core/simulator.h"

#include <gtest/gtest.h>

#include <cmath>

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
  Simulator sim(EmptyWorld({"wind.model=dryden", "wind.preset=moderate"}));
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
