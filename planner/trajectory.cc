#include "planner/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "planner/planning_map.h"

namespace quadloop::planner {

void Trajectory::Append(PolySegment s) {
  if (!(s.duration >= 0.0) || !std::isfinite(s.duration)) {
    throw std::invalid_argument("Trajectory::Append: duration: " + std::to_string(s.duration) +
                                ": allowed finite >= 0");
  }
  if (s.coeffs.cols() == 0) {
    throw std::invalid_argument("Trajectory::Append: coeffs: 0 columns: allowed >= 1");
  }
  start_times_.push_back(duration_);
  duration_ += s.duration;
  segments_.push_back(std::move(s));
}

Eigen::Vector3d EvaluateSegment(const PolySegment& s, double t, int order) {
  const int n = static_cast<int>(s.coeffs.cols());
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  // Horner on the order-th derivative: coefficient k contributes k!/(k-order)! t^(k-order).
  for (int k = n - 1; k >= order; --k) {
    double fall = 1.0;
    for (int m = 0; m < order; ++m) fall *= k - m;
    r = r * t + fall * s.coeffs.col(k);
  }
  return r;
}

void Trajectory::AppendYaw(YawSegment s) {
  if (!(s.duration >= 0.0) || !std::isfinite(s.duration)) {
    throw std::invalid_argument("Trajectory::AppendYaw: duration: " + std::to_string(s.duration) +
                                ": allowed finite >= 0");
  }
  if (s.coeffs.size() == 0) {
    throw std::invalid_argument("Trajectory::AppendYaw: coeffs: 0 values: allowed >= 1");
  }
  yaw_start_times_.push_back(yaw_duration_);
  yaw_duration_ += s.duration;
  yaw_segments_.push_back(std::move(s));
}

double EvaluateYawSegment(const YawSegment& s, double t, int order) {
  const int n = static_cast<int>(s.coeffs.size());
  double r = 0.0;
  for (int k = n - 1; k >= order; --k) {
    double fall = 1.0;
    for (int m = 0; m < order; ++m) fall *= k - m;
    r = r * t + fall * s.coeffs[k];
  }
  return r;
}

void Trajectory::SampleYaw(double t, double* yaw_out, double* yaw_rate_out) const {
  if (yaw_segments_.empty()) {
    *yaw_out = yaw;
    *yaw_rate_out = 0.0;
    return;
  }
  if (!(t > 0.0)) t = 0.0;  // also maps NaN to 0
  const bool held = t > yaw_duration_;
  if (held) t = yaw_duration_;
  auto it = std::upper_bound(yaw_start_times_.begin(), yaw_start_times_.end(), t);
  std::size_t i = it == yaw_start_times_.begin()
                      ? 0
                      : static_cast<std::size_t>(it - yaw_start_times_.begin()) - 1;
  const YawSegment& s = yaw_segments_[i];
  const double tl = std::min(std::max(t - yaw_start_times_[i], 0.0), s.duration);
  *yaw_out = EvaluateYawSegment(s, tl, 0);
  *yaw_rate_out = held ? 0.0 : EvaluateYawSegment(s, tl, 1);
}

TrajectorySample Trajectory::Sample(double t) const {
  TrajectorySample out;
  SampleYaw(t, &out.yaw, &out.yaw_rate);
  if (segments_.empty()) return out;
  if (!(t > 0.0)) t = 0.0;  // also maps NaN to 0
  if (t > duration_) t = duration_;
  // Last segment whose start time is <= t.
  auto it = std::upper_bound(start_times_.begin(), start_times_.end(), t);
  std::size_t i =
      it == start_times_.begin() ? 0 : static_cast<std::size_t>(it - start_times_.begin()) - 1;
  const PolySegment& s = segments_[i];
  const double tl = std::min(std::max(t - start_times_[i], 0.0), s.duration);
  out.p = EvaluateSegment(s, tl, 0);
  out.v = EvaluateSegment(s, tl, 1);
  out.a = EvaluateSegment(s, tl, 2);
  out.j = EvaluateSegment(s, tl, 3);
  return out;
}

namespace {
// One quintic per axis from (p0, v0, a0) to (p1, v1 = 0, a1 = 0) over T.
PolySegment QuinticToRest(const TrajectorySample& s, const Eigen::Vector3d& p1, double T) {
  PolySegment seg;
  seg.duration = T;
  seg.coeffs.resize(3, 6);
  for (int a = 0; a < 3; ++a) {
    const double p0 = s.p[a], v0 = s.v[a], a0 = s.a[a], d = p1[a] - p0;
    seg.coeffs(a, 0) = p0;
    seg.coeffs(a, 1) = v0;
    seg.coeffs(a, 2) = 0.5 * a0;
    seg.coeffs(a, 3) = (20 * d - 12 * v0 * T - 3 * a0 * T * T) / (2 * std::pow(T, 3));
    seg.coeffs(a, 4) = (-30 * d + 16 * v0 * T + 3 * a0 * T * T) / (2 * std::pow(T, 4));
    seg.coeffs(a, 5) = (12 * d - 6 * v0 * T - a0 * T * T) / (2 * std::pow(T, 5));
  }
  return seg;
}
}  // namespace

double BrakingDuration(const TrajectorySample& s, double a_max) {
  const double speed = s.v.cwiseAbs().maxCoeff();
  return std::max(0.3, 2.0 * speed / a_max + s.a.cwiseAbs().maxCoeff() / a_max);
}

Trajectory MakeBrakingTrajectory(const TrajectorySample& s, double a_max) {
  const double T = BrakingDuration(s, a_max);
  const Eigen::Vector3d p1 = s.p + 0.5 * s.v * T + s.a * T * T / 12.0;
  Trajectory t;
  t.Append(QuinticToRest(s, p1, T));
  t.yaw = s.yaw;
  return t;
}

Trajectory MakeSettleTrajectory(const TrajectorySample& s, const Eigen::Vector3d& goal,
                                double v_max, double a_max) {
  const double dist = (goal - s.p).norm();
  const double speed = s.v.norm();
  const double T =
      std::max({0.5, 1.875 * dist / v_max, 2.0 * speed / a_max, std::sqrt(5.8 * dist / a_max)});
  Trajectory t;
  t.Append(QuinticToRest(s, goal, T));
  t.yaw = s.yaw;
  return t;
}

Trajectory MakeQuinticToRest(const TrajectorySample& s, const Eigen::Vector3d& goal,
                             double duration) {
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw std::invalid_argument("MakeQuinticToRest: duration: " + std::to_string(duration) +
                                ": allowed finite > 0");
  }
  Trajectory t;
  t.Append(QuinticToRest(s, goal, duration));
  t.yaw = s.yaw;
  return t;
}

void AppendTrajectory(Trajectory* head, const Trajectory& tail) {
  if (tail.has_yaw_profile()) {
    // Hold head's heading up to its end, then tail's profile.
    const double gap = head->duration() - head->yaw_duration();
    if (!head->has_yaw_profile() || gap > 0.0) {
      double psi = 0.0, rate = 0.0;
      head->SampleYaw(head->yaw_duration(), &psi, &rate);
      YawSegment hold;
      hold.duration = std::max(0.0, gap);
      hold.coeffs = Eigen::VectorXd::Constant(1, psi);
      head->AppendYaw(hold);
    }
    for (const YawSegment& s : tail.yaw_segments()) head->AppendYaw(s);
  }
  for (const PolySegment& s : tail.segments()) head->Append(s);
}

double IntegralSquaredDerivative(const Trajectory& traj, int order) {
  double total = 0.0;
  for (const PolySegment& s : traj.segments()) {
    const int n = static_cast<int>(s.coeffs.cols());
    if (n <= order) continue;
    // Coefficients of the derivative, then int_0^T (sum_i c_i t^i)^2 dt per axis.
    Eigen::MatrixXd c(3, n - order);
    for (int k = order; k < n; ++k) {
      double fall = 1.0;
      for (int m = 0; m < order; ++m) fall *= k - m;
      c.col(k - order) = fall * s.coeffs.col(k);
    }
    const int m = n - order;
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) {
        total += c.col(i).dot(c.col(j)) * std::pow(s.duration, i + j + 1) / (i + j + 1);
      }
    }
  }
  return total;
}

namespace {
// Steps for one segment so that consecutive samples are at most half a cell apart.
int SampleSteps(const PolySegment& s, double resolution) {
  double peak = 1e-3;
  constexpr int kProbe = 64;
  for (int i = 0; i <= kProbe; ++i) {
    peak = std::max(peak, EvaluateSegment(s, s.duration * i / kProbe, 1).norm());
  }
  const double dt_max = 0.5 * resolution / peak;
  constexpr double kMaxSteps = 2e6;
  return static_cast<int>(std::max(1.0, std::min(kMaxSteps, std::ceil(s.duration / dt_max))));
}
}  // namespace

TrajectoryCheck CheckTrajectoryDetailed(const Trajectory& traj, const PlanningMap& map,
                                        double v_max, double a_max) {
  TrajectoryCheck check;
  check.min_clearance_m = std::numeric_limits<double>::infinity();
  if (traj.empty()) {
    check.min_clearance_m = 0.0;
    return check;
  }
  constexpr double kSlack = 1e-6;
  double t0 = 0.0;
  for (const PolySegment& s : traj.segments()) {
    // The peak speed is estimated on a fine grid; half a cell per step leaves a margin.
    const int steps = SampleSteps(s, map.resolution());
    for (int i = 0; i <= steps; ++i) {
      const double tl = s.duration * i / steps;
      const Eigen::Vector3d p = EvaluateSegment(s, tl, 0);
      const Eigen::Vector3d v = EvaluateSegment(s, tl, 1);
      const Eigen::Vector3d a = EvaluateSegment(s, tl, 2);
      check.max_speed = std::max(check.max_speed, v.cwiseAbs().maxCoeff());
      check.max_acc = std::max(check.max_acc, a.cwiseAbs().maxCoeff());
      check.min_clearance_m = std::min(check.min_clearance_m, map.Clearance(p));
      if (!map.IsFree(p) && check.collision_free) {
        check.collision_free = false;
        check.first_collision_t = t0 + tl;
      }
    }
    t0 += s.duration;
  }
  // A 2-D map ignores z, a 3-D map uses all axes; the limits are per axis either way.
  check.within_limits = check.max_speed <= v_max + kSlack && check.max_acc <= a_max + kSlack;
  return check;
}

bool CheckTrajectory(const Trajectory& traj, const PlanningMap& map, double v_max, double a_max,
                     double* min_clearance) {
  const TrajectoryCheck c = CheckTrajectoryDetailed(traj, map, v_max, a_max);
  if (min_clearance) *min_clearance = c.min_clearance_m;
  return c.collision_free && c.within_limits;
}

}  // namespace quadloop::planner
