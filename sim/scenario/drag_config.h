#pragma once
// The `vehicle:` (drag) section of a scenario (sim/drag.h has the model).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "config/param.h"

namespace quadloop::sim {

/// The `vehicle:` section: drag coefficients.
struct DragConfig {
  double rotor_drag_xy = 0.4;
  double rotor_drag_z = 0.1;
  double body_drag_quadratic = 0.025;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("rotor_drag_xy", &rotor_drag_xy,
             {"N/(m/s)", ">= 0", "linear rotor drag along body x and y"});
    a->Visit("rotor_drag_z", &rotor_drag_z, {"N/(m/s)", ">= 0", "linear drag along body z"});
    a->Visit("body_drag_quadratic", &body_drag_quadratic,
             {"N/(m/s)^2", ">= 0", "quadratic body drag c = 0.5 rho Cd A of the airframe"});
  }
  /// Throws std::invalid_argument "<key>: <value>: allowed >= 0".
  void Validate() const { config::CheckParams(*this); }
};

}  // namespace quadloop::sim
