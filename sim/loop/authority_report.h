#pragma once
// What a scenario's disturbance asks of the vehicle, against what the vehicle can do
// (controller/authority.h), as `quadloop check` prints it. The disturbance numbers are those of
// the funnel analysis (sim/loop/funnel_analysis.h: w_max, the reference's largest acceleration,
// the margin): one computation for the check, the flight summary and Monte Carlo. Inside
// authority means the horizontal margin is >= 0 (at 3 sigma of the turbulence) and the
// air-relative speed bound does not exceed the speed the vehicle can hold.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "controller/types.h"
#include "sim/loop/funnel_analysis.h"
#include "sim/scenario/scenario.h"

namespace quadloop::sim {

struct AuthorityReport {
  double altitude_m = 0.0;                                  // flight altitude used, m
  double w20_mps = 0.0;                                     // W20 in effect (0: no turbulence)
  Eigen::Vector3d mean_W{Eigen::Vector3d::Zero()};          // mean wind at the altitude, m/s
  Eigen::Vector3d sigma_mps{Eigen::Vector3d::Zero()};       // turbulence sigmas [u, v, w], m/s
  Eigen::Vector3d scale_length_m{Eigen::Vector3d::Zero()};  // Dryden [Lu, Lv, Lw], m (0: none)
  double wind_air_speed_bound_mps = 0.0;                    // |mean| + gusts + 3 |sigma|, m/s
  double force_bound_N = 0.0;                               // direct force disturbance bound, N
  FunnelAnalysis funnel;  // w_max, a_ref_max, authority, margin, bound
  bool inside_authority = false;
  std::vector<std::string> warnings;  // one line per exceeded limit
};

/// The report for `config` flown by `vehicle` (the simulator's numbers) from start_W to goal_W
/// (the start's altitude is the flight's in 3-D planning). Throws std::invalid_argument (from
/// ComputeAuthority) for a vehicle that cannot hover.
AuthorityReport MakeAuthorityReport(const ScenarioConfig& config,
                                    const controller::VehicleParams& vehicle,
                                    const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W);

}  // namespace quadloop::sim
