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
