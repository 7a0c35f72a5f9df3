#include "planner/polynomial_smoothing.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quadloop::planner {
namespace {

// Falling factorial k!/(k-m)!, 0 if m > k.
double Falling(int k, int m) {
  if (m > k) return 0.0;
  double f = 1.0;
  for (int i = 0; i < m; ++i) f *= k - i;
  return f;
}

// On the unit interval tau in [0, 1], polynomial q(tau) = sum_k c_k tau^k with 2r coefficients.
// A maps c to [q^(0..r-1)(0); q^(0..r-1)(1)]; Q is the Hessian of int_0^1 (q^(r))^2 dtau.
struct UnitSegment {
  Eigen::MatrixXd a_inv;  // 2r x 2r
  Eigen::MatrixXd k;      // A^-T Q A^-1: cost in terms of the end-point derivatives
  explicit UnitSegment(int r) {
    const int n = 2 * r;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int m = 0; m < r; ++m) {
      a(m, m) = Falling(m, m);
      for (int c = m; c < n; ++c) a(r + m, c) = Falling(c, m);
    }
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, n);
    for (int i = r; i < n; ++i) {
      for (int j = r; j < n; ++j) {
        q(i, j) = Falling(i, r) * Falling(j, r) / (i + j - 2 * r + 1);
      }
    }
    a_inv = a.fullPivLu().inverse();
    k = a_inv.transpose() * q * a_inv;
  }
};

// Throws std::invalid_argument unless there are n + 1 waypoints for n >= 1 positive times.
void CheckSmoothingInputs(const std::vector<Eigen::Vector3d>& waypoints,
                          const std::vector<double>& segment_times) {
  const int n_seg = static_cast<int>(segment_times.size());
  if (waypoints.size() < 2 || waypoints.size() != segment_times.size() + 1) {
    throw std::invalid_argument("SmoothThroughWaypoints: " + std::to_string(waypoints.size()) +
                                " waypoints, " + std::to_string(n_seg) +
                                " segment times: allowed n+1 waypoints (n >= 1) for n times");
  }
  for (double t : segment_times) {
    if (!(t > 0.0) || !std::isfinite(t)) {
      throw std::invalid_argument("SmoothThroughWaypoints: segment time " + std::to_string(t) +
                                  ": allowed > 0");
    }
  }
}

// The known derivatives (variable w*r + m: derivative m, real time, at waypoint w): positions,
// start v/a, end at rest; *fixed says which, *value holds them (zero elsewhere).
void BoundaryValues(const std::vector<Eigen::Vector3d>& waypoints, const SmoothingStart& start,
                    int r, std::vector<bool>* fixed, Eigen::MatrixXd* value) {
  const int n_seg = static_cast<int>(waypoints.size()) - 1;
  const int n_var = (n_seg + 1) * r;
  fixed->assign(n_var, false);
  *value = Eigen::MatrixXd::Zero(n_var, 3);
  for (int w = 0; w <= n_seg; ++w) {
    (*fixed)[w * r] = true;
    value->row(w * r) = waypoints[w].transpose();
  }
  (*fixed)[1] = (*fixed)[2] = true;
  value->row(1) = start.v.transpose();
  value->row(2) = start.a.transpose();
  (*fixed)[n_seg * r + 1] = (*fixed)[n_seg * r + 2] = true;  // end at rest (values stay 0)
}

// Total cost D^T H D. Segment i's end-point derivatives in unit time: d_unit = S_T d with
// S_T = diag(T^m); its cost in real time is T^(1-2r) d_unit^T K d_unit.
Eigen::MatrixXd CostMatrix(const std::vector<double>& segment_times, const UnitSegment& unit, int r,
                           int n_var) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n_var, n_var);
  for (std::size_t i = 0; i < segment_times.size(); ++i) {
    const double t = segment_times[i];
    Eigen::VectorXd s(2 * r);
    for (int m = 0; m < r; ++m) s[m] = s[r + m] = std::pow(t, m);
    const Eigen::MatrixXd ki = std::pow(t, 1 - 2 * r) * (s.asDiagonal() * unit.k * s.asDiagonal());
    const int i0 = static_cast<int>(i) * r;
    h.block(i0, i0, 2 * r, 2 * r) += ki;  // variables of waypoints i and i+1 are contiguous
  }
  return h;
}

// All derivatives: the fixed ones from `value`, the free ones minimising D^T H D.
Eigen::MatrixXd SolveDerivatives(const Eigen::MatrixXd& h, const std::vector<bool>& fixed,
                                 const Eigen::MatrixXd& value) {
  const int n_var = static_cast<int>(fixed.size());
  std::vector<int> free_idx, fixed_idx;
  for (int i = 0; i < n_var; ++i) (fixed[i] ? fixed_idx : free_idx).push_back(i);
  Eigen::MatrixXd d = value;
  if (free_idx.empty()) return d;
  const int nf = static_cast<int>(free_idx.size());
  Eigen::MatrixXd hff(nf, nf);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, 3);
  for (int a = 0; a < nf; ++a) {
    for (int b = 0; b < nf; ++b) hff(a, b) = h(free_idx[a], free_idx[b]);
    for (int p : fixed_idx) rhs.row(a) -= h(free_idx[a], p) * value.row(p);
  }
  // Symmetric diagonal scaling: derivative orders differ by powers of T in magnitude.
  Eigen::VectorXd scale = hff.diagonal().cwiseAbs().cwiseSqrt().cwiseInverse();
  for (int a = 0; a < nf; ++a) {
    if (!std::isfinite(scale[a])) scale[a] = 1.0;
  }
  const Eigen::MatrixXd hs = scale.asDiagonal() * hff * scale.asDiagonal();
  const Eigen::MatrixXd xs = hs.ldlt().solve(scale.asDiagonal() * rhs);
  const Eigen::MatrixXd x = scale.asDiagonal() * xs;
  for (int a = 0; a < nf; ++a) d.row(free_idx[a]) = x.row(a);
  return d;
}

// One polynomial segment per time from the end-point derivatives d.
Trajectory SegmentsFromDerivatives(const std::vector<double>& segment_times,
                                   const UnitSegment& unit, int r, const Eigen::MatrixXd& d) {
  Trajectory traj;
  for (std::size_t i = 0; i < segment_times.size(); ++i) {
    const double t = segment_times[i];
    const int i0 = static_cast<int>(i) * r;
    Eigen::MatrixXd ends(2 * r, 3);  // unit-time end-point derivatives
    for (int m = 0; m < r; ++m) {
      const double tm = std::pow(t, m);
      ends.row(m) = d.row(i0 + m) * tm;
      ends.row(r + m) = d.row(i0 + r + m) * tm;
    }
    const Eigen::MatrixXd c_unit = unit.a_inv * ends;  // 2r x 3
    PolySegment seg;
    seg.duration = t;
    seg.coeffs.resize(3, 2 * r);
    for (int k = 0; k < 2 * r; ++k) seg.coeffs.col(k) = c_unit.row(k).transpose() / std::pow(t, k);
    traj.Append(std::move(seg));
  }
  return traj;
}

}  // namespace

Trajectory SmoothThroughWaypoints(const std::vector<Eigen::Vector3d>& waypoints,
                                  const std::vector<double>& segment_times,
                                  const SmoothingStart& start, SmoothingOrder order) {
  CheckSmoothingInputs(waypoints, segment_times);
  const int r = static_cast<int>(order);
  const UnitSegment unit(r);
  // Unknowns: derivatives 0..r-1 at every waypoint; the boundary ones are known.
  std::vector<bool> fixed;
  Eigen::MatrixXd value;
  BoundaryValues(waypoints, start, r, &fixed, &value);
  const Eigen::MatrixXd h = CostMatrix(segment_times, unit, r, static_cast<int>(fixed.size()));
  const Eigen::MatrixXd d = SolveDerivatives(h, fixed, value);
  return SegmentsFromDerivatives(segment_times, unit, r, d);
}

double TrapezoidalTime(double length, double v_max, double a_max) {
  if (!(length > 0.0)) return 0.0;
  const double d_ramp = v_max * v_max / a_max;  // accelerate + decelerate distance
  if (length >= d_ramp) return length / v_max + v_max / a_max;
  return 2.0 * std::sqrt(length / a_max);
}

}  // namespace quadloop::planner
