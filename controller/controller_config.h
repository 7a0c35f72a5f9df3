// ControllerConfig: the `controller:` section of a scenario YAML. Each key's unit, range and help
// are declared once, in Serialize (config/param.h); Validate() enforces those ranges and throws
// std::invalid_argument("<key>: <value>: allowed <range>"). config/default.yaml is generated from
// the declarations (`quadloop config --defaults`).
//
// Gains: position loop about 5 rad/s (critically damped in x, y: kd^2 = 4 kp) so a 1 m step does
// not overshoot; attitude loop about 17 rad/s in roll/pitch, below the rotor lag corner
// (1 / 25 ms = 40 rad/s) so the lag costs little phase margin.
#pragma once

#include <Eigen/Core>

#include "config/param.h"

namespace quadloop::controller {

// Optional noise on the state estimate the controller is fed (all zero: exact state).
struct EstimateNoiseConfig {
  double position_sigma_m = 0.0;
  double velocity_sigma_mps = 0.0;
  double attitude_sigma_rad = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("position_sigma_m", &position_sigma_m, {"m", ">= 0", "per axis, world"});
    a->Visit("velocity_sigma_mps", &velocity_sigma_mps, {"m/s", ">= 0", "per axis, world"});
    a->Visit("attitude_sigma_rad", &attitude_sigma_rad,
             {"rad", ">= 0", "per axis, small rotation in the body frame"});
  }
  // Throws std::invalid_argument with the key "estimate_noise.<key>".
  void Validate() const { config::CheckParams(*this, "estimate_noise."); }
};

struct ControllerConfig {
  double rate_hz = 500.0;
  Eigen::Vector3d kp{25.0, 25.0, 30.0};
  Eigen::Vector3d kd{10.0, 10.0, 11.0};
  Eigen::Vector3d k_R{300.0, 300.0, 120.0};
  Eigen::Vector3d k_w{36.0, 36.0, 24.0};
  double max_tilt_deg = 35.0;
  double thrust_headroom = 0.1;
  bool feed_forward_rates = true;
  EstimateNoiseConfig estimate_noise;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("rate_hz", &rate_hz,
             {"Hz", "> 0", "controller update rate (the sim calls Update() every 1/rate_hz s)"});
    a->Visit("kp", &kp, {"1/s^2", "each > 0", "position gain per world axis"});
    a->Visit("kd", &kd, {"1/s", "each > 0", "velocity gain per world axis"});
    a->Visit("k_R", &k_R,
             {"1/s^2", "each > 0",
              "attitude gain per body axis, scaled by the inertia: M = J (-k_R e_R - k_w e_w) + "
              "..."});
    a->Visit("k_w", &k_w, {"1/s", "each > 0", "body-rate gain per body axis (same scaling)"});
    a->Visit("max_tilt_deg", &max_tilt_deg,
             {"deg", "(0, 80]", "max angle between the desired thrust and world up"});
    a->Visit("thrust_headroom", &thrust_headroom,
             {"", "[0, 0.45]",
              "fraction of the per-rotor thrust range kept free for roll/pitch at both ends: "
              "collective in [4 (t_min + h dt), 4 (t_max - h dt)], dt = t_max - t_min"});
    a->Visit("feed_forward_rates", &feed_forward_rates,
             {"", "",
              "use body rates from the reference jerk and yaw rate (differential flatness) in "
              "the attitude loop"});
    a->Visit(
        "estimate_noise", &estimate_noise,
        {"", "", "Gaussian noise on the state the controller sees (controller/state_noise.h)"});
  }
  // Throws std::invalid_argument "<key>: <value>: allowed <range>".
  void Validate() const { config::CheckParams(*this); }
};

}  // namespace quadloop::controller
