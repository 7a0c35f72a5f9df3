// The linearised cascade (controller/linear_model.h) against the analytic ideal loop, the
// Lyapunov solver against a known solution, and the model against the real nonlinear
// TrackingController flying a rigid body with rotor lag at its 500 Hz rate.
#include "controller/linear_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "controller/funnel.h"
#include "controller/mixer.h"
#include "controller/tracking_controller.h"
#include "test/controller/pelican_params.h"

namespace quadloop::controller {
namespace {

LinearLoopParams DefaultParams(double tau = 0.025) {
  return LinearLoopParamsFrom(ControllerConfig{}, 9.81, tau);
}

// As the attitude loop and the rotors get faster than the position loop, the numerical L1 norm
// of the full model tends to the analytic one of e'' + kd e' + kp e = w (damped and under-damped
// gains), linearly in their time scale (damped loops whose h stays >= 0 have the DC gain 1/kp
// exactly); the reference-step error vanishes likewise (the
// feed-forward cancels a step the inner loops follow at once).
TEST(LinearModelTest, FastInnerLoopsGiveTheIdealPdL1Norm) {
  for (const auto& [kp, kd] :
       std::vector<std::pair<double, double>>{{25, 10}, {30, 11}, {16, 3.2}}) {
    const double ideal = ImpulseL1Norm(kp, kd);
    // Inner loops at omega = 100 rad/s and 400 rad/s (critically damped), rotor lag 1/omega.
    ErrorGains g[2];
    for (int k = 0; k < 2; ++k) {
      const double omega = k == 0 ? 100.0 : 400.0;
      LinearLoopParams p = DefaultParams(0.1 / omega);
      p.kp = Eigen::Vector3d(kp, kp, kp);
      p.kd = Eigen::Vector3d(kd, kd, kd);
      p.k_R = Eigen::Vector2d::Constant(omega * omega);
      p.k_w = Eigen::Vector2d::Constant(2.0 * omega);
      g[k] = ComputeErrorGains(MakeLinearLoop(p), Eigen::Vector3d(1, 1, 1), 0.5, 2e-5);
    }
    for (int i = 0; i < 3; ++i) {
      const double slow = std::abs(g[0].impulse_l1_axis[i] - ideal);
      const double fast = std::abs(g[1].impulse_l1_axis[i] - ideal);
      EXPECT_LT(fast, 0.02 * ideal) << kp << " " << kd << " axis " << i;
      // (Damped loops keep h >= 0 with these lags, so their L1 norm is the DC gain 1/kp.)
      EXPECT_LT(fast, slow / 3.0 + 1e-5 * ideal) << kp << " " << kd << " axis " << i;
      EXPECT_GT(g[0].step_peak_axis[i], 3.0 * g[1].step_peak_axis[i]) << kp << " axis " << i;
    }
    // Equal gains on all axes: the envelope over the axes is the axis norm.
    EXPECT_NEAR(g[1].impulse_l1, g[1].impulse_l1_axis.maxCoeff(), 0.02 * ideal);
  }
}

// The real inner loops lower the damping: the L1 gain grows (not monotonically in the rotor lag:
// 0.0125 s gives the larger gain on x than 0.025 s at the default gains).
TEST(LinearModelTest, InnerLoopsRaiseTheL1Gain) {
  const double ideal = ImpulseL1Norm(25, 10);
  const ErrorGains up =
      ComputeErrorGains(MakeLinearLoop(DefaultParams(0.0125)), Eigen::Vector3d(1, 1, 0), 1.0 / 3.0);
  const ErrorGains down =
      ComputeErrorGains(MakeLinearLoop(DefaultParams(0.025)), Eigen::Vector3d(1, 1, 0), 1.0 / 3.0);
  EXPECT_GT(up.impulse_l1_axis.x(), 1.2 * ideal);
  EXPECT_GT(down.impulse_l1_axis.x(), 1.2 * ideal);
  EXPECT_GT(down.step_window_sum, 0.0);
  // Decoupled axes: the envelope is the largest axis gain at least.
  EXPECT_GE(down.impulse_l1 * (1 + 1e-9), down.impulse_l1_axis.maxCoeff());
  EXPECT_LE(down.impulse_l1, down.impulse_l1_axis.sum());
  // A loop whose attitude gain is far too low for its position gains is unstable: no bound.
  LinearLoopParams bad = DefaultParams();
  bad.k_R = Eigen::Vector2d(3, 3);
  bad.k_w = Eigen::Vector2d(0.1, 0.1);
  EXPECT_TRUE(
      std::isinf(ComputeErrorGains(MakeLinearLoop(bad), Eigen::Vector3d(1, 1, 0), 0.3).impulse_l1));
}

// The remembered gains are the computed ones, bit for bit, whichever loop is asked first and
// however often; a loop that differs in one input (rotor lag, window, axes) is not confused with
// a remembered one.
TEST(LinearModelTest, MemoisedGainsEqualTheComputedOnes) {
  const auto same = [](const ErrorGains& a, const ErrorGains& b) {
    return a.impulse_l1 == b.impulse_l1 && a.step_window_sum == b.step_window_sum &&
           a.impulse_l1_axis == b.impulse_l1_axis && a.step_peak_axis == b.step_peak_axis;
  };
  const Eigen::Vector3d xy(1, 1, 0);
  const LinearLoop up = MakeLinearLoop(DefaultParams(0.0125));
  const LinearLoop down = MakeLinearLoop(DefaultParams(0.025));
  const ErrorGains up_direct = ComputeErrorGains(up, xy, 1.0 / 3.0, 1e-3);
  const ErrorGains down_direct = ComputeErrorGains(down, xy, 1.0 / 3.0, 1e-3);
  const ErrorGains down_window = ComputeErrorGains(down, xy, 0.5, 1e-3);
  const ErrorGains down_xyz = ComputeErrorGains(down, Eigen::Vector3d(1, 1, 1), 1.0 / 3.0, 1e-3);
  ASSERT_FALSE(same(up_direct, down_direct));
  ASSERT_FALSE(same(down_direct, down_window));
  ASSERT_FALSE(same(down_direct, down_xyz));
  for (int round = 0; round < 2; ++round) {
    EXPECT_TRUE(same(ComputeErrorGainsMemo(down, xy, 1.0 / 3.0, 1e-3), down_direct));
    EXPECT_TRUE(same(ComputeErrorGainsMemo(up, xy, 1.0 / 3.0, 1e-3), up_direct));
    EXPECT_TRUE(same(ComputeErrorGainsMemo(down, xy, 0.5, 1e-3), down_window));
    EXPECT_TRUE(
        same(ComputeErrorGainsMemo(down, Eigen::Vector3d(1, 1, 1), 1.0 / 3.0, 1e-3), down_xyz));
  }
}

// x'' + c x' + k x = noise of intensity q: P = diag(q / (2 c k), q / (2 c)).
TEST(LinearModelTest, LyapunovMatchesTheOscillatorSolution) {
  const double k = 4.0, c = 1.5, q = 3.0;
  Eigen::MatrixXd A(2, 2), Q = Eigen::MatrixXd::Zero(2, 2);
  A << 0, 1, -k, -c;
  Q(1, 1) = q;
  const Eigen::MatrixXd P = SolveLyapunov(A, Q);
  EXPECT_NEAR(P(0, 0), q / (2 * c * k), 1e-12);
  EXPECT_NEAR(P(1, 1), q / (2 * c), 1e-12);
  EXPECT_NEAR(P(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(P(1, 0), 0.0, 1e-12);
  // A non-symmetric 3 x 3 case: the residual vanishes.
  Eigen::MatrixXd A3(3, 3), Q3(3, 3);
  A3 << -1, 2, 0, -3, -2, 1, 0.5, 0, -4;
  Q3 << 2, 0.3, 0, 0.3, 1, 0.1, 0, 0.1, 0.5;
  const Eigen::MatrixXd P3 = SolveLyapunov(A3, Q3);
  EXPECT_LT((A3 * P3 + P3 * A3.transpose() + Q3).norm(), 1e-12);
  A(1, 1) = 0.5;  // unstable
  EXPECT_THROW(SolveLyapunov(A, Q), std::invalid_argument);
}

// A constant disturbance leaves e = -w / kp (PD with feed-forward, any inner loop); no noise
// means no spread and a radius of |bias|.
TEST(LinearModelTest, BiasOfAConstantDisturbance) {
  LinearLoopParams p = DefaultParams();
  p.drag_damping = 0.3 * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d w(1.0, -2.0, 0.5);
  const StatisticalFunnel f = PredictStatisticalFunnel(
      MakeLinearLoop(p),
      ShapingFilter{Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 0), Eigen::MatrixXd(3, 0)}, w);
  EXPECT_NEAR(f.bias_m.x(), -1.0 / 25, 1e-12);
  EXPECT_NEAR(f.bias_m.y(), 2.0 / 25, 1e-12);
  EXPECT_NEAR(f.bias_m.z(), -0.5 / 30, 1e-12);
  EXPECT_DOUBLE_EQ(f.sigma_m.norm(), 0.0);
  EXPECT_NEAR(f.radius_3sigma_m, f.bias_m.norm(), 1e-12);
}

// A first-order Gauss-Markov disturbance (w' = -w/T + sqrt(2/T) s xi) into the full linear loop:
// the Lyapunov standard deviation of e against a seeded simulation of the same system.
TEST(LinearModelTest, StationaryVarianceMatchesASimulation) {
  const LinearLoop loop = MakeLinearLoop(DefaultParams());
  const double T = 0.3, s = 1.0;
  ShapingFilter f{Eigen::MatrixXd::Identity(3, 3) * (-1.0 / T),
                  Eigen::MatrixXd::Identity(3, 3) * (std::sqrt(2.0 / T) * s),
                  Eigen::MatrixXd::Identity(3, 3)};
  const StatisticalFunnel pred = PredictStatisticalFunnel(loop, f, Eigen::Vector3d::Zero());
  // Exact discretisation of the augmented system, 200 s of 1 ms steps, x axis.
  const int n = kLinearLoopStates;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 3, n + 3);
  A.topLeftCorner(n, n) = loop.A;
  A.topRightCorner(n, 3) = loop.B_w;
  A.bottomRightCorner(3, 3) = f.A;
  const double dt = 1e-3;
  const Discretised d = Discretise(A, Eigen::MatrixXd::Zero(n + 3, 1), dt);
  // Noise of the filter over one step (its own exact discretisation, decoupled per axis).
  const double phi = std::exp(-dt / T), g = s * std::sqrt(1.0 - phi * phi);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n + 3);
  double sum2 = 0.0;
  long count = 0;
  for (long k = 0; k < 400000; ++k) {
    // The filter state advances exactly; the loop sees it through Phi (the cross term of the
    // noise inside one step is O(dt^2) and neglected).
    Eigen::VectorXd next = d.Phi * x;
    for (int i = 0; i < 3; ++i) next[n + i] = phi * x[n + i] + g * normal(rng);
    x = next;
    if (k > 5000) {
      sum2 += x[0] * x[0];
      ++count;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / count), pred.sigma_m.x(), 0.05 * pred.sigma_m.x());
}

// P(|e| <= r) = p: exact in 1-D (3 sigma), and against a seeded sample of an anisotropic,
// biased Gaussian.
TEST(LinearModelTest, GaussianNormQuantile) {
  Eigen::Matrix3d c1 = Eigen::Matrix3d::Zero();
  c1(0, 0) = 0.04;
  EXPECT_NEAR(GaussianNormQuantile(Eigen::Vector3d::Zero(), c1, kThreeSigmaProbability), 0.6, 1e-5);
  Eigen::Matrix3d c;
  c << 0.04, 0.01, 0.0, 0.01, 0.02, 0.0, 0.0, 0.0, 0.001;
  const Eigen::Vector3d mean(0.1, -0.05, 0.0);
  const double r = GaussianNormQuantile(mean, c, kThreeSigmaProbability);
  const Eigen::Matrix3d l = c.llt().matrixL();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  std::vector<double> norms;
  for (int k = 0; k < 1000000; ++k) {
    norms.push_back((mean + l * Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).norm());
  }
  std::sort(norms.begin(), norms.end());
  EXPECT_NEAR(r, norms[static_cast<size_t>(kThreeSigmaProbability * norms.size())], 0.01 * r);
}

// Rigid body + rotor lag + the real TrackingController at 500 Hz (physics 1 kHz) against the
// linear model, small amplitudes: (a) a disturbance acceleration step on x, (b) a reference
// acceleration step on y, (c) a vertical disturbance step.
class RigidBody {
 public:
  RigidBody(const VehicleParams& v, double tau) : v_(v), tau_(tau), mixer_(v) {
    thrust_.setConstant(v.mass_kg * v.gravity / 4.0);
    command_ = thrust_;
  }
  void Command(const Eigen::Vector4d& t) { command_ = t; }
  void Step(double dt, const Eigen::Vector3d& w_accel) {
    thrust_ += (command_ - thrust_) * (1.0 - std::exp(-dt / tau_));
    const Eigen::Vector4d wrench = mixer_.Wrench(thrust_);
    const Eigen::Matrix3d R = s_.q_WB.toRotationMatrix();
    const Eigen::Vector3d acc =
        R.col(2) * wrench[0] / v_.mass_kg - Eigen::Vector3d(0, 0, v_.gravity) + w_accel;
    const Eigen::Vector3d wdot =
        v_.inertia_B.inverse() * (wrench.tail<3>() - s_.w_B.cross(v_.inertia_B * s_.w_B));
    // Semi-implicit Euler, as MuJoCo's default integrator.
    s_.v_W += acc * dt;
    s_.p_W += s_.v_W * dt;
    s_.w_B += wdot * dt;
    const Eigen::Vector3d dtheta = s_.w_B * dt;
    if (dtheta.norm() > 0) {
      s_.q_WB =
          (s_.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized())))
              .normalized();
    }
  }
  const VehicleState& state() const { return s_; }

 private:
  VehicleParams v_;
  double tau_;
  Mixer mixer_;
  VehicleState s_;
  Eigen::Vector4d thrust_, command_;
};

struct Responses {
  std::vector<Eigen::Vector3d> nonlinear, linear;
};

Responses Fly(const Eigen::Vector3d& w_step, const Eigen::Vector3d& a_step, double tau) {
  const VehicleParams v = test::PelicanParams();
  const ControllerConfig config;
  TrackingController ctrl(config, v);
  RigidBody body(v, tau);
  const LinearLoop loop = MakeLinearLoop(LinearLoopParamsFrom(config, v.gravity, tau));
  Eigen::MatrixXd B(kLinearLoopStates, 6);
  B << loop.B_w, loop.B_a;
  const double dt = 1e-3;
  const Discretised d = Discretise(loop.A, B, dt);
  Eigen::VectorXd u(6);
  u << w_step, a_step;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kLinearLoopStates);
  Reference ref;
  Responses r;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    ref.a_W = a_step;
    ref.v_W = a_step * t;
    ref.p_W = 0.5 * a_step * t * t;
    if (k % 2 == 0) body.Command(ctrl.Update(body.state(), ref));
    r.nonlinear.push_back(ref.p_W - body.state().p_W);
    r.linear.push_back(loop.C * x);
    body.Step(dt, w_step);
    x = d.Phi * x + d.Gamma * u;
  }
  return r;
}

void ExpectClose(const Responses& r, int axis, double rel, const char* what) {
  double peak = 0.0, diff = 0.0, peak_nl = 0.0;
  for (size_t k = 0; k < r.linear.size(); ++k) {
    peak = std::max(peak, std::abs(r.linear[k][axis]));
    peak_nl = std::max(peak_nl, std::abs(r.nonlinear[k][axis]));
    diff = std::max(diff, std::abs(r.linear[k][axis] - r.nonlinear[k][axis]));
  }
  ASSERT_GT(peak, 0.0) << what;
  EXPECT_LT(diff, rel * peak) << what << ": linear peak " << peak << " m, nonlinear peak "
                              << peak_nl << " m, largest difference " << diff << " m";
  std::printf("%s: linear peak %.5f m, nonlinear %.5f m, max difference %.2f %% of the peak\n",
              what, peak, peak_nl, 100.0 * diff / peak);
}

TEST(LinearModelTest, MatchesTheNonlinearControllerAt500Hz) {
  for (double tau : {0.0125, 0.025}) {
    std::printf("rotor lag %.4f s\n", tau);
    ExpectClose(Fly(Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d::Zero(), tau), 0, 0.04,
                "disturbance step x");
    ExpectClose(Fly(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0.2, 0), tau), 1, 0.04,
                "reference acceleration step y");
    ExpectClose(Fly(Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d::Zero(), tau), 2, 0.04,
                "disturbance step z");
  }
}

}  // namespace
}  // namespace quadloop::controller
