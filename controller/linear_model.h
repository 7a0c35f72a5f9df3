// The tracking cascade (controller/tracking_controller.h) linearised at hover, as a state-space
// model for the funnel analyses (controller/funnel.h). Eigen only.
//
// Per horizontal world axis (x shown; y is the same with the roll angle, sign folded in), with
// the tilt expressed as the acceleration it delivers, phi = g theta (small angles, thrust m g):
//   position loop   u = a_ref + kp e + kd e'                       (commanded acceleration)
//   desired tilt    g theta_d = u, desired rate g w_d = j_ref      (flatness feed-forward)
//   attitude loop   g alpha_cmd = -k_R (phi - u) - k_w (phi' - j_ref)      (Lee, inertia-scaled)
//   rotor lag       tau beta' = g alpha_cmd - beta                 (moment = lagged rotor thrusts)
//   vehicle         phi'' = beta,   p'' = phi + w - D_m (v - v_op)
// and with e = p_ref - p, v = v_ref - e':
//   e'' = a_ref - phi - w - D_m e'.
// States [e, e', phi, phi', beta] per horizontal axis. Vertical axis: the collective follows
// u_z = a_ref + kp e + kd e' through the rotor lag, tau a_z' = u_z - a_z, e'' = a_ref - a_z - w
// - D_m e': states [e, e', a_z]. State vector [x (5), y (5), z (3)], 13 states.
//
// Inputs: w, the disturbance acceleration on the vehicle (world, m/s^2: drag, gusts, forces);
// a_ref and j_ref, the reference's acceleration and jerk. Output: e = p_ref - p (world, m).
// D_m (1/s, world 3 x 3) is the drag's damping linearised at the operating point divided by the
// mass (zero: drag treated as part of w). The attitude loop's axes are taken as world x and y
// (exact for yaw 0; for any yaw when k_R and k_w are equal in roll and pitch, as by default).
// Left out: the gyroscopic and rate-cross terms of the attitude law and the collective's change
// with tilt (second order at hover), the mixer's saturation, and the controller's 500 Hz
// zero-order hold (test/controller/linear_model_test.cc measures it against the nonlinear
// controller sampled at 500 Hz).
//
// The rotor lag of the simulator (sim/core/simulator.h) is 0.0125 s spinning up and 0.025 s
// spinning down; the model takes one tau (the funnel analyses evaluate both).
#pragma once

#include <Eigen/Core>

#include "controller/controller_config.h"

namespace quadloop::controller {

constexpr int kLinearLoopStates = 13;

// What the linearisation needs from the controller and the vehicle.
struct LinearLoopParams {
  Eigen::Vector3d kp{Eigen::Vector3d::Zero()};   // 1/s^2, position gain per world axis
  Eigen::Vector3d kd{Eigen::Vector3d::Zero()};   // 1/s
  Eigen::Vector2d k_R{Eigen::Vector2d::Zero()};  // 1/s^2, attitude gain for world x, y tilts
  Eigen::Vector2d k_w{Eigen::Vector2d::Zero()};  // 1/s
  double gravity = 9.81;                         // m/s^2
  double rotor_tau_s = 0.025;                    // rotor lag, s (> 0)
  bool feed_forward_rates = true;                // the jerk -> body-rate feed-forward
  Eigen::Matrix3d drag_damping{Eigen::Matrix3d::Zero()};  // D_m, world, 1/s
};

// Parameters of `config`'s controller (pitch gains for world x, roll gains for world y).
LinearLoopParams LinearLoopParamsFrom(const ControllerConfig& config, double gravity,
                                      double rotor_tau_s);

// x' = A x + B_w w + B_a a_ref + B_j j_ref,  e = C x,  e' = C_v x.
struct LinearLoop {
  Eigen::MatrixXd A;    // 13 x 13
  Eigen::MatrixXd B_w;  // 13 x 3, disturbance acceleration, world
  Eigen::MatrixXd B_a;  // 13 x 3, reference acceleration, world
  Eigen::MatrixXd B_j;  // 13 x 3, reference jerk, world (zero column for z)
  Eigen::MatrixXd C;    // 3 x 13, position error p_ref - p, world
  Eigen::MatrixXd C_v;  // 3 x 13, velocity error v_ref - v, world
};

// Throws std::invalid_argument for non-positive gains, gravity or rotor lag.
LinearLoop MakeLinearLoop(const LinearLoopParams& params);

// Exact zero-order-hold discretisation of x' = A x + B u over dt: x+ = Phi x + Gamma u,
// Phi = exp(A dt), Gamma = int_0^dt exp(A s) ds B (one matrix exponential of [[A, B], [0, 0]]).
struct Discretised {
  Eigen::MatrixXd Phi;
  Eigen::MatrixXd Gamma;
};
Discretised Discretise(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt);

// True iff every eigenvalue of A has a negative real part.
bool IsHurwitz(const Eigen::MatrixXd& A);

// The solution P of the continuous Lyapunov equation A P + P A^T + Q = 0 (A Hurwitz, Q
// symmetric), from its vectorised form (I kron A + A kron I) vec(P) = -vec(Q), symmetrised.
// Throws std::invalid_argument if A is not Hurwitz or the shapes do not match.
Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace quadloop::controller
