#include "sim/loop/authority_report.h"

#include <sstream>

#include "sim/core/wind.h"

namespace quadloop::sim {

AuthorityReport MakeAuthorityReport(const ScenarioConfig& config,
                                    const controller::VehicleParams& vehicle,
                                    const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W) {
  AuthorityReport r;
  const WindConfig& wind = config.wind;
  r.altitude_m = config.loop.planning_dim == 2 ? config.loop.altitude_m : start_W.z();
  r.mean_W = MeanWind_W(wind, r.altitude_m);
  r.sigma_mps = TurbulenceSigma(wind, r.altitude_m);
  if (!r.sigma_mps.isZero(0.0)) {
    r.w20_mps = W20Mps(wind);
    r.scale_length_m = DrydenLowAltitude(wind, r.altitude_m).scale_length_m;
  }
  r.wind_air_speed_bound_mps = MaxAirSpeedBound(wind, r.altitude_m);
  r.force_bound_N = MaxDisturbanceForceBound(wind);
  r.funnel = AnalyseFunnel(config, vehicle, r.altitude_m, start_W, goal_W);
  auto fmt = [](double v) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
  };
  if (!r.funnel.bound_valid) r.warnings.push_back(r.funnel.bound_invalid_reason);
  if (r.funnel.air_speed_bound_mps > r.funnel.authority.air_speed_max_mps) {
    r.warnings.push_back("air-relative speed bound " + fmt(r.funnel.air_speed_bound_mps) +
                         " m/s exceeds the " + fmt(r.funnel.authority.air_speed_max_mps) +
                         " m/s the vehicle can hold");
  }
  r.inside_authority = r.warnings.empty();
  return r;
}

}  // namespace quadloop::sim
