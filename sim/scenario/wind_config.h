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

/// `wind.preset`: a wind by its W20 (mean wind speed 20 ft above ground), from which the
/// low-altitude model derives the mean at the flight altitude (log profile) and the turbulence.
/// The breezes are the Beaufort scale's bands (defined at 10 m; W20 at 6.1 m is inside each
/// band's range up to the log profile's few per cent) at the speeds a Pelican can hold; the
/// mil_ presets are MIL-F-8785C's light / moderate / severe turbulence, W20 = 15 / 30 / 45 kt,
/// far beyond a small quadrotor's authority at low altitude (`quadloop check` prints it).
enum class WindPreset {
  kLightAir,        // W20 1.5 m/s (Beaufort 1: 0.5 to 1.5 m/s)
  kLightBreeze,     // W20 3.0 m/s (Beaufort 2: 1.6 to 3.3 m/s)
  kGentleBreeze,    // W20 5.0 m/s (Beaufort 3: 3.4 to 5.4 m/s)
  kModerateBreeze,  // W20 7.0 m/s (Beaufort 4: 5.5 to 7.9 m/s)
  kFreshBreeze,     // W20 9.5 m/s (Beaufort 5: 8.0 to 10.7 m/s)
  kMilLight,        // W20 15 kt = 7.72 m/s (MIL-F-8785C light)
  kMilModerate,     // W20 30 kt = 15.43 m/s (MIL-F-8785C moderate)
  kMilSevere,       // W20 45 kt = 23.15 m/s (MIL-F-8785C severe)
};
inline const auto& EnumNames(WindPreset) {
  static constexpr config::EnumName<WindPreset> kNames[] = {
      {WindPreset::kLightAir, "light_air"},
      {WindPreset::kLightBreeze, "light_breeze"},
      {WindPreset::kGentleBreeze, "gentle_breeze"},
      {WindPreset::kModerateBreeze, "moderate_breeze"},
      {WindPreset::kFreshBreeze, "fresh_breeze"},
      {WindPreset::kMilLight, "mil_light_15kt"},
      {WindPreset::kMilModerate, "mil_moderate_30kt"},
      {WindPreset::kMilSevere, "mil_severe_45kt"}};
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
  bool mean_profile = true;
  double direction_deg = 0.0;
  double roughness_length_m = 0.04572;  // 0.15 ft
  std::vector<GustConfig> gusts;
  WindPreset preset = WindPreset::kLightBreeze;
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
    a->Visit("mean", &mean,
             {"m/s", "",
              "steady air velocity, world. Turbulence models (dryden, dryden_field) with "
              "mean_profile and this all zero: the W20 log profile instead"});
    a->Visit("mean_profile", &mean_profile,
             {"", "",
              "turbulence models with `mean` all zero: the mean is W20 ln(h / z0) / ln(20 ft / "
              "z0) at the altitude h, toward direction_deg (MIL-F-8785C wind shear); false: the "
              "mean is `mean` as given, zero included"});
    a->Visit("direction_deg", &direction_deg,
             {"deg", "[-360, 360]",
              "direction the profile's mean wind blows toward, counter-clockwise from world +x "
              "(90: toward +y)"});
    a->Visit("roughness_length_m", &roughness_length_m,
             {"m", "(0, 0.9144)",
              "surface roughness z0 of the log profile; default 0.15 ft, MIL-F-8785C's value for "
              "Category C (terminal, near-ground) flight phases (2 ft for the others)"});
    a->Visit("gusts", &gusts, {"", "", "discrete 1-cosine gusts (models gusts and dryden)"});
    a->Visit("preset", &preset,
             {"", "",
              "the wind by its W20 (speed 20 ft above ground), m/s: light_air 1.5, light_breeze "
              "3, gentle_breeze 5, moderate_breeze 7, fresh_breeze 9.5 (Beaufort bands); "
              "mil_light_15kt 7.72, mil_moderate_30kt 15.43, mil_severe_45kt 23.15 (MIL-F-8785C "
              "turbulence intensities). Sets the turbulence sigmas and the profile mean"});
    a->Visit("w20_mps", &w20_mps,
             {"m/s", ">= 0 (0: use the preset)",
              "overrides the preset's W20 (sigmas and profile mean) when > 0"});
    a->Visit("sigma_override", &sigma_override,
             {"m/s", "each >= 0 (all 0: use the formula)",
              "turbulence sigmas [su, sv, sw]; all zero: the low-altitude formula; otherwise "
              "used as given (a zero component switches that axis off)"});
    a->Visit("altitude_m", &altitude_m,
             {"m", ">= 0 (0: the vehicle's altitude)",
              "altitude for the scale lengths, sigmas and profile mean (0: p_W.z at each "
              "sample); clamped to [3.048, 304.8] m for the turbulence, [0.9144, 304.8] m for "
              "the mean"});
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
