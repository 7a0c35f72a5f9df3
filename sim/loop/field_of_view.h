#pragma once
// Flying with a limited field of view (issue 19): the heading reference of yaw_mode velocity
// (YawFollower) and the outcome metric, the share of the path flown through space the map had
// seen before the vehicle entered it (SeenPathMeter).
//
// YawFollower: each controller update turns the heading toward the direction of a horizontal
// velocity minus the sensor's yaw offset (so the field of view's centre looks along it). The loop
// (ClosedLoop, LookVelocity) passes the reference's velocity, after the fact; only while the
// reference is slower than hold_speed (a vehicle waiting at rest for its map to grow) it passes
// the first faster velocity of the trajectory within 3 s, so that the sensor turns toward where
// the plan is about to go. The commanded rate is
//   r_des = sign(e) min(rate_max, sqrt(acc_max |e|), kYawFollowGain |e|),  e = wrap(target - yaw)
// (sqrt(a |e|): a stop at half the acceleration limit, so the heading does not overshoot; the
// linear zone near e = 0 keeps the rate free of chatter), approached at no more than acc_max, so
// the yaw rate (the controller's feed-forward) is continuous and bounded. Given a velocity below
// hold_speed the target is the current heading (the velocity has no direction at rest).
//
// SeenPathMeter: at every physics step, the vehicle's cell of the local map (the map's lattice,
// which the sliding window keeps) is compared with the cell of the step before; on entering a new
// cell, the cell counts as seen if the map held it free (kFree) at that moment, i.e. from scans
// taken before the entry. Each step's path length goes to the cell it ends in. The start cell
// counts as seen (the vehicle was put there). Fractions are over path length: all of it, and
// separately the steps flown at a speed above fast_speed_mps (the true |v| after the step).
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "planner/occupancy_grid.h"

namespace quadloop::sim {

constexpr double kYawFollowGain = 4.0;  // 1/s, yaw_mode velocity: rate per rad of error near 0

class YawFollower {
 public:
  /// yaw0: initial heading, rad; rate_max (rad/s), acc_max (rad/s^2) > 0; hold_speed_mps >= 0;
  /// sensor_offset_rad: the field of view's centre from the body heading.
  YawFollower(double yaw0 = 0.0, double rate_max = 1.0, double acc_max = 1.0,
              double hold_speed_mps = 0.0, double sensor_offset_rad = 0.0);
  /// One update of dt seconds (> 0) toward the direction of v_W (world, only x and y used).
  void Update(const Eigen::Vector3d& v_W, double dt);
  double yaw() const { return yaw_; }            // rad, in [-pi, pi]
  double yaw_rate() const { return yaw_rate_; }  // rad/s

 private:
  double yaw_, yaw_rate_ = 0.0;
  double rate_max_, acc_max_, hold_speed_, offset_;
};

/// What SeenPathMeter measured over a flight.
struct SeenPath {
  double path_m = 0.0;          // m, path length measured
  double seen_m = 0.0;          // m, of which in cells known free at entry
  double fast_path_m = 0.0;     // m, path flown faster than the threshold
  double fast_seen_m = 0.0;     // m, of which in cells known free at entry
  int entries = 0;              // cells entered
  int unseen_entries = 0;       // ... not known free at entry
  int unseen_fast_entries = 0;  // ... of which entered faster than the threshold
  /// seen_m / path_m; NaN when no path was flown.
  double fraction() const {
    return path_m > 0.0 ? seen_m / path_m : std::numeric_limits<double>::quiet_NaN();
  }
  /// fast_seen_m / fast_path_m; NaN when no path was flown fast.
  double fast_fraction() const {
    return fast_path_m > 0.0 ? fast_seen_m / fast_path_m : std::numeric_limits<double>::quiet_NaN();
  }
};

class SeenPathMeter {
 public:
  explicit SeenPathMeter(double fast_speed_mps = 1.0) : fast_speed_(fast_speed_mps) {}
  /// The vehicle's start at p_W (seen); clears the sums.
  void Start(const Eigen::Vector3d& p_W, const planner::OccupancyGrid& map);
  /// One step from p_from to p_to (world), flown at `speed` (m/s), with `map` as of now.
  void Step(const Eigen::Vector3d& p_from, const Eigen::Vector3d& p_to, double speed,
            const planner::OccupancyGrid& map);
  /// Whether a step to p_to enters another cell (Step then reads the map's cell of p_to).
  bool Entering(const Eigen::Vector3d& p_to, const planner::OccupancyGrid& map) const {
    return WorldCell(p_to, map) != cell_;
  }
  const SeenPath& result() const { return seen_; }

 private:
  // The cell of p_W on the map's lattice in world terms (unchanged when the window slides).
  static Eigen::Vector3i WorldCell(const Eigen::Vector3d& p_W, const planner::OccupancyGrid& map);

  double fast_speed_;
  SeenPath seen_;
  Eigen::Vector3i cell_{Eigen::Vector3i::Zero()};
  bool cell_seen_ = true;
};

}  // namespace quadloop::sim
