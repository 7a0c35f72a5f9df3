#include "sim/core/drag.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadloop::sim {
namespace {

DragConfig TestConfig() {
  DragConfig c;
  c.rotor_drag_xy = 0.4;
  c.rotor_drag_z = 0.1;
  c.body_drag_quadratic = 0.025;
  return c;
}

// A 5 m/s wind along +x on a level vehicle held still: v_rel = -5 x, so
// F = (d_xy * 5 + c * 25) x = (2.0 + 0.625) N along +x (pushed downwind).
TEST(DragForce, LevelVehicleInFiveMpsWind) {
  const DragConfig c = TestConfig();
  const Eigen::Vector3d v_air(5.0, 0.0, 0.0), v_vehicle = Eigen::Vector3d::Zero();
  const Eigen::Vector3d f = DragForce_W(Eigen::Matrix3d::Identity(), v_vehicle - v_air, c);
  EXPECT_NEAR(f.x(), 2.625, 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
  EXPECT_NEAR(f.z(), 0.0, 1e-12);
  // Vertical wind: rotor-axis coefficient.
  const Eigen::Vector3d fz =
      DragForce_W(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -5.0), c);
  EXPECT_NEAR(fz.z(), 0.1 * 5.0 + 0.025 * 25.0, 1e-12);
  // Yaw does not change a level vehicle's drag (d_x = d_y).
  const Eigen::Matrix3d yawed = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(DragForce_W(yawed, v_vehicle - v_air, c).isApprox(f, 1e-12));
}

// Pitched by 30 deg about body y: the wind splits into body x and body z parts, each with its
// own coefficient; the quadratic term stays along the relative air velocity.
TEST(DragForce, TiltedVehicleInFiveMpsWind) {
  const DragConfig c = TestConfig();
  const double theta = 30.0 * M_PI / 180.0;
  const Eigen::Matrix3d R_WB =
      Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d v_rel(-5.0, 0.0, 0.0);
  // Body axes in world: x_B = (cos, 0, -sin), z_B = (sin, 0, cos).
  const Eigen::Vector3d x_B(std::cos(theta), 0.0, -std::sin(theta));
  const Eigen::Vector3d z_B(std::sin(theta), 0.0, std::cos(theta));
  const double vx_B = v_rel.dot(x_B), vz_B = v_rel.dot(z_B);  // -4.330, -2.5
  const Eigen::Vector3d expected =
      -0.4 * vx_B * x_B - 0.1 * vz_B * z_B + 0.025 * 5.0 * 5.0 * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d f = DragForce_W(R_WB, v_rel, c);
  EXPECT_TRUE(f.isApprox(expected, 1e-12)) << f.transpose() << " vs " << expected.transpose();
  // Hand numbers: x = 0.4*4.330*0.866 + 0.1*2.5*0.5 + 0.625 = 1.5 + 0.125 + 0.625 = 2.25,
  // z = -0.4*4.330*0.5 + 0.1*2.5*0.866 = -0.8660 + 0.2165 = -0.6495.
  EXPECT_NEAR(f.x(), 2.25, 1e-9);
  EXPECT_NEAR(f.z(), -0.649519, 1e-6);
  // Drag always opposes the relative velocity (dissipative).
  EXPECT_LT(f.dot(v_rel), 0.0);
}

TEST(DragForce, ZeroRelativeVelocityGivesZeroForce) {
  EXPECT_EQ(DragForce_W(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), TestConfig()),
            Eigen::Vector3d::Zero());
}

TEST(DragConfig, ValidateAndKeys) {
  DragConfig c;
  EXPECT_NO_THROW(c.Validate());
  c.rotor_drag_xy = -0.1;
  try {
    c.Validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "rotor_drag_xy: -0.1: allowed >= 0");
  }
  c = DragConfig{};
  c.body_drag_quadratic = NAN;
  EXPECT_THROW(c.Validate(), std::invalid_argument);

  struct Recorder {
    std::vector<std::string> keys;
    void Visit(const char* k, double*, const config::Param& = {}) { keys.emplace_back(k); }
  } r;
  DragConfig d;
  d.Serialize(&r);
  EXPECT_EQ(r.keys,
            (std::vector<std::string>{"rotor_drag_xy", "rotor_drag_z", "body_drag_quadratic"}));
}

}  // namespace
}  // namespace quadloop::sim
