#pragma once
// ChaseCamera: where the renderer's chase camera sits, keeping the vehicle in view.
//
// The wanted placement is behind the vehicle along its heading, chase_distance back and
// chase_height up, looking at the vehicle's body origin (RenderConfig). When a world geom lies
// between that place and the vehicle, the camera moves in along its line of sight until every
// sight line is clear:
//   sight lines  from sample points on the vehicle (every vehicle geom's centre, and the rim of
//                the off-centre round geoms: the rotor tips) to the camera, each a thin cone
//                that widens to kNearMargin at the camera (the near plane must not cut a geom);
//   clearance    sphere tracing of those cones through WorldGeometry's exact signed distance
//                (all static geoms, visual-only ones and the ground plane included);
//   look-ahead   the same for the pose extrapolated kLookAhead seconds ahead (velocity, the
//                acceleration since the last frame up to kLookAheadAccel, yaw rate), so the
//                camera starts moving in before a pillar crosses the line of sight, also when
//                the vehicle is turning toward it;
//   smoothing    in sim time: in towards the clear distance with time constant kTimeConstantIn
//                but at most kSpeedIn m/s, out at kSpeedOut m/s, and never beyond the distance
//                clear now, so no drawn frame is blocked (unless even kMinDistance, the nearest
//                the camera comes, is).
// Unobstructed, the placement is exactly the wanted one. The state depends only on the sequence
// of (time, pose) given to Update, hence only on the flight; a step back in time or a gap longer
// than kMaxGap restarts the smoothing (e.g. a Simulator::Reset between frames).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

namespace quadloop::sim {

class Simulator;
class WorldGeometry;

/// A placement of MuJoCo's free camera, world frame.
struct ChasePlacement {
  Eigen::Vector3d lookat_W{Eigen::Vector3d::Zero()};  // m, the point looked at (vehicle origin)
  double azimuth_rad = 0.0;        // heading of the line of sight in the x-y plane, rad
  double elevation_rad = 0.0;      // of the line of sight, rad (negative: looking down)
  double distance_m = 0.0;         // from the camera to lookat_W, m
  double wanted_distance_m = 0.0;  // hypot(chase_distance, chase_height), m
  /// Camera position, world, m.
  Eigen::Vector3d position_W() const;
};

/// The vehicle's pose for the chase camera, world frame.
struct ChasePose {
  double time_s = 0.0;                                // sim time, s
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};       // vehicle body origin, m
  Eigen::Matrix3d R_WB{Eigen::Matrix3d::Identity()};  // body-to-world rotation
  Eigen::Vector3d v_W{Eigen::Vector3d::Zero()};       // velocity, m/s
  double yaw_rate = 0.0;                              // rad/s, about world z
};

class ChaseCamera {
 public:
  static constexpr double kNearMargin = 0.2;       // m, cone radius at the camera
  static constexpr double kMinDistance = 0.8;      // m, nearest camera distance
  static constexpr double kLookAhead = 0.5;        // s, pose extrapolation horizon
  static constexpr int kLookAheadSteps = 5;        // extrapolated poses within it
  static constexpr double kLookAheadAccel = 10.0;  // m/s^2, most acceleration extrapolated
  static constexpr double kTimeConstantIn = 0.1;   // s, moving in ...
  static constexpr double kSpeedIn = 6.0;          // m/s, ... at most this fast
  static constexpr double kSpeedOut = 1.0;         // m/s, moving back out
  static constexpr double kMaxGap = 0.5;           // s, longer gaps restart the smoothing

  /// The world of `sim` (all geoms but the vehicle's) and the vehicle's sample points, from the
  /// sim's current state. chase_distance > 0, chase_height: RenderConfig's, m. `occlusion`
  /// false: always the wanted placement (for comparison). Throws WorldGeometry's WorldError if a
  /// world geom is not static.
  ChaseCamera(const Simulator& sim, double chase_distance, double chase_height,
              bool occlusion = true);
  ~ChaseCamera();
  ChaseCamera(const ChaseCamera&) = delete;
  ChaseCamera& operator=(const ChaseCamera&) = delete;

  /// The placement for `pose` (call once per drawn frame, in time order).
  ChasePlacement Update(const ChasePose& pose);

  /// Largest camera distance in [kMinDistance, wanted] at which every sight line of `pose` is
  /// clear (kMinDistance if none is), m; no smoothing.
  double ClearDistance(const ChasePose& pose) const;

  /// Vehicle sample points, body frame, m.
  const std::vector<Eigen::Vector3d>& sample_points_B() const { return points_B_; }

 private:
  ChasePlacement Wanted(const ChasePose& pose) const;
  bool ConeClear(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double* blocked_at) const;

  double chase_distance_;
  double chase_height_;
  bool occlusion_;
  std::unique_ptr<WorldGeometry> world_;
  std::vector<Eigen::Vector3d> points_B_;
  bool started_ = false;
  double last_time_ = 0.0;
  double distance_ = 0.0;                              // smoothed camera distance, m
  Eigen::Vector3d last_v_W_{Eigen::Vector3d::Zero()};  // velocity of the last frame, m/s
};

}  // namespace quadloop::sim
