#include "controller/linear_model.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace quadloop::controller {
namespace {

void RequirePositive(double v, const std::string& key) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(key + ": " + std::to_string(v) + ": allowed > 0");
  }
}

}  // namespace

LinearLoopParams LinearLoopParamsFrom(const ControllerConfig& config, double gravity,
                                      double rotor_tau_s) {
  LinearLoopParams p;
  p.kp = config.kp;
  p.kd = config.kd;
  // World x tilts about body y (pitch), world y about body x (roll).
  p.k_R = Eigen::Vector2d(config.k_R.y(), config.k_R.x());
  p.k_w = Eigen::Vector2d(config.k_w.y(), config.k_w.x());
  p.gravity = gravity;
  p.rotor_tau_s = rotor_tau_s;
  p.feed_forward_rates = config.feed_forward_rates;
  return p;
}

LinearLoop MakeLinearLoop(const LinearLoopParams& p) {
  for (int i = 0; i < 3; ++i) {
    RequirePositive(p.kp[i], "kp[" + std::to_string(i) + "]");
    RequirePositive(p.kd[i], "kd[" + std::to_string(i) + "]");
  }
  for (int i = 0; i < 2; ++i) {
    RequirePositive(p.k_R[i], "k_R[" + std::to_string(i) + "]");
    RequirePositive(p.k_w[i], "k_w[" + std::to_string(i) + "]");
  }
  RequirePositive(p.gravity, "gravity");
  RequirePositive(p.rotor_tau_s, "rotor_tau_s");
  if (!p.drag_damping.allFinite()) throw std::invalid_argument("drag_damping: not finite");

  constexpr int n = kLinearLoopStates;
  LinearLoop m;
  m.A = Eigen::MatrixXd::Zero(n, n);
  m.B_w = Eigen::MatrixXd::Zero(n, 3);
  m.B_a = Eigen::MatrixXd::Zero(n, 3);
  m.B_j = Eigen::MatrixXd::Zero(n, 3);
  m.C = Eigen::MatrixXd::Zero(3, n);
  m.C_v = Eigen::MatrixXd::Zero(3, n);
  const int e_at[3] = {0, 5, 10};  // index of e per axis; e' follows
  const double tau = p.rotor_tau_s;
  for (int i = 0; i < 3; ++i) {
    const int e = e_at[i], de = e + 1;
    m.C(i, e) = 1.0;
    m.C_v(i, de) = 1.0;
    m.A(e, de) = 1.0;
    // e'' = a_ref - (delivered acceleration) - w - D_m e'.
    m.A(de, e + 2) = -1.0;
    m.B_a(de, i) = 1.0;
    m.B_w(de, i) = -1.0;
    for (int j = 0; j < 3; ++j) m.A(de, e_at[j] + 1) -= p.drag_damping(i, j);
  }
  for (int i = 0; i < 2; ++i) {
    const int e = e_at[i], de = e + 1, phi = e + 2, dphi = e + 3, beta = e + 4;
    m.A(phi, dphi) = 1.0;
    m.A(dphi, beta) = 1.0;
    // tau beta' = -k_R (phi - a_ref - kp e - kd e') - k_w (phi' - j_ref) - beta.
    const double kr = p.k_R[i] / tau, kw = p.k_w[i] / tau;
    m.A(beta, phi) = -kr;
    m.A(beta, dphi) = -kw;
    m.A(beta, beta) = -1.0 / tau;
    m.A(beta, e) = kr * p.kp[i];
    m.A(beta, de) = kr * p.kd[i];
    m.B_a(beta, i) = kr;
    if (p.feed_forward_rates) m.B_j(beta, i) = kw;
  }
  {
    const int e = e_at[2], de = e + 1, az = e + 2;
    // tau a_z' = a_ref + kp e + kd e' - a_z.
    m.A(az, e) = p.kp.z() / tau;
    m.A(az, de) = p.kd.z() / tau;
    m.A(az, az) = -1.0 / tau;
    m.B_a(az, 2) = 1.0 / tau;
  }
  return m;
}

Discretised Discretise(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt) {
  const int n = static_cast<int>(A.rows()), k = static_cast<int>(B.cols());
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + k, n + k);
  aug.topLeftCorner(n, n) = A * dt;
  aug.topRightCorner(n, k) = B * dt;
  const Eigen::MatrixXd e = aug.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, k)};
}

bool IsHurwitz(const Eigen::MatrixXd& A) {
  return (Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().real().array() < 0.0).all();
}

Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) {
    throw std::invalid_argument("SolveLyapunov: A and Q must be square and of the same size");
  }
  if (!IsHurwitz(A)) throw std::invalid_argument("SolveLyapunov: A is not Hurwitz");
  // vec(A P) = (I kron A) vec(P), vec(P A^T) = (A kron I) vec(P) (column-major vec).
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  for (int i = 0; i < n; ++i) {
    K.block(i * n, i * n, n, n) += A;
    for (int j = 0; j < n; ++j) {
      K.block(i * n, j * n, n, n).diagonal().array() += A(i, j);
    }
  }
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  const Eigen::VectorXd x = K.partialPivLu().solve(-q);
  const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return 0.5 * (P + P.transpose());
}

}  // namespace quadloop::controller
