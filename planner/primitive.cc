#include "planner/primitive.h"

#include <algorithm>
#include <cmath>

namespace quadloop::planner {

namespace {
constexpr double kLimitSlack = 1e-9;
}  // namespace

int AxisStationaryTimes(double v0, double a0, double u, double dt, ControlOrder order,
                        double* t_out) {
  int n = 0;
  auto add = [&](double t) {
    if (t > 0.0 && t < dt) t_out[n++] = t;
  };
  if (order == ControlOrder::kAcc) {
    if (u != 0.0) add(-v0 / u);
    return n;
  }
  // v(t) = v0 + a0 t + u t^2 / 2.
  if (u == 0.0) {
    if (a0 != 0.0) add(-v0 / a0);
    return n;
  }
  const double disc = a0 * a0 - 2.0 * u * v0;
  if (disc < 0.0) return n;
  const double s = std::sqrt(disc);
  add((-a0 - s) / u);
  add((-a0 + s) / u);
  if (n == 2 && t_out[0] > t_out[1]) std::swap(t_out[0], t_out[1]);
  return n;
}

double AxisMaxAbsVelocity(double v0, double a0, double u, double dt, ControlOrder order) {
  double m = std::max(std::abs(v0), std::abs(AxisVelocity(v0, a0, u, dt, order)));
  if (order == ControlOrder::kJrk && u != 0.0) {
    // v(t) = v0 + a0 t + u t^2/2 has its vertex where a(t) = a0 + u t = 0.
    const double t_star = -a0 / u;
    if (t_star > 0.0 && t_star < dt) {
      m = std::max(m, std::abs(AxisVelocity(v0, a0, u, t_star, order)));
    }
  }
  return m;
}

double AxisMaxAbsAcceleration(double a0, double u, double dt, ControlOrder order) {
  if (order == ControlOrder::kAcc) return std::abs(u);
  return std::max(std::abs(a0), std::abs(a0 + u * dt));
}

bool AxisWithinLimits(double v0, double a0, double u, double dt, ControlOrder order, double v_max,
                      double a_max) {
  return AxisMaxAbsVelocity(v0, a0, u, dt, order) <= v_max + kLimitSlack &&
         AxisMaxAbsAcceleration(a0, u, dt, order) <= a_max + kLimitSlack;
}

PrimitiveState Primitive::Evaluate(double t) const {
  PrimitiveState s;
  s.yaw = has_yaw ? start.yaw + YawOffset(start.yaw_rate, yaw_u, t) : start.yaw;
  s.yaw_rate = has_yaw ? YawRate(start.yaw_rate, yaw_u, t) : start.yaw_rate;
  for (int i = 0; i < 3; ++i) {
    const double a0 = order == ControlOrder::kAcc ? 0.0 : start.a[i];
    s.p[i] = start.p[i] + AxisOffset(start.v[i], a0, u[i], t, order);
    s.v[i] = AxisVelocity(start.v[i], a0, u[i], t, order);
    s.a[i] = AxisAcceleration(a0, u[i], t, order);
  }
  return s;
}

bool Primitive::WithinLimits(int dim, double v_max, double a_max) const {
  for (int i = 0; i < dim; ++i) {
    const double a0 = order == ControlOrder::kAcc ? 0.0 : start.a[i];
    if (!AxisWithinLimits(start.v[i], a0, u[i], dt, order, v_max, a_max)) return false;
  }
  return true;
}

PolySegment Primitive::ToSegment() const {
  PolySegment s;
  s.duration = dt;
  const bool jrk = order == ControlOrder::kJrk;
  s.coeffs.resize(3, jrk ? 4 : 3);
  s.coeffs.col(0) = start.p;
  s.coeffs.col(1) = start.v;
  if (jrk) {
    s.coeffs.col(2) = 0.5 * start.a;
    s.coeffs.col(3) = u / 6.0;
  } else {
    s.coeffs.col(2) = 0.5 * u;
  }
  return s;
}

YawSegment Primitive::ToYawSegment() const {
  YawSegment s;
  s.duration = dt;
  if (!has_yaw) {
    s.coeffs = Eigen::VectorXd::Constant(1, start.yaw);
    return s;
  }
  s.coeffs.resize(3);
  s.coeffs << start.yaw, start.yaw_rate, 0.5 * yaw_u;
  return s;
}

double HeadingError(double vx, double vy, double yaw) {
  if (vx == 0.0 && vy == 0.0) return 0.0;
  const double d = std::remainder(std::atan2(vy, vx) - yaw, 2.0 * M_PI);  // [-pi, pi]
  return std::abs(d);
}

int HeadingCheckPieces(int n_samples, double dt, double a_max, double speed_threshold) {
  constexpr double kMaxPiece_s = 0.025;
  const int by_time = static_cast<int>(std::ceil(dt / kMaxPiece_s - 1e-9));
  const int by_speed =
      static_cast<int>(std::ceil(2.0 * std::sqrt(2.0) * a_max * dt / speed_threshold - 1e-9));
  return std::max({n_samples, by_time, by_speed, 1});
}

bool PrimitiveKeepsHeading(const Primitive& pr, const HeadingConstraint& hc) {
  const int n = std::max(1, hc.pieces);
  const double h = pr.dt / n;
  const bool jrk = pr.order == ControlOrder::kJrk;
  const double a0x = jrk ? pr.start.a.x() : 0.0, a0y = jrk ? pr.start.a.y() : 0.0;
  // The state at local time t: horizontal velocity, acceleration, heading and yaw rate.
  auto at = [&](double t, double* vx, double* vy, double* ax, double* ay, double* psi, double* r) {
    *vx = AxisVelocity(pr.start.v.x(), a0x, pr.u.x(), t, pr.order);
    *vy = AxisVelocity(pr.start.v.y(), a0y, pr.u.y(), t, pr.order);
    *ax = AxisAcceleration(a0x, pr.u.x(), t, pr.order);
    *ay = AxisAcceleration(a0y, pr.u.y(), t, pr.order);
    *psi = pr.start.yaw + YawOffset(pr.start.yaw_rate, pr.yaw_u, t);
    *r = YawRate(pr.start.yaw_rate, pr.yaw_u, t);
  };
  double vx0, vy0, ax0, ay0, psi0, r0;
  at(0.0, &vx0, &vy0, &ax0, &ay0, &psi0, &r0);
  double s0 = std::hypot(vx0, vy0), e0 = HeadingError(vx0, vy0, psi0);
  for (int j = 1; j <= n; ++j) {
    const double t1 = j == n ? pr.dt : j * h;
    double vx1, vy1, ax1, ay1, psi1, r1;
    at(t1, &vx1, &vy1, &ax1, &ay1, &psi1, &r1);
    const double s1 = std::hypot(vx1, vy1), e1 = HeadingError(vx1, vy1, psi1);
    const double a_bound = std::max(std::hypot(ax0, ay0), std::hypot(ax1, ay1));
    if (0.5 * (s0 + s1 + a_bound * h) > hc.speed_threshold) {
      const double s_low = 0.5 * (s0 + s1 - a_bound * h);
      if (!(s_low > 0.0)) return false;
      const double lipschitz = a_bound / s_low + std::max(std::abs(r0), std::abs(r1));
      if (0.5 * (e0 + e1 + lipschitz * h) > hc.half_angle) return false;
    }
    s0 = s1;
    e0 = e1;
    ax0 = ax1;
    ay0 = ay1;
    r0 = r1;
  }
  return true;
}

std::vector<double> YawControlValues(double acc_max, int samples) {
  std::vector<double> values;
  for (int k = -samples; k <= samples; ++k) values.push_back(k * (acc_max / samples));
  return values;
}

std::vector<double> AxisControlValues(double u_max, int samples, double limit) {
  std::vector<double> values;
  const double du = u_max / samples;
  for (int k = -samples; k <= samples; ++k) {
    const double u = k * du;
    if (std::abs(u) <= limit + kLimitSlack) values.push_back(u);
  }
  return values;
}

std::vector<Eigen::Vector3d> ControlSet(int dim, double u_max, int samples, double limit) {
  const std::vector<double> axis = AxisControlValues(u_max, samples, limit);
  const int n = static_cast<int>(axis.size());
  const int nz = dim == 3 ? n : 1;
  std::vector<Eigen::Vector3d> set;
  set.reserve(static_cast<std::size_t>(n * n * nz));
  for (int iz = 0; iz < nz; ++iz) {
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix) {
        set.emplace_back(axis[ix], axis[iy], dim == 3 ? axis[iz] : 0.0);
      }
    }
  }
  return set;
}

}  // namespace quadloop::planner
