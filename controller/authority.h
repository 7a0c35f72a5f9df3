// Control authority: what the vehicle can hold against a disturbance before the tracking
// controller saturates, and the disturbance acceleration a wind implies.
//
// The controller's collective thrust lies in [collective_min, collective_max] (the per-rotor
// range minus thrust_headroom at both ends, controller/tracking_controller.cc) and the desired
// thrust direction within max_tilt of world up. Holding altitude (vertical thrust m g), the
// largest horizontal acceleration is g tan(theta) with theta = min(max_tilt, acos(m g /
// collective_max)): the tilt limit binds unless the thrust runs out first. Drag (sim/core/drag.h)
// on an air-relative speed V is k_lin V + c_quad V^2 along the horizontal (rotor drag in the
// rotor plane, taken as horizontal: small tilt), so the largest air-relative speed the vehicle
// can hold is the root of k_lin V + c_quad V^2 = m a_horizontal_max.
//
// The linear analyses of controller/funnel.h hold only while the command stays inside this
// authority: the commanded horizontal acceleration a_ref + kp e + kd e' must not reach
// a_horizontal_max. In steady state the PD term cancels the disturbance, so the condition used
// is |a_ref|max + w_max <= a_horizontal_max (HorizontalMargin).
#pragma once

#include "controller/controller_config.h"
#include "controller/types.h"

namespace quadloop::controller {

// Drag coefficients of the vehicle (the simulator's DragConfig, in controller terms).
struct DragCoefficients {
  double k_lin_xy = 0.0;  // linear rotor drag in the rotor plane, N/(m/s)
  double k_lin_z = 0.0;   // linear rotor drag along body z, N/(m/s)
  double c_quad = 0.0;    // quadratic body drag, N/(m/s)^2
};

struct Authority {
  double weight_N = 0.0;               // m g
  double collective_max_N = 0.0;       // the controller's largest collective thrust
  double thrust_margin = 0.0;          // collective_max / weight (1: can just hover)
  double tilt_max_rad = 0.0;           // controller's tilt limit
  double tilt_hold_rad = 0.0;          // largest tilt that still holds altitude
  bool thrust_limited = false;         // tilt_hold < tilt_max (the thrust runs out first)
  double a_horizontal_max_mps2 = 0.0;  // g tan(tilt_hold)
  double a_up_max_mps2 = 0.0;          // collective_max / m - g (upright)
  double air_speed_max_mps = 0.0;      // steady air-relative speed held at a_horizontal_max
};

// Authority of a vehicle flown by `config`'s controller. Throws std::invalid_argument for a
// non-positive mass or gravity, or thrust limits that cannot hover.
Authority ComputeAuthority(const VehicleParams& vehicle, const ControllerConfig& config,
                           const DragCoefficients& drag);

// Horizontal drag acceleration (m/s^2) at air-relative speed v_mps >= 0.
double DragAcceleration(const DragCoefficients& drag, double mass_kg, double v_mps);

// a_horizontal_max - a_ref_max - w_max (m/s^2): >= 0 when the command stays unsaturated.
double HorizontalMargin(const Authority& authority, double a_ref_max_mps2, double w_max_mps2);

}  // namespace quadloop::controller
