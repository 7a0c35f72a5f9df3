// The field-of-view fan of the video overlay (sim/render/flight_video.h FovFan): from the sensor
// out along the first beam, round the arc to the last beam and back, for a planar lidar narrower
// than a full turn; nothing for a full turn or the 3-D lidar.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/render/flight_video.h"
#include "sim/scenario/config.h"
#include "sim/sensors/lidar.h"

namespace quadloop::sim {
namespace {

// A scan at p with beams at the given angles (world, about +z), as Lidar::Scan fills it.
LidarScan ScanAt(const Eigen::Vector3d& p, const std::vector<double>& angles) {
  LidarScan s;
  s.p_WS = p;
  for (double a : angles) {
    LidarBeam b;
    b.angle = a;
    b.dir_W = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    s.beams.push_back(b);
  }
  return s;
}

TEST(FovFanTest, OutlinesTheFieldOfViewOfANarrowPlanarLidar) {
  const ClosedLoop loop(LoadScenario(DefaultConfigPath(), {"lidar.fov_deg=90"}));
  std::vector<double> angles;
  for (int i = 0; i <= 90; ++i) angles.push_back((45.0 + i) * 3.14159265358979323846 / 180.0);
  const Eigen::Vector3d p(1.0, 2.0, 1.6);
  const std::vector<Eigen::Vector3d> fan = FovFan(loop, ScanAt(p, angles));
  ASSERT_EQ(fan.size(), 19u);
  EXPECT_EQ(fan.front(), p);
  EXPECT_EQ(fan.back(), p);
  for (size_t k = 1; k + 1 < fan.size(); ++k) EXPECT_NEAR((fan[k] - p).norm(), 2.5, 1e-12) << k;
  // The arc runs from the first beam (45 degrees) to the last (135 degrees).
  EXPECT_NEAR(fan[1].x() - p.x(), 2.5 * std::cos(0.25 * 3.14159265358979323846), 1e-12);
  EXPECT_NEAR(fan[17].x() - p.x(), -2.5 * std::cos(0.25 * 3.14159265358979323846), 1e-12);
  EXPECT_NEAR(fan[9].y() - p.y(), 2.5, 1e-12);  // the middle one straight along +y
}

TEST(FovFanTest, NoFanForAFullTurnOrThe3DLidar) {
  const LidarScan scan = ScanAt(Eigen::Vector3d::Zero(), {0.0, 1.0, 2.0});
  EXPECT_TRUE(
      FovFan(ClosedLoop(LoadScenario(DefaultConfigPath(), {"lidar.fov_deg=360"})), scan).empty());
  EXPECT_TRUE(
      FovFan(ClosedLoop(LoadScenario(DefaultConfigPath(), {"lidar.model=vlp16"})), scan).empty());
  EXPECT_EQ(FovFan(ClosedLoop(LoadScenario(DefaultConfigPath(), {})), scan).size(), 19u);
}

}  // namespace
}  // namespace quadloop::sim
