#include "sim/loop/funnel_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/core/simulator.h"
#include "sim/core/wind.h"

namespace quadloop::sim {
namespace {

// Drag force / m linearised at the air-relative velocity v_rel (world, level vehicle):
// F = -(D v + c |v| v), dF/dv = -(D + c (|v| I + v v^T / |v|)).
Eigen::Matrix3d DragDamping(const DragConfig& drag, double mass_kg, const Eigen::Vector3d& v_rel) {
  Eigen::Matrix3d d =
      Eigen::Vector3d(drag.rotor_drag_xy, drag.rotor_drag_xy, drag.rotor_drag_z).asDiagonal();
  const double speed = v_rel.norm();
  if (speed > 0.0) {
    d += drag.body_drag_quadratic *
         (speed * Eigen::Matrix3d::Identity() + v_rel * v_rel.transpose() / speed);
  }
  return d / mass_kg;
}

Eigen::Vector3d DragAccelerationAt(const DragConfig& drag, double mass_kg,
                                   const Eigen::Vector3d& v_rel) {
  const Eigen::Vector3d rotor(drag.rotor_drag_xy * v_rel.x(), drag.rotor_drag_xy * v_rel.y(),
                              drag.rotor_drag_z * v_rel.z());
  return -(rotor + drag.body_drag_quadratic * v_rel.norm() * v_rel) / mass_kg;
}

// White noise -> disturbance acceleration: the three Dryden axes (normalised two-state filters
// of sim/core/wind.h in time, z' = (V/L) A_n z + sqrt(V/L) B_n xi) through the turbulence axes
// and the drag damping, and the random force (f' = -f / tau + sqrt(2 / tau) sigma xi).
controller::ShapingFilter DisturbanceFilter(const WindConfig& wind, const DrydenParameters& dryden,
                                            double airspeed, const Eigen::Matrix3d& axes_W,
                                            const Eigen::Matrix3d& drag_damping, double mass_kg) {
  const bool turbulence = !TurbulenceSigma(wind, dryden.altitude_m).isZero(0.0);
  const bool force = wind.force_sigma_N > 0.0;
  const int m = (turbulence ? 6 : 0) + (force ? 3 : 0);
  controller::ShapingFilter f;
  f.A = Eigen::MatrixXd::Zero(m, m);
  f.B = Eigen::MatrixXd::Zero(m, m == 0 ? 0 : (turbulence ? 3 : 0) + (force ? 3 : 0));
  f.C = Eigen::MatrixXd::Zero(3, m);
  int at = 0, noise = 0;
  if (turbulence) {
    using Form = DrydenShapingFilter::Form;
    for (int i = 0; i < 3; ++i) {
      const double rate = airspeed / dryden.scale_length_m[i];
      f.A.block<2, 2>(at, at) << -rate, 0.0, rate, -rate;
      f.B(at, noise) = std::sqrt(rate);
      const Eigen::Vector2d c =
          DrydenShapingFilter::OutputVector(i == 0 ? Form::kLongitudinal : Form::kTransverse);
      // Turbulence axis i (world direction axes_W.col(i)) -> drag acceleration.
      f.C.block<3, 2>(0, at) = drag_damping * axes_W.col(i) * dryden.sigma_mps[i] * c.transpose();
      at += 2;
      ++noise;
    }
  }
  if (force) {
    for (int i = 0; i < 3; ++i) {
      f.A(at, at) = -1.0 / wind.force_tau_s;
      f.B(at, noise) = std::sqrt(2.0 / wind.force_tau_s) * wind.force_sigma_N;
      f.C(i, at) = 1.0 / mass_kg;
      ++at;
      ++noise;
    }
  }
  return f;
}

}  // namespace

FunnelAnalysis AnalyseFunnel(const ScenarioConfig& config, const controller::VehicleParams& vehicle,
                             double altitude_m, const Eigen::Vector3d& start,
                             const Eigen::Vector3d& goal) {
  FunnelAnalysis a;
  const double m = vehicle.mass_kg;
  const int dims = config.loop.planning_dim;
  const planner::PlannerConfig& plan = config.planner;

  // Worst case: the disturbance and reference-step bounds, through both rotor lags.
  const controller::DragCoefficients drag{config.vehicle.rotor_drag_xy, config.vehicle.rotor_drag_z,
                                          config.vehicle.body_drag_quadratic};
  a.air_speed_bound_mps = MaxAirSpeedBound(config.wind, altitude_m) + std::sqrt(dims) * plan.v_max;
  a.w_max_mps2 = controller::DragAcceleration(drag, m, a.air_speed_bound_mps) +
                 MaxDisturbanceForceBound(config.wind) / m;
  a.a_ref_max_mps2 = std::sqrt(2.0) * plan.a_max;
  a.window_s = 1.0 / config.loop.replan_hz;
  const bool steps = plan.control != planner::ControlOrder::kJrk;
  a.ref_step_mps2 = steps ? 2.0 * std::sqrt(dims) * plan.a_max : 0.0;
  a.steps_per_window = steps ? 2 + static_cast<int>(std::floor(a.window_s / plan.dt)) : 0;
  controller::WorstCaseInputs in;
  in.w_max_mps2 = a.w_max_mps2;
  in.ref_step_mps2 = a.ref_step_mps2;
  in.steps_per_window = a.steps_per_window;
  in.window_s = a.window_s;
  in.ref_axes = dims == 2 ? Eigen::Vector3d(1, 1, 0) : Eigen::Vector3d(1, 1, 1);
  const controller::LinearLoopParams params =
      controller::LinearLoopParamsFrom(config.controller, vehicle.gravity, kRotorTauDown);
  a.bound = controller::ComputeWorstCaseFunnel(params, in, {kRotorTauUp, kRotorTauDown});

  a.authority = controller::ComputeAuthority(vehicle, config.controller, drag);
  a.margin_mps2 = controller::HorizontalMargin(a.authority, a.a_ref_max_mps2, a.w_max_mps2);
  a.bound_valid = a.margin_mps2 >= 0.0;
  if (!a.bound_valid) {
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "w_max %.2f m/s^2 + a_ref %.2f m/s^2 exceeds the %s authority "
                  "%.2f m/s^2",
                  a.w_max_mps2, a.a_ref_max_mps2, a.authority.thrust_limited ? "thrust" : "tilt",
                  a.authority.a_horizontal_max_mps2);
    a.bound_invalid_reason = buf;
  }

  // Statistical: cruise along the route in the mean wind.
  Eigen::Vector3d route = goal - start;
  if (dims == 2) route.z() = 0.0;
  if (route.norm() > 1e-9) a.v_op_W = plan.v_max * route.normalized();
  a.mean_wind_W = MeanWind_W(config.wind, altitude_m);
  const Eigen::Vector3d v_rel = a.v_op_W - a.mean_wind_W;
  a.airspeed_mps = std::max(v_rel.norm(), config.wind.airspeed_min_mps);
  controller::LinearLoopParams stat = params;
  stat.drag_damping = DragDamping(config.vehicle, m, v_rel);
  const controller::LinearLoop loop = controller::MakeLinearLoop(stat);
  const DrydenParameters dryden = DrydenLowAltitude(config.wind, altitude_m);
  const controller::ShapingFilter filter = DisturbanceFilter(
      config.wind, dryden, a.airspeed_mps, TurbulenceAxes_W(a.mean_wind_W), stat.drag_damping, m);
  const Eigen::Vector3d w_mean =
      DragAccelerationAt(config.vehicle, m, v_rel) + config.wind.force_constant_N / m;
  a.predicted = controller::PredictStatisticalFunnel(loop, filter, w_mean);
  return a;
}

}  // namespace quadloop::sim
