#include "sim/loop/smoothness.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "config/check.h"

namespace quadloop::sim {

SmoothnessMeter::SmoothnessMeter(double sample_s, double speed_floor_mps)
    : sample_s_(sample_s), speed_floor_(speed_floor_mps) {
  QUADLOOP_CHECK(sample_s > 0.0 && speed_floor_mps > 0.0,
                 "SmoothnessMeter needs a positive sample period and speed floor");
  for (Eigen::Vector3d& v : v_) v.setZero();
}

// Every sample_s of time from the first sample on (counted from it, so no drift); the newest
// three are kept, and with three the jerk of the middle one is added.
bool SmoothnessMeter::Decimate(double t, const Eigen::Vector3d& v) {
  if (n_ > 0 && t < t_first_ + n_ * sample_s_ - 1e-6 * sample_s_) return false;
  if (n_ == 0) t_first_ = t;
  t_[0] = t_[1];
  t_[1] = t_[2];
  t_[2] = t;
  v_[0] = v_[1];
  v_[1] = v_[2];
  v_[2] = v;
  ++n_;
  if (n_ < 3) return true;
  const double h1 = t_[1] - t_[0], h2 = t_[2] - t_[1];
  const Eigen::Vector3d j = 2.0 * ((v_[2] - v_[1]) / h2 - (v_[1] - v_[0]) / h1) / (h1 + h2);
  const double j2 = j.squaredNorm();
  jerk_sq_inner_ += j2 * 0.5 * (h1 + h2);
  if (n_ == 3) jerk_sq_first_end_ = j2 * 0.5 * h1;
  jerk_sq_last_end_ = j2 * 0.5 * h2;
  return true;
}

void SmoothnessMeter::Curvature(const Eigen::Vector3d& v, const Eigen::Vector3d& a) {
  const double speed = v.norm();
  if (speed < speed_floor_) return;
  s_.curvature_max = std::max(s_.curvature_max, v.cross(a).norm() / (speed * speed * speed));
}

void SmoothnessMeter::AddReference(double t, const Eigen::Vector3d& v, const Eigen::Vector3d& a) {
  Decimate(t, v);
  s_.accel_max = std::max(s_.accel_max, a.norm());
  if (has_a_prev_) s_.accel_step_max = std::max(s_.accel_step_max, (a - a_prev_).norm());
  a_prev_ = a;
  has_a_prev_ = true;
  Curvature(v, a);
}

void SmoothnessMeter::AddFlown(double t, const Eigen::Vector3d& v) {
  if (!Decimate(t, v) || n_ < 3) return;
  // Central difference at the middle sample, exact for a quadratic velocity.
  const double h1 = t_[1] - t_[0], h2 = t_[2] - t_[1];
  const Eigen::Vector3d d1 = (v_[1] - v_[0]) / h1, d2 = (v_[2] - v_[1]) / h2;
  const Eigen::Vector3d a = (h2 * d1 + h1 * d2) / (h1 + h2);
  s_.accel_max = std::max(s_.accel_max, a.norm());
  Curvature(v_[1], a);
}

Smoothness SmoothnessMeter::Result() const {
  Smoothness out = s_;
  out.jerk_sq_integral = n_ >= 3 ? jerk_sq_inner_ + jerk_sq_first_end_ + jerk_sq_last_end_ : 0.0;
  return out;
}

}  // namespace quadloop::sim
