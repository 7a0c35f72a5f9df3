// The full cascade: state + flat-output reference -> four rotor thrusts.
//   position loop (PD + acceleration feed-forward, tilt/collective limits)  -> desired force
//   desired attitude from force and yaw; body-rate feed-forward from jerk  -> R_d, w_d
//   geometric SO(3) attitude loop                                          -> moment
//   mixer with roll/pitch-before-yaw saturation                            -> rotor thrusts
#pragma once

#include <Eigen/Core>

#include "controller/attitude_controller.h"
#include "controller/controller_config.h"
#include "controller/mixer.h"
#include "controller/position_controller.h"
#include "controller/types.h"

namespace quadloop::controller {

// Seam between the simulator and a controller.
class Controller {
 public:
  virtual ~Controller() = default;
  // One control update (called at rate_hz). Returns rotor thrusts in N, contract rotor order,
  // each within [thrust_min_N, thrust_max_N].
  virtual Eigen::Vector4d Update(const VehicleState& state, const Reference& ref) = 0;
  // True iff the last Update() could not give what its control law asked for: a limit of the
  // position loop (tilt or collective) was active, or the mixer had to give something up. False
  // before the first Update().
  virtual bool saturated() const = 0;
};

// Everything the last Update() computed, for logs and tests.
struct TrackingDiagnostics {
  PositionOutput position;                            // desired force, errors
  Eigen::Matrix3d R_WD{Eigen::Matrix3d::Identity()};  // desired attitude (body-to-world)
  Eigen::Vector3d w_d_D{Eigen::Vector3d::Zero()};     // desired body rates, desired frame
  double collective_N = 0.0;                          // requested collective (before mixer)
  AttitudeOutput attitude;                            // moment, e_R, e_w
  Eigen::Vector4d wrench{Eigen::Vector4d::Zero()};    // requested [f; M], N and N m
  MixerReport mixer;                                  // what the mixer gave up
  Eigen::Vector4d thrust_N{Eigen::Vector4d::Zero()};  // rotor command, N
};

// Stateless between updates (no integrator, no filter): Update() depends only on its arguments.
// The desired angular acceleration w_d_dot of the attitude law is taken as zero (the reference
// carries no snap); the jerk feed-forward w_d is used only while the position loop's force is not
// clipped by the tilt or collective limits.
class TrackingController : public Controller {
 public:
  // Validates the config (std::invalid_argument) and the vehicle (mass > 0, inertia positive
  // definite, thrust range, invertible allocation; std::invalid_argument).
  TrackingController(const ControllerConfig& config, const VehicleParams& params);

  Eigen::Vector4d Update(const VehicleState& state, const Reference& ref) override;
  // PositionOutput::limited or MixerReport::saturated of the last Update().
  bool saturated() const override { return last_.position.limited || last_.mixer.saturated; }

  const TrackingDiagnostics& last() const { return last_; }
  const ControllerConfig& config() const { return config_; }
  const PositionGains& position_gains() const { return position_gains_; }
  const VehicleParams& params() const { return params_; }

 private:
  ControllerConfig config_;
  VehicleParams params_;
  PositionGains position_gains_;
  AttitudeGains attitude_gains_;
  Mixer mixer_;
  TrackingDiagnostics last_;
};

// Position-loop gains and limits from a config and a vehicle (collective range from the rotor
// range minus the headroom).
PositionGains MakePositionGains(const ControllerConfig& config, const VehicleParams& params);

}  // namespace quadloop::controller
