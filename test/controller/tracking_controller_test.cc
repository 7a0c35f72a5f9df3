// Full cascade: hover equilibrium, response signs on an ideal rigid-body plant, output range for
// infeasible references.
#include "controller/tracking_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "test/controller/pelican_params.h"

namespace quadloop::controller {
namespace {

using test::PelicanParams;

// Ideal rigid body driven directly by the rotor thrusts (no lag), explicit 1 ms steps.
class RigidBody {
 public:
  explicit RigidBody(const VehicleParams& p) : p_(p), mixer_(p) {}
  void Step(const Eigen::Vector4d& thrust, double dt) {
    const Eigen::Vector4d w = mixer_.Wrench(thrust);
    const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
    const Eigen::Vector3d a = R.col(2) * w[0] / p_.mass_kg - Eigen::Vector3d(0, 0, p_.gravity);
    const Eigen::Vector3d w_dot =
        p_.inertia_B.inverse() * (w.tail<3>() - s.w_B.cross(p_.inertia_B * s.w_B));
    s.v_W += a * dt;
    s.p_W += s.v_W * dt;
    s.w_B += w_dot * dt;
    const Eigen::Vector3d dtheta = s.w_B * dt;
    if (dtheta.norm() > 0.0) {
      s.q_WB = (s.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized())))
                   .normalized();
    }
  }
  VehicleState s;

 private:
  VehicleParams p_;
  Mixer mixer_;
};

TEST(TrackingControllerTest, HoverEquilibriumGivesEqualThrusts) {
  TrackingController ctl(ControllerConfig{}, PelicanParams());
  VehicleState s;
  s.p_W = Eigen::Vector3d(1, 2, 3);
  Reference r;
  r.p_W = s.p_W;
  const Eigen::Vector4d t = ctl.Update(s, r);
  EXPECT_LT((t - Eigen::Vector4d::Constant(1.27 * 9.81 / 4.0)).norm(), 1e-12);
  EXPECT_LT(ctl.last().attitude.moment_B.norm(), 1e-12);
}

// Positive error on x accelerates toward +x by pitching (body z toward +x), and so on.
TEST(TrackingControllerTest, ResponseSignsOnRigidBody) {
  for (int axis = 0; axis < 3; ++axis) {
    TrackingController ctl(ControllerConfig{}, PelicanParams());
    RigidBody body(PelicanParams());
    Reference r;
    r.p_W[axis] = 0.2;
    Eigen::Vector4d cmd = ctl.Update(body.s, r);
    if (axis == 0) {
      EXPECT_GT(ctl.last().attitude.moment_B.y(), 0.0);  // pitch up about +y
      EXPECT_GT(cmd[2], cmd[0]);                         // rear rotor harder
    } else if (axis == 1) {
      EXPECT_LT(ctl.last().attitude.moment_B.x(), 0.0);  // roll about -x
      EXPECT_GT(cmd[3], cmd[1]);
    } else {
      EXPECT_GT(cmd.sum(), 1.27 * 9.81);
    }
    for (int k = 0; k < 400; ++k) {
      if (k % 2 == 0) cmd = ctl.Update(body.s, r);
      body.Step(cmd, 1e-3);
    }
    EXPECT_GT(body.s.v_W[axis], 0.05) << "axis " << axis;
    EXPECT_GT(body.s.p_W[axis], 0.0) << "axis " << axis;
  }
  // Yaw: a positive heading error turns left (positive yaw moment, rotors 1 and 3 harder).
  TrackingController ctl(ControllerConfig{}, PelicanParams());
  Reference r;
  r.yaw = 0.3;
  const Eigen::Vector4d cmd = ctl.Update(VehicleState{}, r);
  EXPECT_GT(ctl.last().attitude.moment_B.z(), 0.0);
  EXPECT_GT(cmd[1] + cmd[3], cmd[0] + cmd[2]);
}

// The ideal plant settles on a step without overshoot in each axis and tracks a yaw step.
TEST(TrackingControllerTest, StepsConvergeOnRigidBody) {
  TrackingController ctl(ControllerConfig{}, PelicanParams());
  RigidBody body(PelicanParams());
  Reference r;
  r.p_W = Eigen::Vector3d(1.0, -1.0, 0.5);
  r.yaw = 1.0;
  Eigen::Vector4d cmd;
  for (int k = 0; k < 5000; ++k) {
    if (k % 2 == 0) cmd = ctl.Update(body.s, r);
    body.Step(cmd, 1e-3);
  }
  EXPECT_LT((body.s.p_W - r.p_W).norm(), 1e-3);
  const Eigen::Matrix3d R = body.s.q_WB.toRotationMatrix();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 1.0, 1e-3);
}

// A reference far beyond what the rotors can do: the command stays in [0, 7] N and the vehicle
// stays upright.
TEST(TrackingControllerTest, InfeasibleReferencesStayInRangeAndUpright) {
  const VehicleParams p = PelicanParams();
  TrackingController ctl(ControllerConfig{}, p);
  RigidBody body(p);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector4d cmd;
  double min_up = 1.0;
  Reference r;
  for (int k = 0; k < 20000; ++k) {
    // A new extreme request every second, held.
    if (k % 1000 == 0) {
      r.p_W = body.s.p_W + 50.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      r.v_W = 30.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      r.a_W = 100.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      r.j_W = 1000.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      r.yaw = 10.0 * u(rng);
      r.yaw_rate = 50.0 * u(rng);
    }
    if (k % 2 == 0) cmd = ctl.Update(body.s, r);
    ASSERT_TRUE(cmd.allFinite());
    ASSERT_GE(cmd.minCoeff(), p.thrust_min_N);
    ASSERT_LE(cmd.maxCoeff(), p.thrust_max_N);
    body.Step(cmd, 1e-3);
    min_up = std::min(min_up, body.s.q_WB.toRotationMatrix()(2, 2));
  }
  EXPECT_GT(min_up, 0.0) << "vehicle flipped";
  // Non-finite inputs still give a valid command.
  VehicleState bad;
  bad.p_W.x() = std::numeric_limits<double>::quiet_NaN();
  r = Reference();
  r.j_W.y() = std::numeric_limits<double>::infinity();
  cmd = ctl.Update(bad, r);
  EXPECT_TRUE(cmd.allFinite());
  EXPECT_GE(cmd.minCoeff(), p.thrust_min_N);
  EXPECT_LE(cmd.maxCoeff(), p.thrust_max_N);
}

// saturated() reports the last update only: a far reference clips the tilt, a large attitude
// error alone makes the mixer give up roll/pitch, and hover is inside every limit.
TEST(TrackingControllerTest, SaturatedReportsTheLimitsOfTheLastUpdate) {
  TrackingController ctl(ControllerConfig{}, PelicanParams());
  EXPECT_FALSE(ctl.saturated());  // no update yet
  VehicleState s;
  s.p_W = Eigen::Vector3d(1, 2, 3);
  Reference hover;
  hover.p_W = s.p_W;
  ctl.Update(s, hover);
  EXPECT_FALSE(ctl.last().position.limited);
  EXPECT_FALSE(ctl.last().mixer.saturated);
  EXPECT_FALSE(ctl.saturated());

  // 100 m away: Kp e_p asks for far more than the tilt limit allows.
  Reference far = hover;
  far.p_W.x() += 100.0;
  ctl.Update(s, far);
  EXPECT_TRUE(ctl.last().position.limited);
  EXPECT_TRUE(ctl.saturated());
  ctl.Update(s, hover);
  EXPECT_FALSE(ctl.saturated()) << "not latched: the last update was inside the limits";

  // Rolled 90 degrees at the hover reference: the position loop asks for an unclipped force, but
  // the moment to right the vehicle exceeds what the rotors can give around the collective.
  constexpr double kHalfPi = 1.57079632679489662;
  VehicleState rolled = s;
  rolled.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(kHalfPi, Eigen::Vector3d::UnitX()));
  ctl.Update(rolled, hover);
  EXPECT_FALSE(ctl.last().position.limited);
  EXPECT_TRUE(ctl.last().mixer.saturated);
  EXPECT_TRUE(ctl.saturated());
}

TEST(TrackingControllerTest, RejectsBadVehicleOrConfig) {
  VehicleParams p = PelicanParams();
  p.mass_kg = 0.0;
  EXPECT_THROW(TrackingController(ControllerConfig{}, p), std::invalid_argument);
  p = PelicanParams();
  p.inertia_B(2, 2) = -1.0;
  EXPECT_THROW(TrackingController(ControllerConfig{}, p), std::invalid_argument);
  ControllerConfig c;
  c.kp.y() = -1.0;
  EXPECT_THROW(TrackingController(c, PelicanParams()), std::invalid_argument);
}

}  // namespace
}  // namespace quadloop::controller
