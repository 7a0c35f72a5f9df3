#include "sim/core/wind.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "config/check.h"
#include "sim/core/dryden_field.h"

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLowAltitudeMinFt = 10.0;
constexpr double kLowAltitudeMaxFt = 1000.0;
// MIL-F-8785C states the wind-shear log profile for 3 ft <= h <= 1000 ft.
constexpr double kProfileMinFt = 3.0;

// The components of the air velocity a model adds up (a new WindModelKind belongs here).
struct WindComponents {
  bool mean = false;
  bool gusts = false;
  bool turbulence = false;
};
WindComponents ComponentsOf(WindModelKind model) {
  switch (model) {
    case WindModelKind::kNone:
      return {false, false, false};
    case WindModelKind::kConstant:
      return {true, false, false};
    case WindModelKind::kGusts:
      return {true, true, false};
    case WindModelKind::kDryden:
    case WindModelKind::kDrydenField:
      return {true, true, true};
  }
  QUADLOOP_CHECK(false, "a WindModelKind outside its names (validate the config first)");
  return {};
}

// splitmix64: decorrelated seeds for the independent random streams of one model.
std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// g_n(x) = int_0^1 u^n e^{-x u} du for n = 0, 1, 2 and x >= 0. The series avoids the
// cancellation of the closed forms at small x (g_2 ~ 1/3 while 2 - e^{-x}(2 + 2x + x^2) ~ x^3/3).
double ExpMoment(int n, double x) {
  if (x < 1.0) {
    double sum = 0.0;
    double term = 1.0;  // (-x)^k / k!
    for (int k = 0; k < 40; ++k) {
      const double add = term / (n + k + 1);
      sum += add;
      if (std::abs(add) < 1e-18 * std::abs(sum)) break;
      term *= -x / (k + 1);
    }
    return sum;
  }
  const double e = std::exp(-x);
  switch (n) {
    case 0:
      return -std::expm1(-x) / x;
    case 1:
      return (1.0 - e * (1.0 + x)) / (x * x);
    default:
      return (2.0 - e * (2.0 + x * (2.0 + x))) / (x * x * x);
  }
}

// Altitude actually used by the low-altitude formulas, m.
double EffectiveAltitude(const WindConfig& config, double vehicle_altitude_m) {
  const double h = config.altitude_m > 0.0 ? config.altitude_m : vehicle_altitude_m;
  const double h_ft = std::isfinite(h) ? h / kFootToMeter : kLowAltitudeMinFt;
  return std::clamp(h_ft, kLowAltitudeMinFt, kLowAltitudeMaxFt) * kFootToMeter;
}

// Mean + gusts + Dryden turbulence + force disturbance, each switched by the config.
class StandardWindModel final : public WindModel {
 public:
  StandardWindModel(const WindConfig& config, std::uint64_t seed)
      : config_(config),
        use_mean_(ComponentsOf(config.model).mean),
        use_gusts_(ComponentsOf(config.model).gusts),
        use_turbulence_(ComponentsOf(config.model).turbulence),
        axes_W_(TurbulenceAxes_W(MeanWind_W(config, 20.0 * kFootToMeter))),
        turbulence_noise_(StreamSeed(seed, 0)),
        force_noise_(StreamSeed(seed, 1)) {
    using Form = DrydenShapingFilter::Form;
    if (use_turbulence_) {
      filters_.emplace_back(Form::kLongitudinal, &turbulence_noise_);
      filters_.emplace_back(Form::kTransverse, &turbulence_noise_);
      filters_.emplace_back(Form::kTransverse, &turbulence_noise_);
    }
    if (config_.force_sigma_N > 0.0) {
      for (int i = 0; i < 3; ++i) force_state_[i] = force_noise_.Next();
    }
  }

  WindSample Step(double t_s, double dt_s, const Eigen::Vector3d& p_W,
                  const Eigen::Vector3d& v_W) override {
    QUADLOOP_CHECK(std::isfinite(dt_s) && dt_s >= 0.0 && std::isfinite(t_s),
                   "WindModel::Step needs a finite t and dt >= 0");
    WindSample out;
    Eigen::Vector3d deterministic_W = Eigen::Vector3d::Zero();
    if (use_mean_) deterministic_W += MeanWind_W(config_, p_W.z());
    if (use_gusts_) deterministic_W += GustVelocity_W(config_.gusts, t_s);

    if (use_turbulence_) {
      // The parameters change only with the (clamped) altitude: recompute when it moves.
      const double altitude = EffectiveAltitude(config_, p_W.z());
      if (altitude != params_.altitude_m) params_ = DrydenLowAltitude(config_, altitude);
      const DrydenParameters& params = params_;
      const double airspeed = std::max((v_W - deterministic_W).norm(), config_.airspeed_min_mps);
      Eigen::Vector3d turbulence_T;  // turbulence axes u, v, w
      for (int i = 0; i < 3; ++i) {
        const double h = airspeed * dt_s / params.scale_length_m[i];
        turbulence_T[i] = params.sigma_mps[i] * filters_[i].Step(h);
      }
      out.turbulence_W = axes_W_ * turbulence_T;
    }
    out.v_air_W = deterministic_W + out.turbulence_W;

    out.force_W = config_.force_constant_N;
    if (config_.force_sigma_N > 0.0) {
      // Exact discretisation of a unit-variance first-order Gauss-Markov process.
      const double phi = std::exp(-dt_s / config_.force_tau_s);
      const double gain = std::sqrt(-std::expm1(-2.0 * dt_s / config_.force_tau_s));
      for (int i = 0; i < 3; ++i) {
        if (dt_s > 0.0) force_state_[i] = phi * force_state_[i] + gain * force_noise_.Next();
      }
      out.force_W += config_.force_sigma_N * force_state_;
    }
    return out;
  }

 private:
  WindConfig config_;
  bool use_mean_;
  bool use_gusts_;
  bool use_turbulence_;
  Eigen::Matrix3d axes_W_;
  NormalSource turbulence_noise_;
  NormalSource force_noise_;
  std::vector<DrydenShapingFilter> filters_;  // u, v, w
  DrydenParameters params_;  // turbulence parameters at params_.altitude_m (0: none yet)
  Eigen::Vector3d force_state_{Eigen::Vector3d::Zero()};  // unit-variance force process
};

}  // namespace

double PresetW20Mps(WindPreset preset) {
  switch (preset) {
    case WindPreset::kLightAir:
      return 1.5;
    case WindPreset::kLightBreeze:
      return 3.0;
    case WindPreset::kGentleBreeze:
      return 5.0;
    case WindPreset::kModerateBreeze:
      return 7.0;
    case WindPreset::kFreshBreeze:
      return 9.5;
    case WindPreset::kMilLight:
      return 15.0 * kKnotToMps;
    case WindPreset::kMilModerate:
      return 30.0 * kKnotToMps;
    case WindPreset::kMilSevere:
      return 45.0 * kKnotToMps;
  }
  config::FailValue("preset", config::ToString(preset), config::ChoicesText<WindPreset>());
}

double W20Mps(const WindConfig& config) {
  return config.w20_mps > 0.0 ? config.w20_mps : PresetW20Mps(config.preset);
}

double LogProfileFactor(double altitude_m, double roughness_length_m) {
  const double h_ft = std::clamp(std::isfinite(altitude_m) ? altitude_m / kFootToMeter : 0.0,
                                 kProfileMinFt, kLowAltitudeMaxFt);
  const double z0_ft = roughness_length_m / kFootToMeter;
  return std::log(h_ft / z0_ft) / std::log(20.0 / z0_ft);
}

namespace {
bool MeanFromProfile(const WindConfig& config) {
  return ComponentsOf(config.model).turbulence && config.mean_profile && config.mean.isZero(0.0);
}
}  // namespace

Eigen::Vector3d MeanWind_W(const WindConfig& config, double altitude_m) {
  if (!ComponentsOf(config.model).mean) return Eigen::Vector3d::Zero();
  if (!MeanFromProfile(config)) return config.mean;
  const double h = config.altitude_m > 0.0 ? config.altitude_m : altitude_m;
  const double speed = W20Mps(config) * LogProfileFactor(h, config.roughness_length_m);
  const double heading = config.direction_deg * kPi / 180.0;
  return speed * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
}

DrydenParameters DrydenLowAltitude(const WindConfig& config, double altitude_m) {
  DrydenParameters out;
  out.altitude_m = EffectiveAltitude(config, altitude_m);
  const double h_ft = out.altitude_m / kFootToMeter;
  const double k = 0.177 + 0.000823 * h_ft;
  const double l_uv = out.altitude_m / std::pow(k, 1.2);
  out.scale_length_m = Eigen::Vector3d(l_uv, l_uv, out.altitude_m);
  if (config.sigma_override.isZero(0.0)) {
    const double sigma_w = 0.1 * W20Mps(config);
    const double sigma_uv = sigma_w / std::pow(k, 0.4);
    out.sigma_mps = Eigen::Vector3d(sigma_uv, sigma_uv, sigma_w);
  } else {
    out.sigma_mps = config.sigma_override;
  }
  return out;
}

Eigen::Vector3d TurbulenceSigma(const WindConfig& config, double altitude_m) {
  if (!ComponentsOf(config.model).turbulence) return Eigen::Vector3d::Zero();
  return DrydenLowAltitude(config, altitude_m).sigma_mps;
}

double MaxAirSpeedBound(const WindConfig& config, double altitude_m) {
  const WindComponents used = ComponentsOf(config.model);
  if (!used.mean) return 0.0;
  double gust_bound = 0.0;
  if (used.gusts && !config.gusts.empty()) {
    // Sweep over window edges: the largest sum of |amplitude| over simultaneously active gusts.
    std::vector<std::pair<double, double>> events;  // (time, +|A| at start or -|A| at end)
    for (const GustConfig& g : config.gusts) {
      events.emplace_back(g.start_s, g.amplitude.norm());
      events.emplace_back(g.start_s + g.duration_s, -g.amplitude.norm());
    }
    // Ends before starts at equal times: a gust ending as another begins does not overlap it.
    std::sort(events.begin(), events.end());
    double active = 0.0;
    for (const auto& e : events) {
      active += e.second;
      gust_bound = std::max(gust_bound, active);
    }
  }
  return MeanWind_W(config, altitude_m).norm() + gust_bound +
         3.0 * TurbulenceSigma(config, altitude_m).norm();
}

double MaxDisturbanceForceBound(const WindConfig& config) {
  return config.force_constant_N.norm() + 3.0 * std::sqrt(3.0) * config.force_sigma_N;
}

Eigen::Vector3d GustVelocity_W(const std::vector<GustConfig>& gusts, double t_s) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (const GustConfig& g : gusts) {
    const double s = (t_s - g.start_s) / g.duration_s;
    if (s <= 0.0 || s >= 1.0) continue;
    v += 0.5 * (1.0 - std::cos(2.0 * kPi * s)) * g.amplitude;
  }
  return v;
}

Eigen::Matrix3d TurbulenceAxes_W(const Eigen::Vector3d& mean_W) {
  Eigen::Vector3d u(mean_W.x(), mean_W.y(), 0.0);
  if (u.norm() < 1e-6) {
    u = Eigen::Vector3d::UnitX();
  } else {
    u.normalize();
  }
  const Eigen::Vector3d w = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d axes;
  axes.col(0) = u;
  axes.col(1) = w.cross(u);
  axes.col(2) = w;
  return axes;
}

NormalSource::NormalSource(std::uint64_t seed) : engine_(seed) {}

double NormalSource::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Uniforms in (0, 1] from the top 53 bits (the engine's output is specified by the standard).
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * kScale;
  const double u2 = static_cast<double>(engine_() >> 11) * kScale;
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * kPi * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * kPi * u2);
}

DrydenShapingFilter::DrydenShapingFilter(Form form, NormalSource* noise)
    : form_(form), noise_(noise), c_(OutputVector(form)) {
  QUADLOOP_CHECK(noise_ != nullptr, "DrydenShapingFilter needs a noise source");
  const Eigen::Matrix2d l = StationaryCovariance().llt().matrixL();
  z_ = l * Eigen::Vector2d(noise_->Next(), noise_->Next());
}

double DrydenShapingFilter::Step(double h) {
  QUADLOOP_CHECK(std::isfinite(h) && h >= 0.0, "DrydenShapingFilter::Step needs h >= 0");
  if (h == 0.0) return output();
  if (h != cached_h_) {
    a_d_ = Transition(h);
    const Eigen::Matrix2d q = ProcessNoise(h);
    // 2x2 Cholesky; q is a scaled Gram matrix, well conditioned after diagonal scaling.
    const double l11 = std::sqrt(q(0, 0));
    const double l21 = q(1, 0) / l11;
    const double l22 = std::sqrt(std::max(0.0, q(1, 1) - l21 * l21));
    l_d_ << l11, 0.0, l21, l22;
    cached_h_ = h;
  }
  const Eigen::Vector2d n(noise_->Next(), noise_->Next());
  z_ = a_d_ * z_ + l_d_ * n;
  return output();
}

Eigen::Matrix2d DrydenShapingFilter::Transition(double h) {
  // exp(A h) with A = [[-1, 0], [1, -1]].
  Eigen::Matrix2d a;
  a << 1.0, 0.0, h, 1.0;
  return std::exp(-h) * a;
}

Eigen::Matrix2d DrydenShapingFilter::ProcessNoise(double h) {
  // Q = int_0^h e^{-2u} [[1, u], [u, u^2]] du; J_n = h^{n+1} g_n(2h).
  const double j0 = h * ExpMoment(0, 2.0 * h);
  const double j1 = h * h * ExpMoment(1, 2.0 * h);
  const double j2 = h * h * h * ExpMoment(2, 2.0 * h);
  Eigen::Matrix2d q;
  q << j0, j1, j1, j2;
  return q;
}

Eigen::Matrix2d DrydenShapingFilter::StationaryCovariance() {
  Eigen::Matrix2d m;
  m << 0.5, 0.25, 0.25, 0.25;
  return m;
}

Eigen::Vector2d DrydenShapingFilter::OutputVector(Form form) {
  if (form == Form::kLongitudinal) return Eigen::Vector2d(std::sqrt(2.0), 0.0);
  return Eigen::Vector2d(std::sqrt(3.0), 1.0 - std::sqrt(3.0));
}

double DrydenShapingFilter::Autocorrelation(Form form, double x) {
  const double ax = std::abs(x);
  if (form == Form::kLongitudinal) return std::exp(-ax);
  return std::exp(-ax) * (1.0 - 0.5 * ax);
}

std::unique_ptr<WindModel> MakeWindModel(const WindConfig& config, std::uint64_t seed,
                                         const WindDomain& domain) {
  config.Validate();
  if (config.model == WindModelKind::kDrydenField) {
    return MakeDrydenFieldWindModel(config, seed, domain);
  }
  return std::make_unique<StandardWindModel>(config, seed);
}

}  // namespace quadloop::sim
