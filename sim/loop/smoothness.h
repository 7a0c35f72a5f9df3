#pragma once
// Smoothness of one flight (the thesis's comparison of the search-based and path-based
// pipelines, Fig. 4.12-4.13): the integral of squared jerk, the largest acceleration norm and
// the largest curvature, of the reference the controller was given and of the path flown.
//
// Both meters take a velocity sample at every controller update and decimate it to one sample
// every `sample_s` (kSmoothnessSampleS, 20 ms by default). Jerk is the second difference of
// those velocity samples (three-point, non-uniform spacing allowed): the same filter for the
// reference and for the flown path, so the two are comparable. Its gain against exact
// differentiation is (sin(w T / 2) / (w T / 2))^2: above 0.95 up to 6 Hz, 0.88 at 10 Hz, 0.57 at 20
// Hz, zero at 50 Hz, so rotor-lag and turbulence jerk above ~10 Hz is attenuated, not counted in
// full; a jump of the acceleration by da (acc-control primitives, where the reference's own jerk is
// an impulse) counts as about |da|^2 / T. The integral is the sum of |j_k|^2 times the time each
// sample stands for (half its two intervals, the first and last samples also the outer half
// intervals), exact for a polynomial velocity of degree <= 2.
//
// Acceleration and curvature: the reference's own acceleration at every controller update
// (AddReference), or for the flown path the central difference of the decimated velocity
// (AddFlown). Curvature kappa = |v x a| / |v|^3, only where |v| >= speed_floor_mps
// (kCurvatureSpeedFloorMps, 0.5 m/s): it is unbounded at rest, where the path has no direction.
#include <Eigen/Core>

namespace quadloop::sim {

constexpr double kSmoothnessSampleS = 0.02;      // s, decimated velocity sample period
constexpr double kCurvatureSpeedFloorMps = 0.5;  // m/s, curvature only at speeds above

/// What a meter measured.
struct Smoothness {
  double jerk_sq_integral = 0.0;  // m^2/s^5, integral of |jerk|^2 dt (second difference of v)
  double accel_max = 0.0;         // m/s^2, largest |a|
  double curvature_max = 0.0;     // 1/m, largest |v x a| / |v|^3 where |v| >= the speed floor
  double accel_step_max = 0.0;    // m/s^2, largest |a_k - a_{k-1}| between two updates
                                  // (AddReference only: its acceleration discontinuities)
};

/// Accumulates Smoothness from samples in time order; constant memory (no allocation per sample).
class SmoothnessMeter {
 public:
  explicit SmoothnessMeter(double sample_s = kSmoothnessSampleS,
                           double speed_floor_mps = kCurvatureSpeedFloorMps);

  /// A reference sample: velocity and its own acceleration at time t (s).
  void AddReference(double t, const Eigen::Vector3d& v, const Eigen::Vector3d& a);
  /// A flown sample: velocity only; acceleration from the decimated velocity.
  void AddFlown(double t, const Eigen::Vector3d& v);

  /// What the samples so far give (zeros for fewer than three decimated samples' jerk).
  Smoothness Result() const;

 private:
  // Takes (t, v) if it is due; returns true when a new decimated sample was taken.
  bool Decimate(double t, const Eigen::Vector3d& v);
  void Curvature(const Eigen::Vector3d& v, const Eigen::Vector3d& a);

  double sample_s_;
  double speed_floor_;
  // The last three decimated samples: index 2 the newest.
  double t_[3] = {0.0, 0.0, 0.0};
  Eigen::Vector3d v_[3];
  int n_ = 0;                       // decimated samples taken
  double t_first_ = 0.0;            // s, time of the first decimated sample
  double jerk_sq_inner_ = 0.0;      // sum of |j_k|^2 (h_k + h_k+1) / 2 over the inner samples
  double jerk_sq_first_end_ = 0.0;  // |j_1|^2 h_1 / 2: the first half interval
  double jerk_sq_last_end_ = 0.0;   // |j_N-2|^2 h_N-1 / 2: the last half interval
  Eigen::Vector3d a_prev_{Eigen::Vector3d::Zero()};
  bool has_a_prev_ = false;
  Smoothness s_;
};

}  // namespace quadloop::sim
