#include "sim/core/drag.h"

namespace quadloop::sim {
Eigen::Vector3d DragForce_W(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_air_rel_W,
                            const DragConfig& config) {
  const Eigen::Vector3d v_rel_B = R_WB.transpose() * v_air_rel_W;
  const Eigen::Vector3d rotor_B(-config.rotor_drag_xy * v_rel_B.x(),
                                -config.rotor_drag_xy * v_rel_B.y(),
                                -config.rotor_drag_z * v_rel_B.z());
  return R_WB * rotor_B - config.body_drag_quadratic * v_air_rel_W.norm() * v_air_rel_W;
}

}  // namespace quadloop::sim
