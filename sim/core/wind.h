// Wind: the air velocity at the vehicle and an optional direct force disturbance.
//
// WindConfig is the `wind:` section of a scenario YAML; its keys (unit, default, range, help) are
// declared in WindConfig::Serialize and listed in config/default.yaml. A discrete 1-cosine gust
// adds v(t) = A/2 (1 - cos(2 pi (t - start)/duration)) inside [start, start + duration], zero
// outside; gusts add up. A preset names a W20 (wind speed 20 ft above ground): the Beaufort
// breezes a Pelican can fly in, and MIL-F-8785C's light / moderate / severe (15 / 30 / 45 kt).
// One W20 gives both the turbulence sigmas (below) and, for the turbulence models, the mean
// wind at the flight altitude h by the MIL-F-8785C wind-shear (log) profile
//   u_mean(h) = W20 ln(h / z0) / ln(20 ft / z0),  3 ft <= h <= 1000 ft,
// z0 = 0.15 ft for Category C (terminal, near-ground) flight phases, 2 ft otherwise (key
// roughness_length_m), toward direction_deg; `mean` overrides it, `w20_mps` overrides the W20,
// `sigma_override` the sigmas. At 1.5 m the default profile gives 0.714 W20, while
// sigma_u = sigma_v = 0.196 W20 at the 10 ft clamp: sigma / V ~ 0.27, so Taylor's frozen
// turbulence (sigma << V) holds only roughly for a hovering vehicle. The Dryden altitude is
// clamped to the low-altitude range [10 ft, 1000 ft] = [3.048, 304.8] m.
// The force disturbance is applied whatever the model (it is independent of the air velocity).
//
// Dryden turbulence, MIL-F-8785C low-altitude form (h < 1000 ft), also in MIL-HDBK-1797 and the
// MathWorks "Dryden Wind Turbulence Model" page. h in ft:
//   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2
//   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
//   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u/V) s)
//   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v/V) s) / (1 + (L_v/V) s)^2, same for w.
// (MIL-HDBK-1797 writes the lateral/vertical filters with 2 L_v, 2 L_w and defines
// L_u = 2 L_v, L_w = h/2 at low altitude: the same spectra.) The spectra are one-sided,
// integral_0^inf Phi(w) dw = sigma^2, i.e. the filters are driven by white noise of two-sided
// intensity pi. Implemented as: each axis is a normalised two-state filter whose state has a
// fixed stationary covariance; it is discretised exactly (A_d = exp(A dt), Q_d =
// int_0^dt e^{As} B B^T e^{A^T s} ds in closed form, Cholesky, unit normals), so the output
// variance is sigma^2 at every time step, and the discretisation depends only on
// H = V dt / L (cached, recomputed when V, dt or L changes).
// Autocorrelations (x = V tau / L): u: sigma^2 e^{-x}; v, w: sigma^2 e^{-x} (1 - x/2).
//
// Airspeed V: Taylor's frozen-turbulence conversion needs the speed of the vehicle through the
// air. V = max(|v_W - (mean + gusts(t))|, airspeed_min_mps) at each sample (turbulence itself is
// excluded, to avoid a feedback loop). The floor keeps a hovering vehicle in still air from
// seeing frozen (V -> 0) turbulence: at 2 m/s and 3 m altitude the vertical correlation time is
// L_w / V = 1.5 s, longitudinal L_u / V = 11.5 s.
//
// Turbulence axes: u along the horizontal direction of the mean wind (world x when the
// horizontal mean is below 1e-6 m/s), v horizontal and perpendicular (z cross u), w world up.
//
// Randomness: seeded std::mt19937_64 per stream (turbulence, force) and a fixed Box-Muller
// transform (std::normal_distribution's algorithm differs between standard libraries), so a
// seed gives the same sequence everywhere.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "config/param.h"
#include "sim/scenario/wind_config.h"

namespace quadloop::sim {

constexpr double kFootToMeter = 0.3048;
constexpr double kKnotToMps = 1852.0 / 3600.0;

/// W20 of a preset in m/s (see WindPreset); throws std::invalid_argument for a value outside
/// WindPreset's names.
double PresetW20Mps(WindPreset preset);

/// The W20 in effect: w20_mps when > 0, else the preset's.
double W20Mps(const WindConfig& config);

/// MIL-F-8785C wind shear: mean speed at altitude h over W20, ln(h / z0) / ln(20 ft / z0), h in
/// m clamped to [3, 1000] ft, z0 = roughness_length_m.
double LogProfileFactor(double altitude_m, double roughness_length_m);

/// Dryden parameters in turbulence axes (u, v, w).
struct DrydenParameters {
  double altitude_m = 0.0;                                  // altitude used (after clamping), m
  Eigen::Vector3d sigma_mps{Eigen::Vector3d::Zero()};       // [su, sv, sw], m/s
  Eigen::Vector3d scale_length_m{Eigen::Vector3d::Ones()};  // [Lu, Lv, Lw], m
};

/// Low-altitude Dryden parameters at `altitude_m` (replaced by config.altitude_m when that is
/// > 0; clamped to [10, 1000] ft), with W20 from preset / w20_mps and sigma_override applied.
/// Independent of config.model.
DrydenParameters DrydenLowAltitude(const WindConfig& config, double altitude_m);

/// Mean air velocity (world, m/s) the model produces at `altitude_m` (replaced by
/// config.altitude_m when that is > 0): zero for model none; `mean` as given unless the model
/// is turbulent, mean_profile is set and `mean` is all zero; then W20 * LogProfileFactor toward
/// direction_deg (horizontal).
Eigen::Vector3d MeanWind_W(const WindConfig& config, double altitude_m);

/// Nominal turbulence sigmas [su, sv, sw] (m/s) the model produces at `altitude_m`: zero unless
/// the model has turbulence (dryden, dryden_field). The sigmas grow as the altitude drops, so an
/// altitude below 3.048 m (or 0) gives the worst case over the whole low-altitude range.
Eigen::Vector3d TurbulenceSigma(const WindConfig& config, double altitude_m);

/// Bound on |air velocity| for funnel design, m/s: max over t of |mean| + sum of |amplitude| of
/// the gusts active at t (if the model uses gusts) + 3 |sigma| (Euclidean norm of the sigma
/// vector at `altitude_m`). The turbulence term is a 3-sigma bound, not a hard one.
double MaxAirSpeedBound(const WindConfig& config, double altitude_m);

/// Bound on |direct force disturbance|, N: |force_constant_N| + 3 |sigma vector| =
/// |force_constant_N| + 3 sqrt(3) force_sigma_N (a 3-sigma bound on the random part). Add it to
/// the drag bound when sizing a funnel; MaxAirSpeedBound does not include it.
double MaxDisturbanceForceBound(const WindConfig& config);

/// Sum of the 1-cosine gust velocities at time t_s, world, m/s.
Eigen::Vector3d GustVelocity_W(const std::vector<GustConfig>& gusts, double t_s);

/// Columns: turbulence axes u, v, w expressed in world (see above).
Eigen::Matrix3d TurbulenceAxes_W(const Eigen::Vector3d& mean_W);

/// Standard normal samples from a seeded std::mt19937_64 (Box-Muller, portable).
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed);
  double Next();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// One Dryden axis with unit sigma, in normalised time x = V t / L. State z (2 x 1):
///   z1' = -z1 + n (first-order part), z2' = -z2 + z1 (cascade), n unit-intensity white noise,
/// stationary covariance M = [[1/2, 1/4], [1/4, 1/4]]. Output y = c^T z with
///   c = [sqrt(2), 0] (longitudinal: PSD of H_u), c = [sqrt(3), 1 - sqrt(3)] (lateral/vertical).
/// Both give Var(y) = c^T M c = 1.
class DrydenShapingFilter {
 public:
  enum class Form { kLongitudinal, kTransverse };

  /// Starts from a sample of the stationary distribution.
  DrydenShapingFilter(Form form, NormalSource* noise);

  /// Advances by the normalised step h = V dt / L >= 0 (exact discretisation) and returns y.
  double Step(double h);
  double output() const { return c_.dot(z_); }
  Form form() const { return form_; }

  /// Exact discrete transition and process-noise covariance of the normalised state for step h.
  static Eigen::Matrix2d Transition(double h);
  static Eigen::Matrix2d ProcessNoise(double h);
  static Eigen::Matrix2d StationaryCovariance();
  static Eigen::Vector2d OutputVector(Form form);
  /// Normalised autocorrelation R(x) / sigma^2 at lag x = V tau / L.
  static double Autocorrelation(Form form, double x);

 private:
  Form form_;
  NormalSource* noise_;
  Eigen::Vector2d c_;
  Eigen::Vector2d z_{Eigen::Vector2d::Zero()};
  double cached_h_ = -1.0;                            // step of the cached matrices
  Eigen::Matrix2d a_d_{Eigen::Matrix2d::Identity()};  // Transition(cached_h_)
  Eigen::Matrix2d l_d_{Eigen::Matrix2d::Zero()};      // Cholesky factor of ProcessNoise
};

/// One wind sample at the vehicle.
struct WindSample {
  Eigen::Vector3d v_air_W{Eigen::Vector3d::Zero()};       // air velocity, world, m/s
  Eigen::Vector3d turbulence_W{Eigen::Vector3d::Zero()};  // its Dryden part, world, m/s
  Eigen::Vector3d force_W{Eigen::Vector3d::Zero()};       // external force on the CoM, world, N
};

/// A source of wind. Call Step once per physics step.
class WindModel {
 public:
  virtual ~WindModel() = default;
  /// Advances the internal random state by dt_s >= 0 and returns the sample at time t_s for a
  /// vehicle at p_W (m) moving at v_W (m/s, world). dt_s = 0 returns the current state (the
  /// initial state is already stationary). Throws std::logic_error for dt_s < 0 or non-finite.
  virtual WindSample Step(double t_s, double dt_s, const Eigen::Vector3d& p_W,
                          const Eigen::Vector3d& v_W) = 0;
};

/// What a spatial model (dryden_field) needs of the flight: the box it must cover and the
/// altitude of its turbulence parameters when config.altitude_m is 0.
struct WindDomain {
  Eigen::Vector3d min_W{Eigen::Vector3d::Constant(-50.0)};  // box corner, world, m
  Eigen::Vector3d max_W{Eigen::Vector3d::Constant(50.0)};   // box corner, world, m
  double altitude_m = 0.0;                                  // reference altitude, m
};

/// The model selected by config.model (config must be valid: Validate() is called, and throws).
/// Streams derived from `seed`: the same seed gives the same sequence. `domain` is used by
/// dryden_field only.
std::unique_ptr<WindModel> MakeWindModel(const WindConfig& config, std::uint64_t seed,
                                         const WindDomain& domain = {});

}  // namespace quadloop::sim
