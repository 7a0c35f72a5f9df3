#pragma once
// The Pelican's numbers as the controller tests use them (models/pelican.xml: '+' layout, arm
// 0.21 m, rotors 0..7 N, yaw moment 0.016 m per N of thrust).
#include <Eigen/Core>

#include "controller/types.h"

namespace quadloop::controller::test {

inline VehicleParams PelicanParams() {
  VehicleParams p;
  p.mass_kg = 1.27;
  p.inertia_B = Eigen::Vector3d(0.0115, 0.0115, 0.0201).asDiagonal();
  p.thrust_min_N = 0.0;
  p.thrust_max_N = 7.0;
  p.rotor_p_B = {Eigen::Vector3d(0.21, 0, -0.017), Eigen::Vector3d(0, 0.21, -0.017),
                 Eigen::Vector3d(-0.21, 0, -0.017), Eigen::Vector3d(0, -0.21, -0.017)};
  p.yaw_moment_per_thrust = {-0.016, 0.016, -0.016, 0.016};
  return p;
}

}  // namespace quadloop::controller::test
