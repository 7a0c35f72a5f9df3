#include "controller/authority.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadloop::controller {

Authority ComputeAuthority(const VehicleParams& vehicle, const ControllerConfig& config,
                           const DragCoefficients& drag) {
  if (!(vehicle.mass_kg > 0.0) || !(vehicle.gravity > 0.0)) {
    throw std::invalid_argument("authority: mass " + std::to_string(vehicle.mass_kg) +
                                " kg, gravity " + std::to_string(vehicle.gravity) +
                                ": allowed > 0");
  }
  Authority a;
  const double range = vehicle.thrust_max_N - vehicle.thrust_min_N;
  a.weight_N = vehicle.mass_kg * vehicle.gravity;
  a.collective_max_N = 4.0 * (vehicle.thrust_max_N - config.thrust_headroom * range);
  a.thrust_margin = a.collective_max_N / a.weight_N;
  if (!(a.thrust_margin > 1.0)) {
    throw std::invalid_argument("authority: largest collective thrust " +
                                std::to_string(a.collective_max_N) + " N: allowed > weight " +
                                std::to_string(a.weight_N) + " N");
  }
  constexpr double kPi = 3.14159265358979323846;
  a.tilt_max_rad = config.max_tilt_deg * kPi / 180.0;
  const double tilt_thrust = std::acos(1.0 / a.thrust_margin);
  a.thrust_limited = tilt_thrust < a.tilt_max_rad;
  a.tilt_hold_rad = std::min(a.tilt_max_rad, tilt_thrust);
  a.a_horizontal_max_mps2 = vehicle.gravity * std::tan(a.tilt_hold_rad);
  a.a_up_max_mps2 = a.collective_max_N / vehicle.mass_kg - vehicle.gravity;
  // k V + c V^2 = m a: the positive root (linear when c == 0).
  const double f = vehicle.mass_kg * a.a_horizontal_max_mps2;
  if (drag.c_quad > 0.0) {
    a.air_speed_max_mps =
        (-drag.k_lin_xy + std::sqrt(drag.k_lin_xy * drag.k_lin_xy + 4.0 * drag.c_quad * f)) /
        (2.0 * drag.c_quad);
  } else if (drag.k_lin_xy > 0.0) {
    a.air_speed_max_mps = f / drag.k_lin_xy;
  } else {
    a.air_speed_max_mps = std::numeric_limits<double>::infinity();
  }
  return a;
}

double DragAcceleration(const DragCoefficients& drag, double mass_kg, double v_mps) {
  return (drag.k_lin_xy * v_mps + drag.c_quad * v_mps * v_mps) / mass_kg;
}

double HorizontalMargin(const Authority& authority, double a_ref_max_mps2, double w_max_mps2) {
  return authority.a_horizontal_max_mps2 - a_ref_max_mps2 - w_max_mps2;
}

}  // namespace quadloop::controller
