#pragma once
// The `wind:` section of a scenario (sim/core/wind.h has the models and their references).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "config/param.h"

namespace quadloop::sim {

/// `wind.model`: which components make the air velocity (the force disturbance applies whatever
/// the model).
enum class WindModelKind {
  kNone,         // no wind
  kConstant,     // mean
  kGusts,        // mean + gusts
  kDryden,       // mean + gusts + Dryden turbulence
  kDrydenField,  // mean + gusts + frozen Dryden turbulence field (sim/core/dryden_field.h)
};
inline const auto& EnumNames(WindModelKind) {
  static constexpr config::EnumName<WindModelKind> kNames[] = {
      {WindModelKind::kNone, "none"},
      {WindModelKind::kConstant, "constant"},
      {WindModelKind::kGusts, "gusts"},
      {WindModelKind::kDryden, "dryden"},
      {WindModelKind::kDrydenField, "dryden_field"}};
  return kNames;
}

/// `wind.preset`: the Dryden intensity, W20 = 15 | 30 | 45 kt (MIL-F-8785C).
enum class WindPreset { kLight, kModerate, kSevere };
inline const auto& EnumNames(WindPreset) {
  static constexpr config::EnumName<WindPreset> kNames[] = {{WindPreset::kLight, "light"},
                                                            {WindPreset::kModerate, "moderate"},
                                                            {WindPreset::kSevere, "severe"}};
  return kNames;
}

/// One discrete 1-cosine gust (see above).
struct GustConfig {
  double start_s = 0.0;
  double duration_s = 1.0;
  Eigen::Vector3d amplitude{Eigen::Vector3d::Zero()};

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("start_s", &start_s, {"s", ">= 0", "window start"});
    a->Visit("duration_s", &duration_s, {"s", "> 0", "window length"});
    a->Visit("amplitude", &amplitude, {"m/s", "", "peak air velocity (at mid-window), world"});
  }
  /// Throws std::invalid_argument "<prefix>start_s: <value>: allowed ...".
  void Validate(const std::string& key_prefix = "") const {
    config::CheckParams(*this, key_prefix);
  }
};

/// The `wind:` section (see above).
struct WindConfig {
  WindModelKind model = WindModelKind::kNone;
  Eigen::Vector3d mean{Eigen::Vector3d::Zero()};
  std::vector<GustConfig> gusts;
  WindPreset preset = WindPreset::kLight;
  double w20_mps = 0.0;
  Eigen::Vector3d sigma_override{Eigen::Vector3d::Zero()};
  double altitude_m = 0.0;
  double airspeed_min_mps = 2.0;
  Eigen::Vector3d force_constant_N{Eigen::Vector3d::Zero()};
  double force_sigma_N = 0.0;
  double force_tau_s = 1.0;
  double field_points_per_scale = 12.0;
  double field_margin_scales = 4.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("model", &model,
             {"", "",
              "components used: none: no wind; constant: mean; gusts: mean + gusts; dryden: "
              "mean + gusts + Dryden turbulence; dryden_field: mean + gusts + a frozen Dryden "
              "turbulence field advected by the mean (sim/core/dryden_field.h). The force "
              "disturbance applies whatever the model"});
    a->Visit("mean", &mean, {"m/s", "", "steady air velocity, world"});
    a->Visit("gusts", &gusts, {"", "", "discrete 1-cosine gusts (models gusts and dryden)"});
    a->Visit("preset", &preset,
             {"", "", "Dryden intensity: W20 = 15 | 30 | 45 kt (wind speed 20 ft above ground)"});
    a->Visit("w20_mps", &w20_mps,
             {"m/s", ">= 0 (0: use the preset)", "overrides the preset's W20 when > 0"});
    a->Visit("sigma_override", &sigma_override,
             {"m/s", "each >= 0 (all 0: use the formula)",
              "turbulence sigmas [su, sv, sw]; all zero: the low-altitude formula; otherwise "
              "used as given (a zero component switches that axis off)"});
    a->Visit("altitude_m", &altitude_m,
             {"m", ">= 0 (0: the vehicle's altitude)",
              "altitude for the scale lengths and sigmas (0: p_W.z at each sample); clamped to "
              "[3.048, 304.8] m"});
    a->Visit("airspeed_min_mps", &airspeed_min_mps,
             {"m/s", "> 0",
              "floor on the airspeed V of the spatial-to-temporal conversion of the Dryden "
              "filters"});
    a->Visit("force_constant_N", &force_constant_N,
             {"N", "", "constant direct force on the body CoM, world"});
    a->Visit("force_sigma_N", &force_sigma_N,
             {"N", ">= 0",
              "stationary std dev (per world axis) of a random force: first-order Gauss-Markov "
              "process"});
    a->Visit("force_tau_s", &force_tau_s, {"s", "> 0", "correlation time of that random force"});
    a->Visit("field_points_per_scale", &field_points_per_scale,
             {"", "[4, 64]",
              "dryden_field: grid points per scale length (spacing L_i / this, per component)"});
    a->Visit("field_margin_scales", &field_margin_scales,
             {"", "[1, 20]",
              "dryden_field: period of the field per axis = the world box's extent + this many "
              "scale lengths (two points of the box are never closer than that in the wrap)"});
  }
  /// Throws std::invalid_argument "<key>: <value>: <allowed>"; gusts as "gusts[i].duration_s".
  void Validate() const { config::CheckParams(*this); }
};

}  // namespace quadloop::sim
