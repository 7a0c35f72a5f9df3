#include "planner/polynomial_smoothing.h"

#include <Eigen/Dense>
#include <algorithm>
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

namespace {

// Time over `length` from speed v0 to v1 (both reachable within a_max, else uniform change),
// at most v_max in between.
double ProfileSegmentTime(double length, double v0, double v1, double v_max, double a_max) {
  if (!(length > 0.0)) return 0.0;
  const double peak = std::min(v_max, std::sqrt(0.5 * (2.0 * a_max * length + v0 * v0 + v1 * v1)));
  const double top = std::max({peak, v0, v1});
  const double d_acc = (top * top - v0 * v0) / (2.0 * a_max);
  const double d_dec = (top * top - v1 * v1) / (2.0 * a_max);
  if (d_acc + d_dec > length * (1.0 + 1e-12)) {
    // The ends cannot be joined within a_max (a start too fast to brake in time).
    return 2.0 * length / std::max(1e-9, v0 + v1);
  }
  const double cruise = std::max(0.0, length - d_acc - d_dec);
  return (top - v0) / a_max + (top - v1) / a_max + (top > 0.0 ? cruise / top : 0.0);
}

}  // namespace

PathProfile PathSpeedProfile(const std::vector<Eigen::Vector3d>& waypoints, double start_speed,
                             double v_max, double a_max, double min_segment_time) {
  if (waypoints.size() < 2) {
    throw std::invalid_argument("PathSpeedProfile: needs at least 2 waypoints");
  }
  if (!(v_max > 0.0) || !(a_max > 0.0)) {
    throw std::invalid_argument("PathSpeedProfile: needs v_max > 0 and a_max > 0");
  }
  const std::size_t n = waypoints.size();
  std::vector<double> len(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) len[i] = (waypoints[i + 1] - waypoints[i]).norm();
  PathProfile pr;
  pr.corner_limit.assign(n, v_max);
  pr.corner_limit[0] = start_speed;
  pr.corner_limit[n - 1] = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!(len[i - 1] > 0.0) || !(len[i] > 0.0)) continue;
    const Eigen::Vector3d din = (waypoints[i] - waypoints[i - 1]) / len[i - 1];
    const Eigen::Vector3d dout = (waypoints[i + 1] - waypoints[i]) / len[i];
    const double theta = std::acos(std::clamp(din.dot(dout), -1.0, 1.0));
    const double half_tan = std::tan(0.5 * theta);
    if (half_tan <= 1e-12) continue;  // straight on
    const double radius = 0.5 * std::min(len[i - 1], len[i]) / half_tan;
    pr.corner_limit[i] = std::min(v_max, std::sqrt(a_max * radius));
  }
  pr.speed = pr.corner_limit;
  for (std::size_t i = 0; i + 1 < n; ++i) {  // forward: what can be reached
    pr.speed[i + 1] =
        std::min(pr.speed[i + 1], std::sqrt(pr.speed[i] * pr.speed[i] + 2.0 * a_max * len[i]));
  }
  for (std::size_t i = n - 1; i > 1; --i) {  // backward: what can be braked (not the start)
    pr.speed[i - 1] =
        std::min(pr.speed[i - 1], std::sqrt(pr.speed[i] * pr.speed[i] + 2.0 * a_max * len[i - 1]));
  }
  pr.segment_times.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    pr.segment_times[i] = std::max(
        min_segment_time, ProfileSegmentTime(len[i], pr.speed[i], pr.speed[i + 1], v_max, a_max));
  }
  return pr;
}

}  // namespace quadloop::planner
