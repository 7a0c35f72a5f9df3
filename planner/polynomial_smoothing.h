// Minimum-jerk / minimum-snap piecewise polynomials through waypoints with given segment times
// (Richter, Bry & Roy 2013, unconstrained formulation; solved exactly as a dense linear system).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "config/param.h"
#include "planner/trajectory.h"

namespace quadloop::planner {

// Derivative whose squared integral is minimised: 3 = jerk (quintic segments),
// 4 = snap (degree-7 segments).
enum class SmoothingOrder { kMinJerk = 3, kMinSnap = 4 };

// `planner.path_based.order` names (config::ParseChoice, config::ToString).
inline const auto& EnumNames(SmoothingOrder) {
  static constexpr config::EnumName<SmoothingOrder> kNames[] = {
      {SmoothingOrder::kMinJerk, "min_jerk"}, {SmoothingOrder::kMinSnap, "min_snap"}};
  return kNames;
}

// Boundary state at the start of the trajectory, world frame. The end is at rest (v = a = 0).
struct SmoothingStart {
  Eigen::Vector3d v{Eigen::Vector3d::Zero()};  // m/s
  Eigen::Vector3d a{Eigen::Vector3d::Zero()};  // m/s^2
};

// Piecewise polynomial of degree 2r-1 (r = order) through waypoints[0..n] with segment i from
// waypoints[i] to waypoints[i+1] taking segment_times[i] seconds (n segments, all > 0), that
// minimises sum_i int |d^r p / dt^r|^2 dt subject to: p(waypoint times) = waypoints, start
// v, a = `start`, end v = a = 0, and continuity of derivatives 0..r-1 at interior waypoints
// (all other end-point derivatives are free; the optimum is then C^(2r-2)).
// Throws std::invalid_argument on fewer than 2 waypoints, a size mismatch, or a non-positive
// or non-finite time.
Trajectory SmoothThroughWaypoints(const std::vector<Eigen::Vector3d>& waypoints,
                                  const std::vector<double>& segment_times,
                                  const SmoothingStart& start, SmoothingOrder order);

// Rest-to-rest time of a trapezoidal (or triangular) speed profile over `length` m with speed
// limit v_max (m/s) and acceleration limit a_max (m/s^2). 0 for length 0.
double TrapezoidalTime(double length, double v_max, double a_max);

// Time allocation along a whole path (not rest-to-rest per segment): a speed profile over the
// waypoints' polyline with a speed limit at each interior corner, then forward and backward
// passes at a_max and trapezoidal segments.
//   Corner limit at waypoint i, turn angle theta_i (angle between the incoming and outgoing
//   directions, 0 straight on, pi back): the arc tangent to both legs at d_i = half the shorter
//   leg from the corner has radius R_i = d_i / tan(theta_i / 2), and turning on it at a_max
//   allows v_i <= sqrt(a_max R_i) (v_max on a straight line, 0 for a reversal).
//   Ends: speed start_speed at waypoint 0 (kept even if the path is too short to brake from it:
//   that segment then decelerates uniformly), 0 at the last.
//   Passes: v_{i+1} <= sqrt(v_i^2 + 2 a_max L_i) forward, v_i <= sqrt(v_{i+1}^2 + 2 a_max L_i)
//   backward, so that every segment can join its end speeds within a_max.
//   Segment i: accelerate at a_max to min(v_max, the triangle's peak), cruise, decelerate at
//   a_max to v_{i+1}; its time is at least min_segment_time.
struct PathProfile {
  std::vector<double> corner_limit;   // m/s, per waypoint: the corner limit (ends: their speed)
  std::vector<double> speed;          // m/s, per waypoint: the profile's speed
  std::vector<double> segment_times;  // s, per segment
};
// Throws std::invalid_argument on fewer than 2 waypoints or v_max, a_max <= 0.
PathProfile PathSpeedProfile(const std::vector<Eigen::Vector3d>& waypoints, double start_speed,
                             double v_max, double a_max, double min_segment_time = 0.0);

}  // namespace quadloop::planner
