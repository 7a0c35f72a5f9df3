// Funnels of the tracking error e = p_ref - p, from the linearised closed loop
// (controller/linear_model.h).
//
// Worst-case bound (WorstCaseFunnel). By superposition, e = H * w + S * da: H the impulse
// response from the disturbance acceleration w to e, S the step response to a step da of the
// reference acceleration. With |w(t)| <= w_max (vector norm) for all t, Minkowski's inequality
// gives |H * w| <= w_max * int_0^inf ||H(t)||_2 dt (spectral norm; for decoupled axes the
// largest axis' |h_ii(t)|), attained by the bang-bang disturbance on a single axis. The
// reference steps: acceleration-controlled lattice primitives jump a_ref at their boundaries
// and at re-plan switches; the attitude loop and the rotor lag cannot follow a step, so each
// leaves an error transient S(t) da (S -> 0: the feed-forward makes the steady error zero). If
// every step has |da| <= da_max and any window of length T holds at most n steps, the steps
// at t - tau_k satisfy |sum_k S(tau_k) da_k| <= n da_max sum_m max_{tau in [mT, (m+1)T)}
// ||S(tau)||_2. Both integrals are numerical: exact discretisation (matrix exponential) of the
// state-space model at a fine step, until its slowest mode has decayed by e^-30.
// The rotor lag is asymmetric in the simulator (0.0125 s up, 0.025 s down); the bound is the
// larger of the two LTI bounds. It holds for the linear loop; the nonlinear loop stays close
// to it only inside the authority (controller/authority.h), which the caller checks.
//
// Predicted statistical funnel (PredictStatisticalFunnel): the same loop driven by a shaping
// filter (white noise -> disturbance acceleration, e.g. the Dryden filters through the
// linearised drag), stationary covariance from the continuous Lyapunov equation of the
// augmented system, plus the steady bias of a constant mean disturbance. The 3-sigma radius is
// the radius of the ball around the reference holding the error with the 3-sigma probability
// 0.9973 under e ~ N(bias, Sigma): the quantity the empirical p99.7 of |e| estimates.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "controller/linear_model.h"

namespace quadloop::controller {

// The two-sided 3-sigma probability, erf(3 / sqrt(2)).
constexpr double kThreeSigmaProbability = 0.99730020393673979;

// ||h||_1 for h'' + kd h' + kp h = delta (kp > 0, kd >= 0); +inf for kd == 0. Analytic: the
// ideal PD loop (no attitude or rotor dynamics), the limit of the linear loop with fast
// attitude and rotors.
double ImpulseL1Norm(double kp, double kd);

// Impulse- and step-response gains of a linear loop (its B_w and B_a columns to C).
struct ErrorGains {
  Eigen::Vector3d impulse_l1_axis{Eigen::Vector3d::Zero()};  // int |h_ii| dt per axis, s^2
  double impulse_l1 = 0.0;  // int ||H(t)||_2 dt, s^2: |e| <= impulse_l1 sup |w|
  Eigen::Vector3d step_peak_axis{Eigen::Vector3d::Zero()};  // max_t |s_ii(t)| per axis, s^2
  double step_window_sum = 0.0;  // sum_m max over [mT, (m+1)T) of ||S restricted||_2, s^2
};

// Gains of `loop` sampled every dt_s (> 0). The step response is restricted to the reference
// axes with ref_axes[i] != 0 (e.g. x, y for a 2-D flight), windows of window_s (> 0). +inf
// everywhere if loop.A is not Hurwitz.
ErrorGains ComputeErrorGains(const LinearLoop& loop, const Eigen::Vector3d& ref_axes,
                             double window_s, double dt_s = 1e-4);
// ComputeErrorGains, remembered per process (thread-safe) for inputs equal bit for bit: the
// worst-case bound of every flight of a Monte Carlo cell has the same loop, and computing its
// gains (30 time constants at dt = 1e-4 s) costs more instructions than the flight's scans.
ErrorGains ComputeErrorGainsMemo(const LinearLoop& loop, const Eigen::Vector3d& ref_axes,
                                 double window_s, double dt_s = 1e-4);

// What the worst-case bound assumes about the disturbance and the reference.
struct WorstCaseInputs {
  double w_max_mps2 = 0.0;     // bound on |w(t)|, m/s^2
  double ref_step_mps2 = 0.0;  // bound on |da| of one reference acceleration step, m/s^2
  int steps_per_window = 0;    // at most this many steps in any window of window_s
  double window_s = 1.0;       // s
  Eigen::Vector3d ref_axes{1.0, 1.0, 1.0};  // axes the reference accelerates along (1 / 0)
};

struct WorstCaseFunnel {
  double radius_m = 0.0;         // wind_term_m + ref_step_term_m: bound on |e|, m
  double wind_term_m = 0.0;      // w_max * impulse_l1
  double ref_step_term_m = 0.0;  // steps_per_window * ref_step * step_window_sum
  double rotor_tau_s = 0.0;      // the rotor lag of the larger bound
  ErrorGains gains;              // of that rotor lag
};

// The larger bound over the rotor lags in rotor_taus_s (params.drag_damping must be zero: drag
// is part of w). Throws std::invalid_argument for negative inputs or an empty tau list.
WorstCaseFunnel ComputeWorstCaseFunnel(LinearLoopParams params, const WorstCaseInputs& inputs,
                                       const std::vector<double>& rotor_taus_s);

// A linear shaping filter of the disturbance: z' = A z + B xi, w = C z, xi unit-intensity
// white noise (E[xi(t) xi(s)^T] = I delta(t - s)), w the disturbance acceleration (world).
struct ShapingFilter {
  Eigen::MatrixXd A;  // m x m, Hurwitz
  Eigen::MatrixXd B;  // m x k
  Eigen::MatrixXd C;  // 3 x m
};

struct StatisticalFunnel {
  Eigen::Vector3d bias_m{Eigen::Vector3d::Zero()};         // steady error of w_mean, m
  Eigen::Matrix3d covariance_m2{Eigen::Matrix3d::Zero()};  // stationary Cov(e), m^2
  Eigen::Vector3d sigma_m{Eigen::Vector3d::Zero()};        // sqrt of its diagonal, m
  double radius_3sigma_m = 0.0;  // P(|e| <= r) = kThreeSigmaProbability, e ~ N(bias, Cov)
};

// Stationary statistics of e for `loop` driven by w = w_mean + filter output. Throws
// std::invalid_argument if the loop or the filter is not stable or the shapes do not match.
StatisticalFunnel PredictStatisticalFunnel(const LinearLoop& loop, const ShapingFilter& filter,
                                           const Eigen::Vector3d& w_mean);

// The radius r with P(|e| <= r) = p for e ~ N(mean, cov) (cov symmetric positive semi-definite,
// 0 < p < 1): eigen-axes of cov, the largest one integrated in closed form, the other two by
// composite Simpson over +-8 sigma, bisection on r.
double GaussianNormQuantile(const Eigen::Vector3d& mean, const Eigen::Matrix3d& cov, double p);

}  // namespace quadloop::controller
