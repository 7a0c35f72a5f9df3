// Crash detection against a vertical wall, with the vehicle's side (the hull's rim) rather than
// its bottom (simulator_test drops it onto a table): a vehicle drifting into a wall crashes at the
// first physics step that starts with the hull touching it, not earlier and not later, and one
// passing 1 cm from the wall for a metre does not crash. The vehicle flies level at hover thrust
// (equal rotors, drag applied at the centre of mass: no torque), so where its hull is follows
// from its position alone: the hull is a disk of radius Simulator::hull_radius_m() about the
// centre of mass, whose clearance (WorldGeometry, as the loop measures it) is therefore the
// gap plus the hull radius.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/core/simulator.h"
#include "sim/core/world_geometry.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

constexpr double kWallFaceX = 0.9;  // m, the wall's face toward the vehicle (x = 0.9 .. 1.1)

ScenarioConfig WallWorld(const std::string& name) {
  const auto dir = test::TempDir(name);
  const std::string world = test::WriteFile(
      dir / "wall.xml",
      test::WorldXml("<geom name=\"wall\" type=\"box\" pos=\"1.0 0 1.5\" size=\"0.1 5 1.5\"/>"));
  return test::ScenarioWithWorld(world);
}

// Gap between the hull's rim and the wall's face, m (negative: penetration).
double Gap(const Simulator& sim) {
  return kWallFaceX - (sim.TrueState().p_W.x() + sim.hull_radius_m());
}

double Hover(const Simulator& sim) { return sim.vehicle().mass_kg * sim.vehicle().gravity / 4.0; }

TEST(WallContactTest, DriftingIntoAWallCrashesAtTheStepOfFirstContact) {
  Simulator sim(WallWorld("wall_contact"));
  ASSERT_DOUBLE_EQ(sim.hull_radius_m(), 0.35);
  // 5 cm from the wall, drifting toward it at 0.5 m/s: 0.5 mm per step.
  sim.Reset({kWallFaceX - sim.hull_radius_m() - 0.05, 0.0, 1.5}, {0.5, 0.0, 0.0});
  sim.SetRotorThrustCommand(Eigen::Vector4d::Constant(Hover(sim)));
  double gap_before = Gap(sim), gap_before_previous = gap_before;
  while (sim.outcome() == Outcome::kRunning && sim.time() < 1.0) {
    gap_before_previous = gap_before;
    gap_before = Gap(sim);
    sim.Step();
  }
  ASSERT_EQ(sim.outcome(), Outcome::kCrash) << sim.outcome_detail();
  EXPECT_NE(sim.outcome_detail().find("wall"), std::string::npos) << sim.outcome_detail();
  // Contacts are those of the state at the start of a step: the crashing step started touching
  // (to MuJoCo's convex-collision tolerance), the one before it did not.
  EXPECT_LE(gap_before, 1e-5) << "crash declared before the hull touched the wall";
  EXPECT_GT(gap_before_previous, 0.0) << "a step that started in contact was not a crash";
  EXPECT_GT(gap_before, -6e-4) << "crash declared more than a step after contact";
  // About 0.05 m / 0.5 m/s = 0.1 s in (drag slows the drift a little).
  EXPECT_NEAR(sim.outcome_time(), 0.1, 0.005);
}

TEST(WallContactTest, PassingOneCentimetreFromAWallIsNoCrash) {
  const ScenarioConfig config = WallWorld("wall_near_miss");
  Simulator sim(config);
  const WorldGeometry geometry(sim);
  // Hull rim 1 cm from the wall's face, flying along it at 1 m/s for 1 s.
  sim.Reset({kWallFaceX - sim.hull_radius_m() - 0.01, -0.5, 1.5}, {0.0, 1.0, 0.0});
  sim.SetRotorThrustCommand(Eigen::Vector4d::Constant(Hover(sim)));
  double gap_min = Gap(sim), gap_max = Gap(sim), clearance_min = 1e9;
  while (sim.outcome() == Outcome::kRunning && sim.time() < 1.0) {
    sim.Step();
    gap_min = std::min(gap_min, Gap(sim));
    gap_max = std::max(gap_max, Gap(sim));
    clearance_min = std::min(clearance_min, geometry.Distance(sim.TrueState().p_W));
  }
  EXPECT_EQ(sim.outcome(), Outcome::kRunning) << sim.outcome_detail();
  EXPECT_GE(sim.time(), 1.0 - 1e-9);
  // It really passed at 1 cm, along the wall (not drifting away from it).
  EXPECT_GT(sim.TrueState().p_W.y(), 0.3);
  EXPECT_NEAR(gap_min, 0.01, 2e-4);
  EXPECT_NEAR(gap_max, 0.01, 2e-4);
  // The clearance the loop records is centre to surface: the hull radius plus the gap.
  EXPECT_NEAR(clearance_min, sim.hull_radius_m() + 0.01, 2e-4);

  // The same pass 1 cm closer, rim touching the wall, is a crash at once.
  sim.Reset({kWallFaceX - sim.hull_radius_m() + 1e-4, -0.5, 1.5}, {0.0, 1.0, 0.0});
  sim.SetRotorThrustCommand(Eigen::Vector4d::Constant(Hover(sim)));
  for (int i = 0; i < 5 && sim.outcome() == Outcome::kRunning; ++i) sim.Step();
  EXPECT_EQ(sim.outcome(), Outcome::kCrash);
}

}  // namespace
}  // namespace quadloop::sim
