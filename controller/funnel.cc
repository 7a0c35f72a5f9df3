#include "controller/funnel.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace quadloop::controller {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

void RequireGains(double kp, double kd) {
  if (!(kp > 0.0) || !std::isfinite(kp)) {
    throw std::invalid_argument("kp: " + std::to_string(kp) + ": allowed > 0");
  }
  if (!(kd >= 0.0) || !std::isfinite(kd)) {
    throw std::invalid_argument("kd: " + std::to_string(kd) + ": allowed >= 0");
  }
}

// Spectral norm of a 3 x 3 matrix.
double SpectralNorm(const Eigen::Matrix3d& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(m.transpose() * m, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

// Trapezoid of |f| over one step from f0 to f1, split at a sign change.
double AbsTrapezoid(double f0, double f1, double dt) {
  if ((f0 >= 0.0) == (f1 >= 0.0)) return 0.5 * dt * (std::abs(f0) + std::abs(f1));
  const double frac = std::abs(f0) / (std::abs(f0) + std::abs(f1));
  return 0.5 * dt * (frac * std::abs(f0) + (1.0 - frac) * std::abs(f1));
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

}  // namespace

double ImpulseL1Norm(double kp, double kd) {
  RequireGains(kp, kd);
  if (kd == 0.0) return kInf;
  const double sigma = 0.5 * kd;
  const double omega_d_sq = kp - sigma * sigma;
  // Critically or over-damped: h >= 0, so ||h||_1 = H(0) = 1/kp.
  if (omega_d_sq <= 0.0) return 1.0 / kp;
  // h = exp(-sigma t) sin(omega_d t) / omega_d; half-period k contributes rho^k (1 + rho) / kp
  // with rho = exp(-sigma pi / omega_d); the geometric sum is (1 + rho) / (1 - rho) / kp.
  const double x = sigma * kPi / (2.0 * std::sqrt(omega_d_sq));
  return 1.0 / (std::tanh(x) * kp);
}

ErrorGains ComputeErrorGains(const LinearLoop& loop, const Eigen::Vector3d& ref_axes,
                             double window_s, double dt_s) {
  if (!(dt_s > 0.0) || !(window_s > 0.0)) {
    throw std::invalid_argument("ComputeErrorGains: dt " + std::to_string(dt_s) + " s, window " +
                                std::to_string(window_s) + " s: allowed > 0");
  }
  ErrorGains g;
  if (!IsHurwitz(loop.A)) {
    g.impulse_l1_axis.setConstant(kInf);
    g.step_peak_axis.setConstant(kInf);
    g.impulse_l1 = g.step_window_sum = kInf;
    return g;
  }
  const int n = static_cast<int>(loop.A.rows());
  // Impulse: x(0) = B_w, x+ = Phi x; step: x+ = Phi x + Gamma (unit step per column).
  const Discretised d = Discretise(loop.A, loop.B_a, dt_s);
  Eigen::MatrixXd x_imp = loop.B_w;
  Eigen::MatrixXd x_step = Eigen::MatrixXd::Zero(n, 3);
  const Eigen::DiagonalMatrix<double, 3> mask(ref_axes.cwiseAbs().cwiseMin(1.0));

  // Horizon: every mode decayed by e^-30 (1e-13, polynomial factors of repeated poles included
  // with room to spare).
  const double slowest =
      Eigen::EigenSolver<Eigen::MatrixXd>(loop.A, false).eigenvalues().real().cwiseAbs().minCoeff();
  const long steps = static_cast<long>(std::ceil(30.0 / slowest / dt_s));
  Eigen::Matrix3d h_prev = loop.C * x_imp;
  double norm_prev = SpectralNorm(h_prev);
  double window_max = 0.0;
  long window_index = 0;
  for (long k = 1; k <= steps; ++k) {
    x_imp = d.Phi * x_imp;
    x_step = d.Phi * x_step + d.Gamma;
    const Eigen::Matrix3d h = loop.C * x_imp;
    const double norm = SpectralNorm(h);
    for (int i = 0; i < 3; ++i) g.impulse_l1_axis[i] += AbsTrapezoid(h_prev(i, i), h(i, i), dt_s);
    g.impulse_l1 += 0.5 * dt_s * (norm_prev + norm);
    h_prev = h;
    norm_prev = norm;

    const Eigen::Matrix3d s = loop.C * x_step;
    for (int i = 0; i < 3; ++i) {
      g.step_peak_axis[i] = std::max(g.step_peak_axis[i], std::abs(s(i, i)));
    }
    const long w = static_cast<long>(std::floor(k * dt_s / window_s));
    if (w != window_index) {
      g.step_window_sum += window_max;
      window_max = 0.0;
      window_index = w;
    }
    window_max = std::max(window_max, SpectralNorm(s * mask));
  }
  g.step_window_sum += window_max;
  return g;
}

namespace {

// The bytes of everything ComputeErrorGains reads: shapes and values of A, B_w, B_a, C, then
// ref_axes, window and dt. Equal keys, equal inputs (bit for bit), so equal results.
std::string ErrorGainsKey(const LinearLoop& loop, const Eigen::Vector3d& ref_axes, double window_s,
                          double dt_s) {
  std::string key;
  const auto put = [&key](const double* data, long count) {
    key.append(reinterpret_cast<const char*>(data), static_cast<size_t>(count) * sizeof(double));
  };
  for (const Eigen::MatrixXd* m : {&loop.A, &loop.B_w, &loop.B_a, &loop.C}) {
    const double shape[2] = {static_cast<double>(m->rows()), static_cast<double>(m->cols())};
    put(shape, 2);
    put(m->data(), m->size());
  }
  put(ref_axes.data(), 3);
  put(&window_s, 1);
  put(&dt_s, 1);
  return key;
}

}  // namespace

ErrorGains ComputeErrorGainsMemo(const LinearLoop& loop, const Eigen::Vector3d& ref_axes,
                                 double window_s, double dt_s) {
  // A pure function of its inputs, so a hit returns what the computation would: results do not
  // depend on which flight of a process asked first. Bounded: cleared when full.
  static std::mutex mutex;
  static std::map<std::string, ErrorGains> memo;
  constexpr size_t kMaxEntries = 256;
  const std::string key = ErrorGainsKey(loop, ref_axes, window_s, dt_s);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = memo.find(key);
    if (it != memo.end()) return it->second;
  }
  const ErrorGains g = ComputeErrorGains(loop, ref_axes, window_s, dt_s);
  const std::lock_guard<std::mutex> lock(mutex);
  if (memo.size() >= kMaxEntries) memo.clear();
  memo.emplace(key, g);
  return g;
}

WorstCaseFunnel ComputeWorstCaseFunnel(LinearLoopParams params, const WorstCaseInputs& in,
                                       const std::vector<double>& rotor_taus_s) {
  if (!(in.w_max_mps2 >= 0.0) || !(in.ref_step_mps2 >= 0.0) || in.steps_per_window < 0) {
    throw std::invalid_argument("ComputeWorstCaseFunnel: w_max " + std::to_string(in.w_max_mps2) +
                                ", ref step " + std::to_string(in.ref_step_mps2) + ", steps " +
                                std::to_string(in.steps_per_window) + ": allowed >= 0");
  }
  if (rotor_taus_s.empty()) throw std::invalid_argument("ComputeWorstCaseFunnel: no rotor lag");
  params.drag_damping.setZero();
  WorstCaseFunnel best;
  best.radius_m = -1.0;
  for (double tau : rotor_taus_s) {
    params.rotor_tau_s = tau;
    WorstCaseFunnel f;
    f.rotor_tau_s = tau;
    f.gains = ComputeErrorGainsMemo(MakeLinearLoop(params), in.ref_axes, in.window_s);
    f.wind_term_m = in.w_max_mps2 == 0.0 ? 0.0 : in.w_max_mps2 * f.gains.impulse_l1;
    const double steps = in.steps_per_window * in.ref_step_mps2;
    f.ref_step_term_m = steps == 0.0 ? 0.0 : steps * f.gains.step_window_sum;
    f.radius_m = f.wind_term_m + f.ref_step_term_m;
    if (!(f.radius_m <= best.radius_m)) best = f;
  }
  return best;
}

StatisticalFunnel PredictStatisticalFunnel(const LinearLoop& loop, const ShapingFilter& filter,
                                           const Eigen::Vector3d& w_mean) {
  const int n = static_cast<int>(loop.A.rows());
  const int m = static_cast<int>(filter.A.rows());
  if (filter.A.cols() != m || filter.B.rows() != m || filter.C.rows() != 3 ||
      filter.C.cols() != m) {
    throw std::invalid_argument("PredictStatisticalFunnel: shaping filter shapes do not match");
  }
  if (!IsHurwitz(loop.A)) throw std::invalid_argument("PredictStatisticalFunnel: loop unstable");
  StatisticalFunnel out;
  out.bias_m = -loop.C * loop.A.partialPivLu().solve(loop.B_w * w_mean);
  // Augmented [x; z]' = [[A, B_w C_f], [0, A_f]] [x; z] + [0; B_f] xi.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + m, n + m);
  A.topLeftCorner(n, n) = loop.A;
  A.topRightCorner(n, m) = loop.B_w * filter.C;
  A.bottomRightCorner(m, m) = filter.A;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n + m, filter.B.cols());
  B.bottomRows(m) = filter.B;
  const Eigen::MatrixXd P = SolveLyapunov(A, B * B.transpose());
  out.covariance_m2 = loop.C * P.topLeftCorner(n, n) * loop.C.transpose();
  out.sigma_m = out.covariance_m2.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.radius_3sigma_m = GaussianNormQuantile(out.bias_m, out.covariance_m2, kThreeSigmaProbability);
  return out;
}

double GaussianNormQuantile(const Eigen::Vector3d& mean, const Eigen::Matrix3d& cov, double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("GaussianNormQuantile: p " + std::to_string(p) +
                                ": allowed (0, 1)");
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (cov + cov.transpose()));
  // Descending: axis 0 the widest, integrated in closed form.
  Eigen::Vector3d s;
  Eigen::Vector3d mu;
  for (int i = 0; i < 3; ++i) {
    s[i] = std::sqrt(std::max(0.0, eig.eigenvalues()[2 - i]));
    mu[i] = eig.eigenvectors().col(2 - i).dot(mean);
  }
  if (!(s[0] > 1e-15 * std::max(1.0, mean.norm()))) return mean.norm();
  // Nodes and weights of the outer axes (a single node where the axis has no spread).
  struct Node {
    double offset, weight;
  };
  const auto nodes = [](double mu_i, double s_i) {
    std::vector<Node> out;
    if (!(s_i > 0.0)) {
      out.push_back({mu_i, 1.0});
      return out;
    }
    constexpr int kIntervals = 80;
    constexpr double kHalfWidth = 8.0;
    const double h = 2.0 * kHalfWidth / kIntervals;
    for (int k = 0; k <= kIntervals; ++k) {
      const double z = -kHalfWidth + k * h;
      const double simpson = (k == 0 || k == kIntervals) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      out.push_back(
          {mu_i + s_i * z, simpson * h / 3.0 * std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi)});
    }
    return out;
  };
  const std::vector<Node> n1 = nodes(mu[1], s[1]), n2 = nodes(mu[2], s[2]);
  const auto cdf = [&](double r) {
    double sum = 0.0;
    for (const Node& a : n1) {
      for (const Node& b : n2) {
        const double rho2 = r * r - a.offset * a.offset - b.offset * b.offset;
        if (rho2 <= 0.0) continue;
        const double rho = std::sqrt(rho2);
        sum += a.weight * b.weight *
               (NormalCdf((rho - mu[0]) / s[0]) - NormalCdf((-rho - mu[0]) / s[0]));
      }
    }
    return sum;
  };
  double lo = 0.0, hi = mean.norm() + 10.0 * s.norm();
  for (int it = 0; it < 60 && hi - lo > 1e-7 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace quadloop::controller
