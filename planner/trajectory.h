// Piecewise-polynomial trajectories (the output of every planner) and their checks.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace quadloop::planner {

struct PlanningMap;

// One sample of a trajectory, world frame.
struct TrajectorySample {
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};  // position, m
  Eigen::Vector3d v{Eigen::Vector3d::Zero()};  // velocity, m/s
  Eigen::Vector3d a{Eigen::Vector3d::Zero()};  // acceleration, m/s^2
  Eigen::Vector3d j{Eigen::Vector3d::Zero()};  // jerk, m/s^3
  double yaw = 0.0;                            // heading, rad
  double yaw_rate = 0.0;                       // rad/s
};

// p(t) = sum_k coeffs.col(k) * t^k, local time t in [0, duration].
struct PolySegment {
  double duration = 0.0;                            // s
  Eigen::Matrix<double, 3, Eigen::Dynamic> coeffs;  // 3 x (degree+1), m / s^k
};

// psi(t) = sum_k coeffs[k] * t^k, local time t in [0, duration]: one piece of a yaw profile.
struct YawSegment {
  double duration = 0.0;   // s
  Eigen::VectorXd coeffs;  // degree+1 values, rad / s^k
};

// A piecewise polynomial, continuous (the caller's responsibility), with a constant heading
// `yaw`, or, if a yaw profile was appended (AppendYaw), the heading of that profile. The yaw
// profile has its own segments and times, independent of the position segments (the search
// planner's are aligned with its primitives); its pieces must join continuously (the caller's
// responsibility). Without a profile Sample() gives yaw = `yaw`, yaw_rate = 0, exactly as
// before the profile existed.
class Trajectory {
 public:
  // Appends a segment after the current end. Throws std::invalid_argument if the duration is
  // negative or not finite, or coeffs has no column.
  void Append(PolySegment s);
  double duration() const { return duration_; }  // s, sum of segment durations
  bool empty() const { return segments_.empty(); }
  const std::vector<PolySegment>& segments() const { return segments_; }
  // t clamped to [0, duration]; past the end: end position, derivatives of the last segment's
  // end. Empty trajectory: all zero. O(log n) segment lookup, Horner evaluation.
  // Yaw: from the profile if there is one, else `yaw` with rate 0. Profile time is clamped to
  // [0, yaw_duration()] like the position's; strictly after the profile's end the heading is
  // held: its end yaw, rate 0 (so a tail appended without a profile keeps the last heading).
  TrajectorySample Sample(double t) const;

  // Appends a yaw segment after the current end of the yaw profile. Throws
  // std::invalid_argument if the duration is negative or not finite, or coeffs is empty.
  void AppendYaw(YawSegment s);
  bool has_yaw_profile() const { return !yaw_segments_.empty(); }
  const std::vector<YawSegment>& yaw_segments() const { return yaw_segments_; }
  double yaw_duration() const { return yaw_duration_; }  // s, sum of yaw segment durations
  // Heading and rate of the profile at t (yaw, 0 without one), as Sample() fills them.
  void SampleYaw(double t, double* yaw_out, double* yaw_rate_out) const;

  double yaw = 0.0;  // constant heading, rad (used when there is no yaw profile)

 private:
  std::vector<PolySegment> segments_;
  std::vector<double> start_times_;  // start time of each segment, s
  double duration_ = 0.0;
  std::vector<YawSegment> yaw_segments_;
  std::vector<double> yaw_start_times_;  // start time of each yaw segment, s
  double yaw_duration_ = 0.0;
};

// Evaluates derivative `order` (0..) of a yaw segment at local time t (Horner).
double EvaluateYawSegment(const YawSegment& s, double t, int order);

// Evaluates derivative `order` (0..) of a segment at local time t (Horner).
Eigen::Vector3d EvaluateSegment(const PolySegment& s, double t, int order);

// A trajectory from `s` (position, velocity, acceleration) to rest within per-axis acceleration
// a_max (m/s^2, > 0), stopping about where constant deceleration would; one quintic per axis,
// duration max(0.3 s, (2 |v|_inf + |a|_inf) / a_max). Yaw: s.yaw, held (no profile, rate 0:
// a braking trajectory holds the heading it starts with; s.yaw_rate is dropped).
Trajectory MakeBrakingTrajectory(const TrajectorySample& s, double a_max);
// The duration of MakeBrakingTrajectory(s, a_max): max(0.3 s, (2 |v|_inf + |a|_inf) / a_max).
double BrakingDuration(const TrajectorySample& s, double a_max);
// A quintic from `s` to rest at `goal` (zero velocity and acceleration), duration from the
// distance, speed, v_max (m/s) and a_max (m/s^2): from rest it stays within both. Yaw: s.yaw.
Trajectory MakeSettleTrajectory(const TrajectorySample& s, const Eigen::Vector3d& goal,
                                double v_max, double a_max);
// One quintic from `s` to rest at `goal` over `duration` (s, > 0). Yaw: s.yaw.
Trajectory MakeQuinticToRest(const TrajectorySample& s, const Eigen::Vector3d& goal,
                             double duration);
// Appends the segments of `tail` (which must start where `head` ends) to `head`; the yaw of
// `head` is kept. Yaw: if `tail` has no yaw profile, head's yaw (constant, or its profile, held
// after its end) continues through the tail. If `tail` has one, head's profile (or, without
// one, head's constant yaw) is held up to head's end and tail's yaw segments follow (their
// continuity with head's heading is the caller's responsibility).
void AppendTrajectory(Trajectory* head, const Trajectory& tail);

// Exact integral over the whole trajectory of |d^order p / dt^order|^2 dt (e.g. order 2: the
// "acc" control effort Jq, order 3: the "jrk" one).
double IntegralSquaredDerivative(const Trajectory& traj, int order);

// Result of sampling a trajectory against a map and dynamic limits.
struct TrajectoryCheck {
  bool collision_free = true;     // every sample on a free cell of the inflated map
  bool within_limits = true;      // per-axis |v| <= v_max and |a| <= a_max (+1e-6 slack)
  double min_clearance_m = 0.0;   // min raw-map Clearance over the samples, m
  double max_speed = 0.0;         // max per-axis |v| over the samples, m/s
  double max_acc = 0.0;           // max per-axis |a| over the samples, m/s^2
  double first_collision_t = -1;  // time of the first colliding sample, s (-1 if none)
};

// Samples with a time step <= resolution / max speed (so consecutive samples are at most one
// cell apart) and the segment ends. Limits are per axis (L-inf), as the primitive planners use.
TrajectoryCheck CheckTrajectoryDetailed(const Trajectory& traj, const PlanningMap& map,
                                        double v_max, double a_max);
// True iff collision-free and within limits; writes the minimum clearance if non-null.
bool CheckTrajectory(const Trajectory& traj, const PlanningMap& map, double v_max, double a_max,
                     double* min_clearance);

}  // namespace quadloop::planner
