// Aerodynamic drag on the vehicle: linear rotor drag plus quadratic body (parasitic) drag.
//
// DragConfig is the `vehicle:` section of a scenario YAML (keys declared in Serialize).
//
// Model (world frame, force on the CoM):
//   F_W = -R_WB D R_WB^T v_rel_W - c |v_rel_W| v_rel_W,   D = diag(d_xy, d_xy, d_z),
//   v_rel_W = v_vehicle_W - v_air_W (velocity of the vehicle relative to the air).
// Rotor drag (blade flapping and induced drag) is proportional to the rotor thrust times the
// in-plane air speed; near hover the thrust is ~m g, so it is linear in the air speed. Identified
// mass-normalised coefficients for small quadrotors are of order 0.3-0.5 1/s in the rotor plane
// and much smaller along the rotor axis (e.g. Faessler, Franchi, Scaramuzza, "Differential
// flatness of quadrotor dynamics subject to rotor drag", RA-L 2018). For the 1.27 kg Pelican:
// d_xy = 0.31 1/s * 1.27 kg = 0.4 N/(m/s), d_z = 0.1 N/(m/s). Body drag: rho = 1.225 kg/m^3,
// Cd ~ 1.0 (bluff body), frontal area ~0.04 m^2 (frame, battery, lidar): c = 0.025 N/(m/s)^2.
// At 5 m/s relative air speed the level vehicle sees 2.0 N rotor drag + 0.63 N body drag.
#pragma once

#include <Eigen/Core>

#include "config/param.h"
#include "sim/scenario/drag_config.h"

namespace quadloop::sim {

/// Drag force on the CoM in world, N. R_WB: body-to-world rotation; v_air_rel_W: vehicle
/// velocity minus air velocity, world, m/s.
Eigen::Vector3d DragForce_W(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_air_rel_W,
                            const DragConfig& config);

}  // namespace quadloop::sim
