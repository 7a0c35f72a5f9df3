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
  double yaw = 0.0;                            // rad (planned yaw only, else 0)
  double yaw_rate = 0.0;                       // rad/s (planned yaw only, else 0)
};

/// Yaw primitive (planned yaw, PlannerConfig::yaw): constant yaw acceleration w for dt,
///   psi(t) = psi0 + r0 t + w t^2 / 2,   r(t) = r0 + w t.
inline double YawOffset(double r0, double w, double t) { return t * (r0 + 0.5 * w * t); }
inline double YawRate(double r0, double w, double t) { return r0 + w * t; }

/// |wrap(atan2(vy, vx) - yaw)| in [0, pi]: the angle between the horizontal velocity direction
/// and the heading, rad (0 if the velocity is zero).
double HeadingError(double vx, double vy, double yaw);

/// The field-of-view constraint of planned yaw: wherever the horizontal speed |(v_x, v_y)|
/// exceeds speed_threshold, HeadingError <= half_angle.
struct HeadingConstraint {
  double half_angle = 0.0;       // rad, fov / 2 - margin
  double speed_threshold = 0.0;  // m/s, > 0
  int pieces = 1;                // pieces per primitive of the check (below)
};

/// Pieces per primitive of the heading check: max(n_samples, ceil(dt / 0.025 s),
/// ceil(2 sqrt(2) a_max dt / speed_threshold)); the last makes a piece's speed change
/// (<= sqrt(2) a_max h) at most half the threshold, so a piece near rest is never rejected for
/// its direction being undefined (HeadingConstraint, PrimitiveKeepsHeading).
int HeadingCheckPieces(int n_samples, double dt, double a_max, double speed_threshold);

/// One primitive: constant u for dt from `start`.
struct Primitive {
  PrimitiveState start;
  Eigen::Vector3d u{Eigen::Vector3d::Zero()};  // m/s^2 (acc) or m/s^3 (jrk)
  double dt = 0.0;                             // s
  ControlOrder order = ControlOrder::kAcc;
  bool has_yaw = false;  // planned yaw: start.yaw, start.yaw_rate and yaw_u are the yaw primitive
  double yaw_u = 0.0;    // rad/s^2, yaw acceleration

  /// State at local time t in [0, dt].
  PrimitiveState Evaluate(double t) const;
  /// Control effort integral of |u|^2 over [0, dt].
  double ControlCost() const { return u.squaredNorm() * dt; }
  /// Per-axis limit check on the first `dim` axes.
  bool WithinLimits(int dim, double v_max, double a_max) const;
  /// The primitive as a polynomial segment (degree 2 or 3).
  PolySegment ToSegment() const;
  /// The yaw primitive as a yaw segment (degree 2; degree 0 at start.yaw without has_yaw).
  YawSegment ToYawSegment() const;
  /// Yaw effort integral of w^2 over [0, dt] (0 without has_yaw).
  double YawCost() const { return has_yaw ? yaw_u * yaw_u * dt : 0.0; }
};

/// The heading constraint on [0, dt] of a primitive with has_yaw, in continuous time and
/// conservatively (a primitive that passes never violates it; some that would not are
/// rejected). Cut into hc.pieces pieces of length h; on a piece with end speeds s0, s1 (of the
/// horizontal velocity), end heading errors e0, e1, horizontal acceleration bound A (acc: |u_xy|,
/// jrk: the larger end |a_xy|, a is linear) and yaw rate bound R (the larger end |r|):
///  - |v(t)| <= (s0 + s1 + A h) / 2 on the piece: if that is <= speed_threshold, the piece is
///    below the threshold throughout and passes;
///  - else |v(t)| >= s_low = (s0 + s1 - A h) / 2, which must be > 0 (the direction is defined
///    and continuous), the error e(t) is Lipschitz with L = A / s_low + R (|d atan2 / dt| <=
///    |a| / |v|), so max e <= (e0 + e1 + L h) / 2, which must be <= half_angle.
bool PrimitiveKeepsHeading(const Primitive& pr, const HeadingConstraint& hc);

/// The per-axis control values {-u_max..u_max} with `samples` steps per side, dropping values
/// whose magnitude exceeds `limit` (a_max for acc, j_max for jrk) by more than 1e-9.
std::vector<double> AxisControlValues(double u_max, int samples, double limit);

/// All control vectors of the lattice: the Cartesian product of AxisControlValues over `dim`
/// axes (z = 0 in 2-D), x fastest.
std::vector<Eigen::Vector3d> ControlSet(int dim, double u_max, int samples, double limit);

/// The yaw inputs of the lattice: {-acc_max .. acc_max}, `samples` steps per side.
std::vector<double> YawControlValues(double acc_max, int samples);

}  // namespace quadloop::planner
