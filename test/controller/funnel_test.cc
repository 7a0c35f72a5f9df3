// Funnel bounds vs brute-force simulation of the error dynamics under worst-case disturbances.
#include "controller/funnel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

namespace quadloop::controller {
namespace {

// Integrates e'' + kd e' + kp e = w(t) (optionally with the control through a first-order lag)
// from rest (or from e' = initial_rate: the impulse response) with RK4 at step dt, returning e at
// every step.
std::vector<double> Simulate(double kp, double kd, double lag_s, double t_end, double dt,
                             const std::function<double(double)>& w, double initial_rate = 0.0) {
  std::vector<double> e;
  e.reserve(static_cast<std::size_t>(t_end / dt) + 2);
  // x = [e, e', u]; without lag u = kp e + kd e' instantly.
  Eigen::Vector3d x(0.0, initial_rate, 0.0);
  const auto deriv = [&](const Eigen::Vector3d& s, double t) {
    const double u = lag_s > 0.0 ? s[2] : kp * s[0] + kd * s[1];
    const double u_dot = lag_s > 0.0 ? (kp * s[0] + kd * s[1] - s[2]) / lag_s : 0.0;
    return Eigen::Vector3d(s[1], w(t) - u, u_dot);
  };
  e.push_back(0.0);
  for (double t = 0.0; t < t_end; t += dt) {
    const Eigen::Vector3d k1 = deriv(x, t);
    const Eigen::Vector3d k2 = deriv(x + 0.5 * dt * k1, t + 0.5 * dt);
    const Eigen::Vector3d k3 = deriv(x + 0.5 * dt * k2, t + 0.5 * dt);
    const Eigen::Vector3d k4 = deriv(x + dt * k3, t + dt);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    e.push_back(x[0]);
  }
  return e;
}

struct Gains {
  double kp, kd;
};
// Over-, critically and under-damped (zeta 0.7, 0.4, 0.15) loops, plus the default x/z gains.
const Gains kCases[] = {{25, 10}, {30, 11}, {16, 12}, {16, 8}, {16, 5.6}, {16, 3.2}, {9, 0.9}};

TEST(FunnelTest, AnalyticMatchesKnownValues) {
  EXPECT_DOUBLE_EQ(ImpulseL1Norm(16, 8), 1.0 / 16);   // critical
  EXPECT_DOUBLE_EQ(ImpulseL1Norm(16, 20), 1.0 / 16);  // over-damped
  EXPECT_TRUE(std::isinf(ImpulseL1Norm(16, 0)));
  EXPECT_GT(ImpulseL1Norm(16, 4), 1.0 / 16);
  EXPECT_THROW(ImpulseL1Norm(0, 1), std::invalid_argument);
  EXPECT_THROW(ImpulseL1Norm(1, -1), std::invalid_argument);
}

// ||h||_1 by brute force: the impulse response integrated with a tiny step.
TEST(FunnelTest, AnalyticMatchesNumericalL1Norm) {
  for (const Gains& g : kCases) {
    const double dt = 1e-4;
    // Impulse = unit initial velocity.
    const std::vector<double> h = Simulate(
        g.kp, g.kd, 0.0, 40.0 / (0.5 * g.kd) + 10.0, dt, [](double) { return 0.0; }, 1.0);
    double l1 = 0.0;
    for (double v : h) l1 += std::abs(v) * dt;
    EXPECT_NEAR(l1, ImpulseL1Norm(g.kp, g.kd), 2e-3 * ImpulseL1Norm(g.kp, g.kd))
        << g.kp << " " << g.kd;
  }
}

// The worst-case bang-bang disturbance w(s) = w_max sign(h(T - s)) drives e(T) to the bound (tight
// within 1 %), and no disturbance of that size, bang-bang or random, ever exceeds it.
TEST(FunnelTest, BoundIsTightAndNeverExceeded) {
  const double w_max = 2.0;
  std::mt19937_64 rng(17);
  for (const Gains& g : kCases) {
    const Eigen::Vector3d bound = Eigen::Vector3d::Constant(w_max * ImpulseL1Norm(g.kp, g.kd));
    const double sigma = 0.5 * g.kd;
    const double omega_sq = g.kp - sigma * sigma;
    const auto h = [&](double t) {
      if (t < 0) return 0.0;
      if (omega_sq > 1e-12) {
        const double wd = std::sqrt(omega_sq);
        return std::exp(-sigma * t) * std::sin(wd * t) / wd;
      }
      if (omega_sq > -1e-12) return t * std::exp(-sigma * t);
      const double r = std::sqrt(-omega_sq);
      return (std::exp((-sigma + r) * t) - std::exp((-sigma - r) * t)) / (2 * r);
    };
    const double t_end = 30.0 / sigma + 2.0;
    const double dt = 2e-4;
    const std::vector<double> worst = Simulate(
        g.kp, g.kd, 0.0, t_end, dt, [&](double s) { return h(t_end - s) >= 0.0 ? w_max : -w_max; });
    double worst_max = 0.0;
    for (double v : worst) worst_max = std::max(worst_max, std::abs(v));
    EXPECT_LE(worst_max, bound[0] * (1.0 + 1e-6)) << g.kp << " " << g.kd;
    EXPECT_GE(std::abs(worst.back()), 0.99 * bound[0]) << g.kp << " " << g.kd;

    // Random telegraph disturbances with switching rates around the loop's natural frequency.
    for (int trial = 0; trial < 20; ++trial) {
      std::exponential_distribution<double> gap(std::sqrt(g.kp) * (0.2 + 0.2 * trial));
      std::vector<double> switches;
      for (double t = gap(rng); t < 10.0; t += gap(rng)) switches.push_back(t);
      const std::vector<double> e = Simulate(g.kp, g.kd, 0.0, 10.0, 1e-3, [&](double s) {
        const auto n = std::upper_bound(switches.begin(), switches.end(), s) - switches.begin();
        return n % 2 == 0 ? w_max : -w_max;
      });
      for (double v : e) ASSERT_LE(std::abs(v), bound[0] * (1.0 + 1e-6));
    }
  }
}

// The worst-case funnel of the full linear loop: the bang-bang disturbance along x built from
// its impulse response attains w_max ||h_xx||_1 (within 1 %), which the wind term (the
// envelope over the axes) bounds within 10 %; no disturbance of that size plus reference steps
// of the assumed size and spacing exceeds the bound.
// The simulator's rotor lag is asymmetric (faster up than down): the bound must hold for either,
// so over several lags it is the larger single-lag bound, whatever their order (issue 16: the
// smaller one passed every other test).
TEST(FunnelTest, WorstCaseFunnelOverRotorLagsIsTheLargestSingleLagBound) {
  const LinearLoopParams params = LinearLoopParamsFrom(ControllerConfig{}, 9.81, 0.025);
  WorstCaseInputs in;
  in.w_max_mps2 = 1.5;
  in.ref_step_mps2 = 2.0;
  in.steps_per_window = 2;
  in.window_s = 1.0 / 3.0;
  in.ref_axes = Eigen::Vector3d(1, 0, 0);
  const WorstCaseFunnel fast = ComputeWorstCaseFunnel(params, in, {0.0125});
  const WorstCaseFunnel slow = ComputeWorstCaseFunnel(params, in, {0.025});
  ASSERT_NE(fast.radius_m, slow.radius_m);
  const WorstCaseFunnel& larger = fast.radius_m > slow.radius_m ? fast : slow;
  for (const std::vector<double>& taus :
       {std::vector<double>{0.0125, 0.025}, std::vector<double>{0.025, 0.0125}}) {
    const WorstCaseFunnel both = ComputeWorstCaseFunnel(params, in, taus);
    EXPECT_EQ(both.radius_m, larger.radius_m);
    EXPECT_EQ(both.rotor_tau_s, larger.rotor_tau_s);
  }
}

TEST(FunnelTest, WorstCaseFunnelIsTightAndNeverExceeded) {
  const LinearLoopParams params = LinearLoopParamsFrom(ControllerConfig{}, 9.81, 0.025);
  WorstCaseInputs in;
  in.w_max_mps2 = 1.5;
  in.ref_step_mps2 = 2.0;
  in.steps_per_window = 2;
  in.window_s = 1.0 / 3.0;
  in.ref_axes = Eigen::Vector3d(1, 0, 0);
  const WorstCaseFunnel f = ComputeWorstCaseFunnel(params, in, {0.025});
  ASSERT_TRUE(std::isfinite(f.radius_m));
  EXPECT_NEAR(f.radius_m, f.wind_term_m + f.ref_step_term_m, 1e-12);
  const LinearLoop loop = MakeLinearLoop(params);
  const double dt = 1e-3;
  Eigen::MatrixXd B(kLinearLoopStates, 2);
  B << loop.B_w.col(0), loop.B_a.col(0);
  const Discretised d = Discretise(loop.A, B, dt);
  // Impulse response of x, sampled.
  const int steps = 8000;
  std::vector<double> h(steps);
  Eigen::VectorXd x = loop.B_w.col(0);
  for (int k = 0; k < steps; ++k) {
    h[k] = (loop.C * x)(0);
    x = d.Phi * x;
  }
  const auto fly = [&](const std::function<double(int)>& w, const std::function<double(int)>& a) {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(kLinearLoopStates);
    double peak = 0.0, last = 0.0;
    for (int k = 0; k < steps; ++k) {
      s = d.Phi * s + d.Gamma * Eigen::Vector2d(w(k), a(k));
      last = (loop.C * s)(0);
      peak = std::max(peak, std::abs(last));
    }
    return std::make_pair(peak, last);
  };
  const auto zero = [](int) { return 0.0; };
  // w(s) = w_max sign(h(T - s)) at T = the end.
  const auto worst = fly(
      [&](int k) { return h[steps - 1 - k] >= 0.0 ? in.w_max_mps2 : -1.0 * in.w_max_mps2; }, zero);
  const double x_term = in.w_max_mps2 * f.gains.impulse_l1_axis.x();
  EXPECT_GE(std::abs(worst.second), 0.99 * x_term);
  EXPECT_LE(worst.first, f.wind_term_m);
  EXPECT_LE(f.wind_term_m, 1.1 * in.w_max_mps2 * f.gains.impulse_l1_axis.maxCoeff());
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    // Telegraph disturbance and steps of +-2 m/s^2 jumps, two per window at random places.
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> w(steps), a(steps);
    double level = in.w_max_mps2, acc = 0.0;
    const int window = static_cast<int>(in.window_s / dt);
    std::vector<int> jumps;
    for (int start = 0; start < steps; start += window) {
      const int j1 = start + static_cast<int>(unit(rng) * window);
      const int j2 = start + static_cast<int>(unit(rng) * window);
      jumps.push_back(std::min(j1, j2));
      jumps.push_back(std::max(j1, j2));
    }
    size_t next = 0;
    const double rate = (0.5 + trial) * dt * 2.0;
    for (int k = 0; k < steps; ++k) {
      if (unit(rng) < rate) level = -level;
      while (next < jumps.size() && jumps[next] <= k) {
        acc = acc >= 0.0 ? acc - in.ref_step_mps2 * unit(rng) : acc + in.ref_step_mps2 * unit(rng);
        ++next;
      }
      w[k] = level;
      a[k] = acc;
    }
    const auto run = fly([&](int k) { return w[k]; }, [&](int k) { return a[k]; });
    ASSERT_LE(run.first, f.radius_m) << trial;
  }
  // Of two rotor lags, the larger bound.
  const WorstCaseFunnel up = ComputeWorstCaseFunnel(params, in, {0.0125});
  const WorstCaseFunnel both = ComputeWorstCaseFunnel(params, in, {0.0125, 0.025});
  EXPECT_EQ(both.radius_m, std::max(up.radius_m, f.radius_m));
  in.w_max_mps2 = -1.0;
  EXPECT_THROW(ComputeWorstCaseFunnel(params, in, {0.025}), std::invalid_argument);
}

}  // namespace
}  // namespace quadloop::controller
