#pragma once
// What a scenario's disturbance asks of the vehicle, against what the vehicle can do
// (controller/authority.h): printed by `quadloop check`, and the condition under which the linear
// funnel analyses apply.
//
// Worst-case disturbance acceleration w_max (horizontal): drag (sim/core/drag.h coefficients) at
// the air-relative speed bound V = MaxAirSpeedBound(wind, h) + the planner's largest horizontal
// speed (sqrt(2) v_max: v_max is per axis), plus the direct force bound, over the mass. The wind
// part is a 3-sigma bound on the turbulence (sim/core/wind.h), so "inside authority" means inside
// at 3 sigma, not with certainty. The command stays unsaturated while
//   a_ref_max + w_max <= a_horizontal_max,  a_ref_max = sqrt(2) a_max (per-axis a_max),
// (controller::HorizontalMargin), and the air-relative speed bound must not exceed the speed the
// vehicle can hold.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "controller/authority.h"
#include "controller/types.h"
#include "sim/scenario/scenario.h"

namespace quadloop::sim {

struct AuthorityReport {
  double altitude_m = 0.0;                                  // flight altitude used, m
  double w20_mps = 0.0;                                     // W20 in effect (0: no turbulence)
  Eigen::Vector3d mean_W{Eigen::Vector3d::Zero()};          // mean wind at the altitude, m/s
  Eigen::Vector3d sigma_mps{Eigen::Vector3d::Zero()};       // turbulence sigmas [u, v, w], m/s
  Eigen::Vector3d scale_length_m{Eigen::Vector3d::Zero()};  // Dryden [Lu, Lv, Lw], m (0: none)
  double wind_air_speed_bound_mps = 0.0;                    // |mean| + gusts + 3 |sigma|, m/s
  double vehicle_speed_max_mps = 0.0;   // the planner's largest horizontal speed, m/s
  double air_speed_bound_mps = 0.0;     // the two added, m/s
  double force_bound_N = 0.0;           // direct force disturbance bound, N
  double w_max_mps2 = 0.0;              // worst-case disturbance acceleration, m/s^2
  double a_ref_max_mps2 = 0.0;          // the planner's largest horizontal acceleration
  controller::Authority authority;      // the vehicle's
  double horizontal_margin_mps2 = 0.0;  // a_horizontal_max - a_ref_max - w_max
  bool inside_authority = false;        // margin >= 0 and air speed bound <= the held speed
  std::vector<std::string> warnings;    // one line per exceeded limit
};

/// The report for `config` flown by `vehicle` (the simulator's numbers) from `start_W` (its
/// altitude is the flight's in 3-D planning). Throws
/// std::invalid_argument (from ComputeAuthority) for a vehicle that cannot hover.
AuthorityReport MakeAuthorityReport(const ScenarioConfig& config,
                                    const controller::VehicleParams& vehicle,
                                    const Eigen::Vector3d& start_W);

}  // namespace quadloop::sim
