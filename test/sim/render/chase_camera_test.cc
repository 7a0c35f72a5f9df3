// ChaseCamera (no GL): unobstructed it is exactly the wanted placement; a wall between the wanted
// place and the vehicle moves it in until the sight lines are clear, smoothly in sim time, and it
// moves back out at its speed limit once the wall is passed.
#include "sim/render/chase_camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/core/simulator.h"
#include "sim/core/world_geometry.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

constexpr double kDistance = 3.0, kHeight = 1.5;  // RenderConfig's defaults, m

// Vehicle at p heading +x, level, at time t, moving at v along x.
ChasePose PoseAt(double t, const Eigen::Vector3d& p, double v = 0.0) {
  ChasePose pose;
  pose.time_s = t;
  pose.p_W = p;
  pose.v_W = Eigen::Vector3d(v, 0.0, 0.0);
  return pose;
}

TEST(ChaseCameraTest, UnobstructedIsTheWantedPlacement) {
  Simulator sim(test::ScenarioWithWorld("worlds/empty.xml"));
  ChaseCamera camera(sim, kDistance, kHeight);
  EXPECT_GE(camera.sample_points_B().size(), 5u);  // centres and rotor tips at least
  for (int k = 0; k < 20; ++k) {
    ChasePose pose = PoseAt(0.1 * k, Eigen::Vector3d(0.2 * k, 0.5, 1.5), 2.0);
    pose.R_WB = Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const ChasePlacement c = camera.Update(pose);
    EXPECT_EQ(c.distance_m, std::hypot(kDistance, kHeight));
    EXPECT_EQ(c.lookat_W, pose.p_W);
    EXPECT_NEAR(std::remainder(c.azimuth_rad - 0.3 * k, 2.0 * M_PI), 0.0, 1e-12);
    EXPECT_EQ(c.elevation_rad, -std::atan2(kHeight, kDistance));
  }
}

TEST(ChaseCameraTest, MovesInFrontOfAWallSmoothlyAndBackOut) {
  // A wall across the corridor at x in [-0.2, 0.2], 4 m high, wide in y.
  const auto dir = test::TempDir("chase_camera_wall");
  const std::string world = test::WriteFile(
      dir / "wall.xml", test::WorldXml("<geom type=\"box\" pos=\"0 0 2\" size=\"0.2 10 2\"/>"));
  Simulator sim(test::ScenarioWithWorld(world));
  WorldGeometry geometry(sim);
  ChaseCamera camera(sim, kDistance, kHeight);
  const double wanted = std::hypot(kDistance, kHeight);

  // Just past the wall: the wanted camera (3 m back) would be behind it.
  const ChasePose past = PoseAt(0.0, Eigen::Vector3d(1.5, 0.0, 1.5));
  const double clear = camera.ClearDistance(past);
  EXPECT_LT(clear, wanted);
  EXPECT_GE(clear, ChaseCamera::kMinDistance);
  ChasePlacement c = camera.Update(past);
  EXPECT_EQ(c.distance_m, clear);  // the first frame starts where it is clear
  // The camera is in front of the wall, off it by the near-plane margin, and each sight line to
  // the vehicle's sample points is clear.
  const Eigen::Vector3d cam = c.position_W();
  EXPECT_GT(cam.x(), 0.2);
  EXPECT_GT(geometry.Distance(cam), 0.5 * ChaseCamera::kNearMargin);
  for (const Eigen::Vector3d& q_B : camera.sample_points_B()) {
    const Eigen::Vector3d q = past.p_W + q_B;
    for (int i = 0; i <= 100; ++i) EXPECT_GT(geometry.Distance(q + i / 100.0 * (cam - q)), 0.0);
  }

  // Flying on at 1 m/s, 30 frames per second: the camera moves back out, never faster than
  // kSpeedOut, until it is at the wanted distance again.
  double last = c.distance_m;
  bool back = false;
  for (int k = 1; k <= 300 && !back; ++k) {
    const double t = k / 30.0;
    c = camera.Update(PoseAt(t, Eigen::Vector3d(1.5 + t, 0.0, 1.5), 1.0));
    EXPECT_LE(c.distance_m - last, ChaseCamera::kSpeedOut / 30.0 + 1e-12) << "t " << t;
    last = c.distance_m;
    back = c.distance_m == wanted;
  }
  EXPECT_TRUE(back);

  // Flying backwards towards the wall: the look-ahead starts moving in before the wanted camera
  // reaches the wall, and no frame moves in by more than kSpeedIn allows.
  const double start = 10.0;
  c = camera.Update(PoseAt(start, Eigen::Vector3d(5.5, 0.0, 1.5), -1.0));
  EXPECT_EQ(c.distance_m, wanted);
  last = c.distance_m;
  bool moved_in_early = false;
  for (int k = 1; k <= 120; ++k) {
    const double t = start + k / 30.0;
    const ChasePose pose = PoseAt(t, Eigen::Vector3d(5.5 - (t - start), 0.0, 1.5), -1.0);
    c = camera.Update(pose);
    EXPECT_GE(c.distance_m - last, -ChaseCamera::kSpeedIn / 30.0 - 1e-12) << "t " << t;
    EXPECT_LE(c.distance_m, camera.ClearDistance(pose)) << "t " << t;
    // The wanted camera is 3 m behind: it would touch the wall (x = 0.2) at p.x = 3.2 + margin.
    if (pose.p_W.x() > 3.2 + ChaseCamera::kNearMargin && c.distance_m < wanted)
      moved_in_early = true;
    last = c.distance_m;
  }
  EXPECT_TRUE(moved_in_early);
}

TEST(ChaseCameraTest, WithoutOcclusionHandlingItStaysAtTheWantedPlacement) {
  const auto dir = test::TempDir("chase_camera_off");
  const std::string world = test::WriteFile(
      dir / "wall.xml", test::WorldXml("<geom type=\"box\" pos=\"0 0 2\" size=\"0.2 10 2\"/>"));
  Simulator sim(test::ScenarioWithWorld(world));
  ChaseCamera camera(sim, kDistance, kHeight, /*occlusion=*/false);
  EXPECT_EQ(camera.Update(PoseAt(0.0, Eigen::Vector3d(1.5, 0.0, 1.5))).distance_m,
            std::hypot(kDistance, kHeight));
}

}  // namespace
}  // namespace quadloop::sim
