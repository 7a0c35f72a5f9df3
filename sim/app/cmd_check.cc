// quadloop check: load a scenario (config + --set + world) strictly, compose it, print it.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/app/commands.h"
#include "sim/app/common_options.h"
#include "sim/core/simulator.h"
#include "sim/loop/authority_report.h"
#include "sim/scenario/config.h"

namespace quadloop::app {

void RegisterCheckCommand(CLI::App& app) {
  auto opts = std::make_shared<ScenarioOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Load a scenario strictly (config, --set, world), compose it and print it as JSON");
  AddScenarioOptions(cmd, opts.get());
  cmd->callback([opts] {
    const sim::ScenarioConfig config = LoadScenarioFromOptions(*opts);
    sim::Simulator simulator(config);
    nlohmann::ordered_json out;
    out["config"] = sim::ScenarioToJson(config);
    const auto& v = simulator.vehicle();
    out["vehicle"] = {
        {"mass_kg", v.mass_kg},
        {"inertia_diag_kg_m2", {v.inertia_B(0, 0), v.inertia_B(1, 1), v.inertia_B(2, 2)}},
        {"thrust_range_N", {v.thrust_min_N, v.thrust_max_N}}};
    const auto& s = simulator.mission_start();
    const auto& g = simulator.mission_goal();
    out["mission"] = {{"start", {s.x(), s.y(), s.z()}}, {"goal", {g.x(), g.y(), g.z()}}};
    const sim::AuthorityReport r = sim::MakeAuthorityReport(config, v, s, g);
    const sim::FunnelAnalysis& f = r.funnel;
    auto vec = [](const Eigen::Vector3d& x) { return std::vector<double>{x.x(), x.y(), x.z()}; };
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    out["wind"] = {{"altitude_m", r.altitude_m},
                   {"w20_mps", r.w20_mps},
                   {"mean_W_mps", vec(r.mean_W)},
                   {"mean_speed_mps", r.mean_W.norm()},
                   {"sigma_uvw_mps", vec(r.sigma_mps)},
                   {"scale_length_uvw_m", vec(r.scale_length_m)},
                   {"wind_air_speed_bound_mps", r.wind_air_speed_bound_mps},
                   {"air_speed_bound_mps", f.air_speed_bound_mps},
                   {"force_bound_N", r.force_bound_N},
                   {"disturbance_accel_max_mps2", f.w_max_mps2}};
    const auto& a = f.authority;
    out["authority"] = {{"a_horizontal_max_mps2", a.a_horizontal_max_mps2},
                        {"tilt_max_deg", a.tilt_max_rad * kDeg},
                        {"tilt_hold_deg", a.tilt_hold_rad * kDeg},
                        {"thrust_limited", a.thrust_limited},
                        {"thrust_margin", a.thrust_margin},
                        {"a_up_max_mps2", a.a_up_max_mps2},
                        {"air_speed_max_mps", a.air_speed_max_mps},
                        {"reference_accel_max_mps2", f.a_ref_max_mps2},
                        {"horizontal_margin_mps2", f.margin_mps2},
                        {"inside_authority", r.inside_authority},
                        {"warnings", r.warnings}};
    out["funnel"] = {{"bound_valid", f.bound_valid},
                     {"bound_m", f.bound.radius_m},
                     {"bound_wind_term_m", f.bound.wind_term_m},
                     {"bound_ref_step_term_m", f.bound.ref_step_term_m},
                     {"predicted_sigma_m", vec(f.predicted.sigma_m)},
                     {"predicted_bias_m", vec(f.predicted.bias_m)},
                     {"predicted_3sigma_m", f.predicted.radius_3sigma_m}};
    std::cout << out.dump(2) << std::endl;
    for (const std::string& w : r.warnings) {
      std::cerr << "quadloop check: warning: " << config.source << ": " << w << std::endl;
    }
  });
}

}  // namespace quadloop::app
