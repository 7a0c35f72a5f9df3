#include "sim/loop/authority_report.h"

#include <cmath>
#include <sstream>

#include "sim/core/wind.h"

namespace quadloop::sim {

AuthorityReport MakeAuthorityReport(const ScenarioConfig& config,
                                    const controller::VehicleParams& vehicle,
                                    const Eigen::Vector3d& start_W) {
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
  r.vehicle_speed_max_mps = std::sqrt(2.0) * config.planner.v_max;
  r.air_speed_bound_mps = r.wind_air_speed_bound_mps + r.vehicle_speed_max_mps;
  r.force_bound_N = MaxDisturbanceForceBound(wind);
  const controller::DragCoefficients drag{config.vehicle.rotor_drag_xy, config.vehicle.rotor_drag_z,
                                          config.vehicle.body_drag_quadratic};
  r.w_max_mps2 = controller::DragAcceleration(drag, vehicle.mass_kg, r.air_speed_bound_mps) +
                 r.force_bound_N / vehicle.mass_kg;
  r.a_ref_max_mps2 = std::sqrt(2.0) * config.planner.a_max;
  r.authority = controller::ComputeAuthority(vehicle, config.controller, drag);
  r.horizontal_margin_mps2 =
      controller::HorizontalMargin(r.authority, r.a_ref_max_mps2, r.w_max_mps2);
  auto fmt = [](double v) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
  };
  if (r.horizontal_margin_mps2 < 0.0) {
    r.warnings.push_back("disturbance " + fmt(r.w_max_mps2) + " m/s^2 + reference " +
                         fmt(r.a_ref_max_mps2) + " m/s^2 exceeds the horizontal authority " +
                         fmt(r.authority.a_horizontal_max_mps2) + " m/s^2 (" +
                         (r.authority.thrust_limited ? "thrust" : "tilt") + " limit)");
  }
  if (r.air_speed_bound_mps > r.authority.air_speed_max_mps) {
    r.warnings.push_back("air-relative speed bound " + fmt(r.air_speed_bound_mps) +
                         " m/s exceeds the " + fmt(r.authority.air_speed_max_mps) +
                         " m/s the vehicle can hold");
  }
  r.inside_authority = r.warnings.empty();
  return r;
}

}  // namespace quadloop::sim
