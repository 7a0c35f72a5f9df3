#pragma once
// The funnels of one scenario: the worst-case bound on the tracking error and its validity, and
// the predicted statistical funnel (controller/funnel.h on the linearised cascade of
// controller/linear_model.h), with the scenario's wind, drag and planner limits filled in.
//
// Worst case: |w| <= w_max = drag acceleration at the air-relative speed bound V_b =
// MaxAirSpeedBound (|mean| + gusts + 3 |sigma| of the turbulence: a 3-sigma bound, so the bound
// holds with that probability per sample, not with certainty) + the planner's largest speed
// sqrt(d) v_max (per-axis limit, d = planning_dim), divided by the mass (k_xy V + c V^2: the
// largest drag in any direction, k_z <= k_xy), plus the direct force bound MaxDisturbanceForceBound
// / m. Reference steps: the per-axis acceleration limit a_max lets a step be 2 a_max per axis,
// |da| <= 2 sqrt(d) a_max; under acc control the steps come at re-plan switches and primitive
// boundaries, at most 2 + floor(P / dt) in any re-plan period P (one switch; the new plan's
// first boundary is dt after it, the old plan's boundaries are dt apart); brakes and planned
// stops are assumed to keep that spacing. Jerk control has a continuous a_ref: no steps. The
// bound is valid where the command stays inside the authority: HorizontalMargin(authority,
// sqrt(2) a_max, w_max) >= 0 (controller/authority.h).
//
// Statistical: the operating point is the cruise, the vehicle at v_max along the start -> goal
// direction in the mean wind MeanWind_W at the flight altitude; drag linearised there (its
// damping in the loop, its mean as the bias), Dryden filters (sim/core/wind.h) at the airspeed
// V = max(|v_op - mean|, airspeed_min_mps) and the altitude's sigmas and scale lengths, the
// random force as a first-order Gauss-Markov filter. The radius combines bias and covariance
// as the p99.7 ball of N(bias, Cov) (controller/funnel.h).
#include <Eigen/Core>
#include <string>

#include "controller/authority.h"
#include "controller/funnel.h"
#include "controller/types.h"
#include "sim/scenario/scenario.h"

namespace quadloop::sim {

struct FunnelAnalysis {
  // Worst case.
  double air_speed_bound_mps = 0.0;  // V_b, m/s
  double w_max_mps2 = 0.0;           // bound on |w|, m/s^2
  double a_ref_max_mps2 = 0.0;       // largest horizontal reference acceleration, m/s^2
  double ref_step_mps2 = 0.0;        // largest reference acceleration step, m/s^2
  int steps_per_window = 0;          // in any window of window_s
  double window_s = 0.0;             // the re-plan period, s
  controller::Authority authority;
  double margin_mps2 = 0.0;          // HorizontalMargin
  bool bound_valid = false;          // margin_mps2 >= 0
  std::string bound_invalid_reason;  // empty when valid
  controller::WorstCaseFunnel bound;
  // Statistical.
  Eigen::Vector3d v_op_W{Eigen::Vector3d::Zero()};       // operating flight velocity, m/s
  Eigen::Vector3d mean_wind_W{Eigen::Vector3d::Zero()};  // m/s
  double airspeed_mps = 0.0;                             // V of the Dryden filters
  controller::StatisticalFunnel predicted;
};

/// The analysis of `config` (validated) flown by `vehicle` at altitude_m along start -> goal.
FunnelAnalysis AnalyseFunnel(const ScenarioConfig& config, const controller::VehicleParams& vehicle,
                             double altitude_m, const Eigen::Vector3d& start,
                             const Eigen::Vector3d& goal);

}  // namespace quadloop::sim
