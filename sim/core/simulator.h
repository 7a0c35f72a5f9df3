#pragma once
// Simulator: the MuJoCo Pelican in a static world, with rotor lag, wind and drag, and detection
// of terminal outcomes. Owns the mjModel/mjData (no MuJoCo type leaves sim/).
//
// Step() order, every physics step of `sim.timestep` s:
//   1. wind sample at the vehicle (air velocity, direct force disturbance)
//   2. drag on the air-relative velocity + disturbance force -> xfrc_applied of the vehicle body
//   3. rotor lag: actual thrust follows the command, tau 0.0125 s up / 0.025 s down (exact
//      first-order step), written to the thrust actuators' ctrl
//   4. mj_step
//   5. outcome checks: contact vehicle-world = crash, outside the world's box = fly-away,
//      NaN/Inf state or a MuJoCo warning = diverged, time >= mission.max_time = timeout.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "controller/types.h"
#include "planner/local_map.h"
#include "sim/core/mujoco_ptr.h"
#include "sim/core/wind.h"
#include "sim/scenario/scenario.h"

namespace quadloop::sim {

enum class Outcome {
  kRunning,
  kGoal,
  kCrash,
  kFlyAway,
  kDiverged,
  kTimeout,
  kStuck,
  kGoalUnreachable
};
/// "running", "goal", "crash", "fly_away", "diverged", "timeout", "stuck", "goal_unreachable"
/// (stuck while the mission goal lies inside an obstacle of the map, inflation included).
const char* ToString(Outcome outcome);
/// The Outcome named `name` (ToString's names); false for any other name.
bool ParseOutcome(const std::string& name, Outcome* outcome);

/// What a world file says about itself (custom numerics quadloop_start/goal/bounds).
struct WorldInfo {
  Eigen::Vector3d start{0.0, 0.0, 1.5};                          // default mission start, m
  Eigen::Vector3d goal{10.0, 0.0, 1.5};                          // default mission goal, m
  Eigen::Vector3d bounds_min{Eigen::Vector3d::Constant(-50.0)};  // fly-away box, m
  Eigen::Vector3d bounds_max{Eigen::Vector3d::Constant(50.0)};
};

/// Rotor time constants (RotorS Pelican), s.
constexpr double kRotorTauUp = 0.0125;
constexpr double kRotorTauDown = 0.025;

class Simulator {
 public:
  /// Loads config.model and config.world and composes them. Throws WorldError (bad MJCF, a world
  /// that is not static, has actuators, no geoms, an <include>, a wrong or unknown quadloop_*
  /// numeric, or a start/goal outside its bounds; vehicle parts missing) or ConfigError. The
  /// vehicle starts at the mission start (config, else the world's) at rest with rotors at hover
  /// thrust.
  explicit Simulator(const ScenarioConfig& config);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Puts the vehicle's CoM at p_W with velocity v_W and heading yaw (rad), clears the outcome,
  /// time and wind state (re-seeded from the scenario seed: Reset gives the same run again).
  void Reset(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W = Eigen::Vector3d::Zero(),
             double yaw = 0.0, bool rotors_at_hover = true);

  /// Commanded rotor thrusts, N, rotor order of controller/types.h; clamped to the model range.
  void SetRotorThrustCommand(const Eigen::Vector4d& thrust_N);
  /// An extra external force on the vehicle, world, N (for tests and disturbance studies).
  void SetExtraForce(const Eigen::Vector3d& force_W) { extra_force_W_ = force_W; }

  /// One physics step.
  void Step();

  double time() const;
  double timestep() const;
  controller::VehicleState TrueState() const;
  const controller::VehicleParams& vehicle() const { return vehicle_; }
  /// Actual rotor thrusts after the lag, N.
  Eigen::Vector4d RotorThrust() const { return thrust_; }
  Eigen::Vector4d RotorThrustCommand() const { return command_; }
  /// Air velocity at the vehicle in the last step, world, m/s.
  Eigen::Vector3d AirVelocity() const { return air_W_; }
  /// Drag + disturbance force applied in the last step, world, N.
  Eigen::Vector3d AppliedForce() const { return applied_force_W_; }
  /// kRunning, or the first terminal event seen (latched until Reset).
  Outcome outcome() const { return outcome_; }
  double outcome_time() const { return outcome_time_; }
  /// What caused the outcome, e.g. the geom that was hit.
  const std::string& outcome_detail() const { return outcome_detail_; }
  /// Marks an outcome decided outside the physics (goal, stuck) if none is latched yet.
  void DeclareOutcome(Outcome outcome, const std::string& detail);

  const WorldInfo& world() const { return world_; }
  const ScenarioConfig& config() const { return config_; }
  /// Mission start and goal after the world's defaults are applied.
  const Eigen::Vector3d& mission_start() const { return start_; }
  const Eigen::Vector3d& mission_goal() const { return goal_; }

  // For sim/ components (lidar, renderer, rasteriser): the MuJoCo model and data.
  const mjModel_* model() const { return model_.get(); }
  const mjData_* data() const { return data_.get(); }
  int vehicle_body() const { return vehicle_body_; }
  int lidar_site() const { return lidar_site_; }
  /// True if geom `g` belongs to the vehicle.
  bool IsVehicleGeom(int g) const;
  /// Largest horizontal distance from the vehicle body's origin to a point of its collision
  /// geometry (geoms with contype or conaffinity != 0), at the model's attitude, m: the radius of
  /// the vehicle's hull (0.35 m for models/pelican.xml).
  double hull_radius_m() const { return hull_radius_m_; }
  /// The collision geoms (as for hull_radius_m) relative to the body origin at the model's
  /// attitude, upright, for planner::LocalMap::MarkBodyFree.
  const std::vector<planner::BodyPart>& body_parts() const { return body_parts_; }

 private:
  // Which of quadloop_start / quadloop_goal the world gave (for whose fault a bad one is).
  struct WorldNumericsGiven {
    bool start = false;
    bool goal = false;
  };
  // Construction stages, in order.
  void ComposeModel(const std::string& model_path, const std::string& world_path);
  void FindVehicle(const std::string& model_path, const std::string& world_path);
  void ApplyNumerics();
  WorldNumericsGiven ReadWorldNumerics(const std::string& world_path);
  void ResolveMission(const WorldNumericsGiven& given, const std::string& world_path);
  void CheckInsideBounds(const Eigen::Vector3d& p, const std::string& key,
                         const std::string& numeric, bool in_world,
                         const std::string& world_path) const;
  void CheckWorldHasGeoms(const std::string& world_path) const;
  void FindRotors(const std::string& model_path);
  void ExtractVehicleParams(const std::string& model_path);
  Eigen::Matrix3d InertiaAbout(const Eigen::Vector3d& com_W) const;
  void ReadRotors(const Eigen::Vector3d& com_W, const std::string& model_path);
  void ReadHullRadius(const std::string& model_path);

  void CheckOutcome();
  void Latch(Outcome outcome, const std::string& detail);

  ScenarioConfig config_;
  ModelPtr model_;
  DataPtr data_;
  controller::VehicleParams vehicle_;
  WorldInfo world_;
  Eigen::Vector3d start_, goal_;
  int vehicle_body_ = -1;
  int lidar_site_ = -1;
  double hull_radius_m_ = 0.0;
  std::vector<planner::BodyPart> body_parts_;
  int qpos_adr_ = 0;
  int qvel_adr_ = 0;
  std::array<int, 4> rotor_actuator_{};
  Eigen::Vector3d com_B_{Eigen::Vector3d::Zero()};  // CoM of the vehicle in its root body frame
  Eigen::Vector4d command_{Eigen::Vector4d::Zero()};
  Eigen::Vector4d thrust_{Eigen::Vector4d::Zero()};
  Eigen::Vector3d air_W_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d applied_force_W_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d extra_force_W_{Eigen::Vector3d::Zero()};
  std::unique_ptr<WindModel> wind_;
  Outcome outcome_ = Outcome::kRunning;
  double outcome_time_ = 0.0;
  std::string outcome_detail_;
  int warnings_seen_ = 0;
};

}  // namespace quadloop::sim
