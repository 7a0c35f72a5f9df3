#pragma once
// Motion primitives of the search-based planner (Liu, "Search-based motion planning for
// aggressive flight in SE(3)", and the public motion_primitive_library): a constant control u
// (acceleration or jerk) applied for a duration dt to a chain of integrators, per axis
//   acc control: p(t) = p0 + v0 t + u t^2/2,              v(t) = v0 + u t,   a(t) = u
//   jrk control: p(t) = p0 + v0 t + a0 t^2/2 + u t^3/6,   v(t) = v0 + a0 t + u t^2/2,
//                a(t) = a0 + u t.
// Limits are per axis (L-inf): |v_i(t)| <= v_max and |a_i(t)| <= a_max on [0, dt], checked
// exactly through the closed-form extrema of the polynomials.
#include <Eigen/Core>
#include <vector>

#include "config/param.h"
#include "planner/trajectory.h"

namespace quadloop::planner {

enum class ControlOrder { kAcc = 2, kJrk = 3 };  // order of the integrator chain
/// `planner.control` names: acc (state p, v) | jrk (state p, v, a).
inline const auto& EnumNames(ControlOrder) {
  static constexpr config::EnumName<ControlOrder> kNames[] = {{ControlOrder::kAcc, "acc"},
                                                              {ControlOrder::kJrk, "jrk"}};
  return kNames;
}

/// Per-axis position displacement after time t (the one formula used everywhere, so that the
/// fast search and the reference searches round identically). a0 is ignored by callers of acc
/// control by passing 0, u is the constant input.
inline double AxisOffset(double v0, double a0, double u, double t, ControlOrder order) {
  return order == ControlOrder::kAcc ? t * (v0 + 0.5 * u * t)
                                     : t * (v0 + t * (0.5 * a0 + u * t * (1.0 / 6.0)));
}
inline double AxisVelocity(double v0, double a0, double u, double t, ControlOrder order) {
  return order == ControlOrder::kAcc ? v0 + u * t : v0 + t * (a0 + 0.5 * u * t);
}
inline double AxisAcceleration(double a0, double u, double t, ControlOrder order) {
  return order == ControlOrder::kAcc ? u : a0 + u * t;
}

/// Times in the open interval (0, dt) at which one axis' velocity is zero (its position has an
/// extremum): at most 1 for acc, 2 for jrk control. Returns their number, written to t_out.
int AxisStationaryTimes(double v0, double a0, double u, double dt, ControlOrder order,
                        double* t_out);

/// Max of |v(t)| over [0, dt] for one axis (closed form: end points and, for jrk, the vertex
/// of the velocity parabola at t = -a0/u).
double AxisMaxAbsVelocity(double v0, double a0, double u, double dt, ControlOrder order);
/// Max of |a(t)| over [0, dt] for one axis (acc: |u|; jrk: end points of a linear function).
double AxisMaxAbsAcceleration(double a0, double u, double dt, ControlOrder order);
/// True iff one axis stays within |v| <= v_max and |a| <= a_max (+1e-9 slack) on [0, dt].
bool AxisWithinLimits(double v0, double a0, double u, double dt, ControlOrder order, double v_max,
                      double a_max);

/// Full state of the integrator chain, world frame (z unused in 2-D).
struct PrimitiveState {
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};  // m
  Eigen::Vector3d v{Eigen::Vector3d::Zero()};  // m/s
  Eigen::Vector3d a{Eigen::Vector3d::Zero()};  // m/s^2 (zero under acc control)
};

/// One primitive: constant u for dt from `start`.
struct Primitive {
  PrimitiveState start;
  Eigen::Vector3d u{Eigen::Vector3d::Zero()};  // m/s^2 (acc) or m/s^3 (jrk)
  double dt = 0.0;                             // s
  ControlOrder order = ControlOrder::kAcc;

  /// State at local time t in [0, dt].
  PrimitiveState Evaluate(double t) const;
  /// Control effort integral of |u|^2 over [0, dt].
  double ControlCost() const { return u.squaredNorm() * dt; }
  /// Per-axis limit check on the first `dim` axes.
  bool WithinLimits(int dim, double v_max, double a_max) const;
  /// The primitive as a polynomial segment (degree 2 or 3).
  PolySegment ToSegment() const;
};

/// The per-axis control values {-u_max..u_max} with `samples` steps per side, dropping values
/// whose magnitude exceeds `limit` (a_max for acc, j_max for jrk) by more than 1e-9.
std::vector<double> AxisControlValues(double u_max, int samples, double limit);

/// All control vectors of the lattice: the Cartesian product of AxisControlValues over `dim`
/// axes (z = 0 in 2-D), x fastest.
std::vector<Eigen::Vector3d> ControlSet(int dim, double u_max, int samples, double limit);

}  // namespace quadloop::planner
