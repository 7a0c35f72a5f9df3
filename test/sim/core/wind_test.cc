#include "sim/core/wind.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadloop::sim {
namespace {

using Form = DrydenShapingFilter::Form;
constexpr double kPi = 3.14159265358979323846;

// ---------- Exact discretisation: analytic properties ----------

// The discrete covariance recursion keeps the stationary covariance for any step:
// A_d M A_d^T + Q_d = M (this is what makes the variance independent of dt).
TEST(DrydenShapingFilter, StationaryCovarianceIsAFixedPointForAnyStep) {
  const Eigen::Matrix2d m = DrydenShapingFilter::StationaryCovariance();
  for (double h : {1e-9, 1e-6, 1e-4, 1e-2, 0.3, 0.99, 1.0, 1.01, 3.0, 50.0}) {
    const Eigen::Matrix2d a = DrydenShapingFilter::Transition(h);
    const Eigen::Matrix2d q = DrydenShapingFilter::ProcessNoise(h);
    EXPECT_LT((a * m * a.transpose() + q - m).cwiseAbs().maxCoeff(), 1e-14) << "h " << h;
    // Q_d is positive definite, with the small-step scaling of the exact integral.
    EXPECT_GT(q.determinant(), 0.0) << "h " << h;
  }
  // Small step: Q ~ [[h, h^2/2], [h^2/2, h^3/3]] (relative accuracy survives, no cancellation).
  const double h = 1e-6;
  const Eigen::Matrix2d q = DrydenShapingFilter::ProcessNoise(h);
  EXPECT_NEAR(q(0, 0) / h, 1.0, 1e-5);
  EXPECT_NEAR(q(1, 0) / (h * h / 2), 1.0, 1e-5);
  EXPECT_NEAR(q(1, 1) / (h * h * h / 3), 1.0, 1e-5);
}

// Q_d(h) against a direct Simpson quadrature of int_0^h e^{As} B B^T e^{A^T s} ds, and the
// semigroup property Q(h1 + h2) = A(h2) Q(h1) A(h2)^T + Q(h2).
TEST(DrydenShapingFilter, ProcessNoiseMatchesQuadratureAndComposes) {
  for (double h : {0.05, 0.7, 2.5}) {
    const int n = 2000;
    Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
    for (int i = 0; i <= n; ++i) {
      const double s = h * i / n;
      const Eigen::Vector2d eb = DrydenShapingFilter::Transition(s).col(0);  // B = e1
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      sum += w * eb * eb.transpose();
    }
    sum *= h / (3.0 * n);
    EXPECT_LT((sum - DrydenShapingFilter::ProcessNoise(h)).cwiseAbs().maxCoeff(), 1e-12);
  }
  const double h1 = 0.37, h2 = 1.3;
  const Eigen::Matrix2d a2 = DrydenShapingFilter::Transition(h2);
  const Eigen::Matrix2d composed = a2 * DrydenShapingFilter::ProcessNoise(h1) * a2.transpose() +
                                   DrydenShapingFilter::ProcessNoise(h2);
  EXPECT_LT((composed - DrydenShapingFilter::ProcessNoise(h1 + h2)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((DrydenShapingFilter::Transition(h1) * a2 - DrydenShapingFilter::Transition(h1 + h2))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
}

// The state-space output has unit variance and the Dryden autocorrelations
// u: e^{-x}, v/w: e^{-x}(1 - x/2): R(x) = c^T A(x) M c.
TEST(DrydenShapingFilter, OutputVarianceAndAutocorrelationAreDryden) {
  const Eigen::Matrix2d m = DrydenShapingFilter::StationaryCovariance();
  for (Form form : {Form::kLongitudinal, Form::kTransverse}) {
    const Eigen::Vector2d c = DrydenShapingFilter::OutputVector(form);
    EXPECT_NEAR(c.dot(m * c), 1.0, 1e-15);
    for (double x : {0.1, 0.5, 1.0, 2.0, 4.0}) {
      const double r = c.dot(DrydenShapingFilter::Transition(x) * m * c);
      const double expected =
          form == Form::kLongitudinal ? std::exp(-x) : std::exp(-x) * (1.0 - 0.5 * x);
      EXPECT_NEAR(r, expected, 1e-14);
      EXPECT_NEAR(DrydenShapingFilter::Autocorrelation(form, x), expected, 1e-15);
    }
  }
}

// The MIL-F-8785C filters, driven by white noise of two-sided intensity pi (one-sided unit PSD),
// have variance sigma^2: int_0^inf |H(jw)|^2 dw = sigma^2. And the normalised state-space
// transfer function c^T (sI - A)^{-1} e1 has the MIL shape.
TEST(DrydenShapingFilter, MilSpectraIntegrateToSigmaSquared) {
  const double sigma = 1.7, length = 23.0, airspeed = 4.0, a = length / airspeed;
  auto h_u2 = [&](double w) { return sigma * sigma * 2 * a / kPi / (1 + a * a * w * w); };
  auto h_v2 = [&](double w) {
    const double aw2 = a * a * w * w;
    return sigma * sigma * a / kPi * (1 + 3 * aw2) / ((1 + aw2) * (1 + aw2));
  };
  // w = tan(theta) / a maps [0, pi/2) onto [0, inf); midpoint rule.
  auto integrate = [&](auto f) {
    const int n = 200000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double th = (i + 0.5) * (kPi / 2) / n;
      const double c = std::cos(th);
      sum += f(std::tan(th) / a) / (a * c * c);
    }
    return sum * (kPi / 2) / n;
  };
  EXPECT_NEAR(integrate(h_u2) / (sigma * sigma), 1.0, 1e-6);
  EXPECT_NEAR(integrate(h_v2) / (sigma * sigma), 1.0, 1e-6);

  const Eigen::Matrix2cd a_c = [] {
    Eigen::Matrix2cd m;
    m << -1.0, 0.0, 1.0, -1.0;
    return m;
  }();
  for (double w : {0.0, 0.3, 1.0, 7.0}) {
    const std::complex<double> s(0.0, w);
    const Eigen::Vector2cd x =
        (s * Eigen::Matrix2cd::Identity() - a_c).inverse() * Eigen::Vector2cd(1.0, 0.0);
    const auto gu =
        DrydenShapingFilter::OutputVector(Form::kLongitudinal).cast<std::complex<double>>().dot(x);
    const auto gv =
        DrydenShapingFilter::OutputVector(Form::kTransverse).cast<std::complex<double>>().dot(x);
    EXPECT_LT(std::abs(gu - std::sqrt(2.0) / (1.0 + s)), 1e-14);
    EXPECT_LT(std::abs(gv - (1.0 + std::sqrt(3.0) * s) / ((1.0 + s) * (1.0 + s))), 1e-14);
  }
}

// ---------- Sampled statistics of the full model ----------

struct AxisStats {
  double sigma = 0.0;
  std::vector<double> x_lag;  // lags actually used (whole steps), units of L / V
  std::vector<double> rho;    // normalised sample autocorrelation at those lags
};

// Runs a dryden model with a still vehicle (turbulence axes = world x, y, z) and returns the
// sample sigma and autocorrelation of each axis at lags x_lag (in units of that axis's L / V).
std::vector<AxisStats> MeasureTurbulence(const WindConfig& config, double dt, double duration,
                                         const std::vector<double>& x_lags, std::uint64_t seed) {
  auto model = MakeWindModel(config, seed);
  const DrydenParameters params = DrydenLowAltitude(config, 0.0);
  const double airspeed = config.airspeed_min_mps;
  const long steps = static_cast<long>(duration / dt);
  std::vector<AxisStats> out(3);
  for (int axis = 0; axis < 3; ++axis) out[axis].rho.assign(x_lags.size(), 0.0);
  std::vector<std::vector<long>> lag_steps(3);
  std::vector<std::vector<double>> buffer(3);  // ring buffers of past samples
  long max_lag = 1;
  for (int axis = 0; axis < 3; ++axis) {
    for (double x : x_lags) {
      const long k = std::max(1L, std::lround(x * params.scale_length_m[axis] / airspeed / dt));
      lag_steps[axis].push_back(k);
      out[axis].x_lag.push_back(k * dt * airspeed / params.scale_length_m[axis]);
      max_lag = std::max(max_lag, k + 1);
    }
  }
  for (auto& b : buffer) b.assign(max_lag, 0.0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  std::vector<std::vector<double>> lag_sum(3, std::vector<double>(x_lags.size(), 0.0));
  const Eigen::Vector3d p(0.0, 0.0, 1.0), v = Eigen::Vector3d::Zero();
  for (long k = 0; k < steps; ++k) {
    const Eigen::Vector3d y = model->Step(k * dt, dt, p, v).turbulence_W;
    for (int axis = 0; axis < 3; ++axis) {
      buffer[axis][k % max_lag] = y[axis];
      for (std::size_t j = 0; j < x_lags.size(); ++j) {
        const long lag = lag_steps[axis][j];
        if (k >= lag) lag_sum[axis][j] += y[axis] * buffer[axis][(k - lag) % max_lag];
      }
    }
    sum += y;
    sum2 += y.cwiseProduct(y);
  }
  for (int axis = 0; axis < 3; ++axis) {
    // The process has zero mean by construction: use the raw second moment.
    const double var = sum2[axis] / steps;
    out[axis].sigma = std::sqrt(var);
    for (std::size_t j = 0; j < x_lags.size(); ++j) {
      out[axis].rho[j] = lag_sum[axis][j] / (steps - lag_steps[axis][j]) / var;
    }
  }
  return out;
}

WindConfig StatisticsConfig() {
  WindConfig c;
  c.model = WindModelKind::kDryden;
  c.preset = WindPreset::kMilLight;
  c.mean_profile = false;     // zero mean: the statistics of the turbulence alone
  c.altitude_m = 3.048;       // 10 ft: L_w = 3.05 m, L_u = L_v = 23.05 m
  c.airspeed_min_mps = 20.0;  // correlation times L/V: 1.15 s (u, v), 0.15 s (w)
  return c;
}

// Sample sigma within 5 % of the model and autocorrelation within 0.05 sigma^2 of it at
// dt = 1 ms, 10 ms and a coarse 100 ms (h_w = V dt / L_w = 0.66): the exact discretisation keeps
// sigma and the correlation independent of dt. Lags are whole steps (x printed is the one used).
TEST(DrydenTurbulence, SampleSigmaAndAutocorrelationMatchModelAtEveryStep) {
  const WindConfig config = StatisticsConfig();
  const DrydenParameters params = DrydenLowAltitude(config, 0.0);
  const std::vector<double> x_lags = {0.25, 0.5, 1.0};
  for (double dt : {0.001, 0.01, 0.1}) {
    const double duration = dt < 0.005 ? 4000.0 : 8000.0;  // 3500 / 7000 u-correlation times
    const auto stats = MeasureTurbulence(config, dt, duration, x_lags, 42);
    for (int axis = 0; axis < 3; ++axis) {
      const Form form = axis == 0 ? Form::kLongitudinal : Form::kTransverse;
      const double s_model = params.sigma_mps[axis];
      std::printf("dt %.3f s axis %c: sigma %.4f (model %.4f, %+.2f %%)", dt, "uvw"[axis],
                  stats[axis].sigma, s_model, 100.0 * (stats[axis].sigma / s_model - 1.0));
      EXPECT_NEAR(stats[axis].sigma / s_model, 1.0, 0.05) << "dt " << dt << " axis " << axis;
      for (std::size_t j = 0; j < x_lags.size(); ++j) {
        const double x = stats[axis].x_lag[j];
        const double rho_model = DrydenShapingFilter::Autocorrelation(form, x);
        std::printf("  rho(%.2f L/V) %.4f (model %.4f)", x, stats[axis].rho[j], rho_model);
        // 5 % of sigma^2 (the autocorrelation normalised by the variance).
        EXPECT_NEAR(stats[axis].rho[j], rho_model, 0.05)
            << "dt " << dt << " axis " << axis << " lag " << x_lags[j];
      }
      std::printf("\n");
    }
  }
}

// A vehicle whose airspeed jumps between 2 and 30 m/s keeps the claimed sigma (the normalised
// state has a V-independent stationary covariance; the discretisation is recomputed).
TEST(DrydenTurbulence, VarianceHoldsWhileAirspeedChanges) {
  WindConfig config = StatisticsConfig();
  config.airspeed_min_mps = 2.0;
  config.sigma_override = Eigen::Vector3d(1.0, 2.0, 0.5);
  auto model = MakeWindModel(config, 7);
  const double dt = 0.01;
  Eigen::Vector3d sum2 = Eigen::Vector3d::Zero();
  const long steps = 400000;
  for (long k = 0; k < steps; ++k) {
    const double speed = (k / 500) % 2 ? 30.0 : 0.0;  // 5 s at hover, 5 s at 30 m/s
    sum2 += model->Step(k * dt, dt, Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(speed, 0, 0))
                .turbulence_W.cwiseAbs2();
  }
  const Eigen::Vector3d sigma = (sum2 / steps).cwiseSqrt();
  std::printf("changing V: sigma [%.4f %.4f %.4f] (model [1 2 0.5])\n", sigma.x(), sigma.y(),
              sigma.z());
  EXPECT_NEAR(sigma.x() / 1.0, 1.0, 0.05);
  EXPECT_NEAR(sigma.y() / 2.0, 1.0, 0.05);
  EXPECT_NEAR(sigma.z() / 0.5, 1.0, 0.05);
}

TEST(DrydenTurbulence, SameSeedSameSequenceDifferentSeedDiffers) {
  WindConfig config = StatisticsConfig();
  config.force_sigma_N = 0.5;
  auto a = MakeWindModel(config, 123), b = MakeWindModel(config, 123),
       c = MakeWindModel(config, 124);
  bool any_difference = false;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(0, 0, 2), v(1, 0, 0);
    const WindSample sa = a->Step(k * 0.002, 0.002, p, v);
    const WindSample sb = b->Step(k * 0.002, 0.002, p, v);
    const WindSample sc = c->Step(k * 0.002, 0.002, p, v);
    ASSERT_EQ(sa.v_air_W, sb.v_air_W) << "step " << k;
    ASSERT_EQ(sa.force_W, sb.force_W) << "step " << k;
    if (sa.v_air_W != sc.v_air_W) any_difference = true;
  }
  EXPECT_TRUE(any_difference);
}

TEST(DrydenTurbulence, AxesFollowTheMeanWind) {
  const Eigen::Matrix3d axes = TurbulenceAxes_W(Eigen::Vector3d(0.0, 5.0, 1.0));
  EXPECT_TRUE(axes.col(0).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(axes.col(1).isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(axes.col(2).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(TurbulenceAxes_W(Eigen::Vector3d::Zero()).isIdentity());

  // Only longitudinal turbulence, mean along +y: fluctuations stay on the y axis.
  WindConfig config = StatisticsConfig();
  config.mean = Eigen::Vector3d(0.0, 5.0, 0.0);
  config.sigma_override = Eigen::Vector3d(1.0, 0.0, 0.0);
  auto model = MakeWindModel(config, 1);
  double max_y = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const WindSample s =
        model->Step(k * 0.01, 0.01, Eigen::Vector3d(0, 0, 2), Eigen::Vector3d::Zero());
    EXPECT_NEAR(s.turbulence_W.x(), 0.0, 1e-15);
    EXPECT_NEAR(s.turbulence_W.z(), 0.0, 1e-15);
    EXPECT_EQ(s.v_air_W, config.mean + s.turbulence_W);
    max_y = std::max(max_y, std::abs(s.turbulence_W.y()));
  }
  EXPECT_GT(max_y, 0.1);
}

// ---------- Low-altitude parameters ----------

TEST(DrydenParameters, PresetsGiveSigmaWOfTenPercentOfW20) {
  WindConfig config;
  config.model = WindModelKind::kDryden;
  const double kt = 1852.0 / 3600.0;
  const std::vector<std::pair<WindPreset, double>> presets = {
      {WindPreset::kLightAir, 1.5},        {WindPreset::kLightBreeze, 3.0},
      {WindPreset::kGentleBreeze, 5.0},    {WindPreset::kModerateBreeze, 7.0},
      {WindPreset::kFreshBreeze, 9.5},     {WindPreset::kMilLight, 15 * kt},
      {WindPreset::kMilModerate, 30 * kt}, {WindPreset::kMilSevere, 45 * kt}};
  for (const auto& [preset, w20] : presets) {
    const std::string name = config::ToString(preset);
    config.preset = preset;
    EXPECT_NEAR(PresetW20Mps(preset), w20, 1e-12);
    for (double h : {1.0, 10.0, 30.48, 100.0, 300.0}) {
      EXPECT_NEAR(TurbulenceSigma(config, h).z(), 0.1 * w20, 1e-12) << name << " h " << h;
    }
  }
  config.w20_mps = 10.0;  // override of the preset
  EXPECT_NEAR(TurbulenceSigma(config, 20.0).z(), 1.0, 1e-12);
}

TEST(DrydenParameters, LowAltitudeFormulasAndClamping) {
  WindConfig config;
  config.model = WindModelKind::kDryden;
  config.preset = WindPreset::kMilModerate;
  const double sigma_w = 0.1 * 30 * 1852.0 / 3600.0;
  // h = 100 ft: L_u = 100 / 0.2593^1.2 ft = 153.98 m, sigma_u / sigma_w = 1.71585.
  DrydenParameters p = DrydenLowAltitude(config, 30.48);
  EXPECT_NEAR(p.scale_length_m.x(), 153.9756, 1e-3);
  EXPECT_NEAR(p.scale_length_m.y(), 153.9756, 1e-3);
  EXPECT_NEAR(p.scale_length_m.z(), 30.48, 1e-9);
  EXPECT_NEAR(p.sigma_mps.x() / sigma_w, 1.71585, 1e-5);
  EXPECT_NEAR(p.sigma_mps.y() / sigma_w, 1.71585, 1e-5);
  // Below 10 ft (and 0): clamped to 10 ft, L_u = 23.05 m, ratio 1.96298 (worst case).
  for (double h : {0.0, 0.5, 3.048}) {
    p = DrydenLowAltitude(config, h);
    EXPECT_NEAR(p.altitude_m, 3.048, 1e-12);
    EXPECT_NEAR(p.scale_length_m.x(), 23.0548, 1e-3);
    EXPECT_NEAR(p.sigma_mps.x() / sigma_w, 1.96298, 1e-5);
  }
  EXPECT_NEAR(DrydenLowAltitude(config, 5000.0).altitude_m, 304.8, 1e-9);
  // A fixed altitude replaces the vehicle's.
  config.altitude_m = 30.48;
  EXPECT_NEAR(DrydenLowAltitude(config, 1.0).scale_length_m.z(), 30.48, 1e-9);
  // sigma_override replaces the formula.
  config.sigma_override = Eigen::Vector3d(0.3, 0.2, 0.1);
  EXPECT_EQ(TurbulenceSigma(config, 1.0), config.sigma_override);
  config.model = WindModelKind::kConstant;
  EXPECT_EQ(TurbulenceSigma(config, 1.0), Eigen::Vector3d::Zero());
}

TEST(DrydenParameters, MaxAirSpeedBound) {
  WindConfig config;
  config.model = WindModelKind::kDryden;
  config.mean = Eigen::Vector3d(3.0, 4.0, 0.0);
  config.sigma_override = Eigen::Vector3d(1.0, 2.0, 2.0);  // |sigma| = 3
  GustConfig g1, g2, g3;
  g1.start_s = 1.0, g1.duration_s = 2.0, g1.amplitude = Eigen::Vector3d(2.0, 0.0, 0.0);
  g2.start_s = 2.0, g2.duration_s = 2.0, g2.amplitude = Eigen::Vector3d(0.0, 1.5, 0.0);
  g3.start_s = 4.0, g3.duration_s = 1.0, g3.amplitude = Eigen::Vector3d(0.0, 0.0, 3.0);
  config.gusts = {g1, g2, g3};
  // 5 (mean) + max(2 + 1.5 overlapping, 3 alone; g2 ends as g3 starts) + 3 * 3.
  EXPECT_NEAR(MaxAirSpeedBound(config, 2.0), 5.0 + 3.5 + 9.0, 1e-12);
  config.model = WindModelKind::kGusts;
  EXPECT_NEAR(MaxAirSpeedBound(config, 2.0), 8.5, 1e-12);
  config.model = WindModelKind::kConstant;
  EXPECT_NEAR(MaxAirSpeedBound(config, 2.0), 5.0, 1e-12);
  config.model = WindModelKind::kNone;
  EXPECT_EQ(MaxAirSpeedBound(config, 2.0), 0.0);
}

// MIL-F-8785C wind shear: u(h) = W20 ln(h / z0) / ln(20 ft / z0), z0 = 0.15 ft by default.
TEST(MeanWindProfile, LogProfileFromW20) {
  WindConfig config;
  config.model = WindModelKind::kDryden;
  config.preset = WindPreset::kGentleBreeze;  // W20 = 5 m/s
  const double ft = 0.3048;
  // At 20 ft the profile gives W20 itself; toward +x by default.
  EXPECT_TRUE(MeanWind_W(config, 20.0 * ft).isApprox(Eigen::Vector3d(5.0, 0.0, 0.0), 1e-12));
  // At 1.5 m = 4.9213 ft: ln(4.9213 / 0.15) / ln(20 / 0.15) = 3.49067 / 4.89285 = 0.713425.
  EXPECT_NEAR(LogProfileFactor(1.5, 0.15 * ft), 0.713425, 1e-6);
  EXPECT_NEAR(MeanWind_W(config, 1.5).norm(), 5.0 * 0.713425, 1e-5);
  // 2 ft roughness (the other flight phases): ln(4.9213 / 2) / ln(10) = 0.391046.
  EXPECT_NEAR(LogProfileFactor(1.5, 2.0 * ft), 0.391046, 1e-6);
  // Clamped to [3, 1000] ft: the ground and the vehicle below 3 ft see the 3 ft value.
  EXPECT_EQ(LogProfileFactor(0.0, 0.15 * ft), LogProfileFactor(3.0 * ft, 0.15 * ft));
  EXPECT_EQ(LogProfileFactor(0.5, 0.15 * ft), LogProfileFactor(3.0 * ft, 0.15 * ft));
  EXPECT_EQ(LogProfileFactor(1e4, 0.15 * ft), LogProfileFactor(1000.0 * ft, 0.15 * ft));
  // The mean grows with altitude; the direction is a key; w20_mps overrides the preset.
  EXPECT_LT(MeanWind_W(config, 1.0).norm(), MeanWind_W(config, 3.0).norm());
  config.direction_deg = 90.0;
  config.w20_mps = 2.0;
  const Eigen::Vector3d m = MeanWind_W(config, 20.0 * ft);
  EXPECT_NEAR(m.x(), 0.0, 1e-12);
  EXPECT_NEAR(m.y(), 2.0, 1e-12);
  EXPECT_EQ(m.z(), 0.0);
  // A fixed wind.altitude_m replaces the vehicle's altitude.
  config.altitude_m = 20.0 * ft;
  EXPECT_NEAR(MeanWind_W(config, 100.0).y(), 2.0, 1e-12);
}

TEST(MeanWindProfile, ExplicitMeanAndNonTurbulentModelsOverrideIt) {
  WindConfig config;
  config.model = WindModelKind::kDryden;
  config.preset = WindPreset::kGentleBreeze;
  config.mean = Eigen::Vector3d(0.0, 2.0, 0.0);  // given: used as it is
  EXPECT_EQ(MeanWind_W(config, 1.5), config.mean);
  config.mean.setZero();
  config.mean_profile = false;  // zero mean with turbulence
  EXPECT_EQ(MeanWind_W(config, 1.5), Eigen::Vector3d::Zero());
  config.mean_profile = true;
  config.model = WindModelKind::kConstant;  // no turbulence: `mean` as given, zero here
  EXPECT_EQ(MeanWind_W(config, 1.5), Eigen::Vector3d::Zero());
  config.model = WindModelKind::kNone;
  config.mean = Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_EQ(MeanWind_W(config, 1.5), Eigen::Vector3d::Zero());
}

TEST(MeanWindProfile, ModelFliesTheProfileAndTheBoundIncludesIt) {
  WindConfig config;
  config.model = WindModelKind::kDryden;
  config.preset = WindPreset::kLightBreeze;  // W20 = 3 m/s
  config.direction_deg = 90.0;
  config.sigma_override = Eigen::Vector3d(1e-9, 1e-9, 1e-9);  // turbulence negligible
  auto model = MakeWindModel(config, 3);
  for (double z : {1.0, 1.5, 4.0}) {
    const WindSample s = model->Step(0.0, 0.0, Eigen::Vector3d(0, 0, z), Eigen::Vector3d::Zero());
    EXPECT_NEAR((s.v_air_W - s.turbulence_W - MeanWind_W(config, z)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(s.v_air_W.y(), 3.0 * LogProfileFactor(z, config.roughness_length_m), 1e-6);
  }
  EXPECT_NEAR(MaxAirSpeedBound(config, 1.5),
              3.0 * LogProfileFactor(1.5, config.roughness_length_m) + 3.0 * std::sqrt(3e-18),
              1e-9);
}

// ---------- Deterministic models ----------

TEST(Gusts, OneMinusCosineShape) {
  WindConfig config;
  config.model = WindModelKind::kGusts;
  config.mean = Eigen::Vector3d(1.0, 0.0, 0.0);
  GustConfig g;
  g.start_s = 1.0;
  g.duration_s = 2.0;
  g.amplitude = Eigen::Vector3d(3.0, 0.0, -1.0);
  config.gusts = {g};
  auto model = MakeWindModel(config, 0);
  auto air = [&](double t) {
    return model->Step(t, 0.0, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero()).v_air_W;
  };
  EXPECT_EQ(air(0.0), config.mean);
  EXPECT_EQ(air(0.999), config.mean);
  EXPECT_EQ(air(1.0), config.mean);
  EXPECT_TRUE(air(2.0).isApprox(config.mean + g.amplitude, 1e-15));  // peak at mid-window
  EXPECT_TRUE(air(1.5).isApprox(config.mean + 0.5 * g.amplitude, 1e-12));
  EXPECT_TRUE(air(2.5).isApprox(config.mean + 0.5 * g.amplitude, 1e-12));
  EXPECT_EQ(air(3.0), config.mean);
  EXPECT_EQ(air(10.0), config.mean);
  // Shape everywhere inside the window, and never above the peak.
  for (double t = 1.0; t <= 3.0; t += 0.01) {
    const double s = 0.5 * (1.0 - std::cos(2.0 * kPi * (t - 1.0) / 2.0));
    EXPECT_TRUE((GustVelocity_W(config.gusts, t) - s * g.amplitude).isZero(1e-12)) << t;
    EXPECT_LE(GustVelocity_W(config.gusts, t).norm(), g.amplitude.norm() + 1e-12);
  }
  // The constant model ignores the gusts.
  config.model = WindModelKind::kConstant;
  model = MakeWindModel(config, 0);
  EXPECT_EQ(air(2.0), config.mean);
}

TEST(ConstantWind, MeanOnlyAndNoneIsStill) {
  WindConfig config;
  config.model = WindModelKind::kConstant;
  config.mean = Eigen::Vector3d(5.0, -1.0, 0.2);
  auto model = MakeWindModel(config, 3);
  for (int k = 0; k < 100; ++k) {
    const WindSample s =
        model->Step(0.01 * k, 0.01, Eigen::Vector3d(k, 0, 2), Eigen::Vector3d(3, 0, 0));
    EXPECT_EQ(s.v_air_W, config.mean);
    EXPECT_EQ(s.turbulence_W, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.force_W, Eigen::Vector3d::Zero());
  }
  config.model = WindModelKind::kNone;
  model = MakeWindModel(config, 3);
  EXPECT_EQ(model->Step(1.0, 0.01, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).v_air_W,
            Eigen::Vector3d::Zero());
  // A negative step is a programmer error: QUADLOOP_CHECK aborts with its place and condition.
  EXPECT_DEATH(model->Step(1.0, -0.01, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
               "internal error at .*wind.cc:[0-9]+: check .* failed: WindModel::Step needs");
}

TEST(ForceDisturbance, ConstantPlusGaussMarkov) {
  WindConfig config;  // model none: the force is independent of the air velocity
  config.force_constant_N = Eigen::Vector3d(0.5, 0.0, -0.2);
  config.force_sigma_N = 0.3;
  config.force_tau_s = 0.2;
  auto model = MakeWindModel(config, 11);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  const long steps = 200000;
  for (long k = 0; k < steps; ++k) {
    const Eigen::Vector3d f =
        model->Step(k * 0.01, 0.01, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).force_W -
        config.force_constant_N;
    sum += f;
    sum2 += f.cwiseAbs2();
  }
  const Eigen::Vector3d sigma = (sum2 / steps).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sum[i] / steps, 0.0, 0.02);
    EXPECT_NEAR(sigma[i] / 0.3, 1.0, 0.05);
  }
  EXPECT_NEAR(MaxDisturbanceForceBound(config),
              config.force_constant_N.norm() + 3.0 * std::sqrt(3.0) * 0.3, 1e-12);
}

// ---------- Validate ----------

void ExpectInvalid(const WindConfig& config, const std::string& message) {
  try {
    config.Validate();
    ADD_FAILURE() << "no error, expected " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(WindConfig, ValidateReportsKeyValueAndAllowed) {
  WindConfig ok;
  EXPECT_NO_THROW(ok.Validate());
  GustConfig g;
  ok.gusts = {g};
  EXPECT_NO_THROW(ok.Validate());

  WindConfig c = ok;
  // A name outside the tables is refused where text becomes an enumerator (the YAML reader
  // uses the same tables), a value outside them (a cast) by Validate.
  try {
    config::ParseChoice<WindModelKind>("model", "breeze");
    ADD_FAILURE() << "breeze parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "model: breeze: allowed none | constant | gusts | dryden | dryden_field");
  }
  c.model = static_cast<WindModelKind>(17);
  ExpectInvalid(c, "model: 17: allowed none | constant | gusts | dryden | dryden_field");
  EXPECT_THROW(MakeWindModel(c, 0), std::invalid_argument);
  c = ok;
  try {
    config::ParseChoice<WindPreset>("preset", "extreme");
    ADD_FAILURE() << "extreme parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "preset: extreme: allowed light_air | light_breeze | gentle_breeze | "
                 "moderate_breeze | fresh_breeze | mil_light_15kt | mil_moderate_30kt | "
                 "mil_severe_45kt");
  }
  c.preset = static_cast<WindPreset>(17);
  ExpectInvalid(c,
                "preset: 17: allowed light_air | light_breeze | gentle_breeze | moderate_breeze | "
                "fresh_breeze | mil_light_15kt | mil_moderate_30kt | mil_severe_45kt");
  EXPECT_THROW(PresetW20Mps(c.preset), std::invalid_argument);
  c = ok;
  c.gusts.push_back(g);
  c.gusts[1].duration_s = -1.0;
  ExpectInvalid(c, "gusts[1].duration_s: -1: allowed > 0");
  c.gusts[1].duration_s = 0.0;
  ExpectInvalid(c, "gusts[1].duration_s: 0: allowed > 0");
  c = ok;
  c.gusts[0].start_s = -2.0;
  ExpectInvalid(c, "gusts[0].start_s: -2: allowed >= 0");
  c = ok;
  c.w20_mps = -3.0;
  ExpectInvalid(c, "w20_mps: -3: allowed >= 0 (0: use the preset)");
  c = ok;
  c.sigma_override = Eigen::Vector3d(1.0, -1.0, 0.0);
  ExpectInvalid(c, "sigma_override: [1, -1, 0]: allowed each >= 0 (all 0: use the formula)");
  c = ok;
  c.airspeed_min_mps = 0.0;
  ExpectInvalid(c, "airspeed_min_mps: 0: allowed > 0");
  c = ok;
  c.altitude_m = -1.0;
  ExpectInvalid(c, "altitude_m: -1: allowed >= 0 (0: the vehicle's altitude)");
  c = ok;
  c.force_sigma_N = -0.1;
  ExpectInvalid(c, "force_sigma_N: -0.1: allowed >= 0");
  c = ok;
  c.force_tau_s = 0.0;
  ExpectInvalid(c, "force_tau_s: 0: allowed > 0");
  c = ok;
  c.mean = Eigen::Vector3d(NAN, 0.0, 0.0);
  ExpectInvalid(c, "mean: [nan, 0, 0]: allowed finite");
}

// Serialize lists the user-facing keys in order.
struct KeyRecorder {
  std::vector<std::string> keys;
  template <typename T>
  void Visit(const char* key, T*, const config::Param& = {}) {
    keys.emplace_back(key);
  }
};

TEST(WindConfig, SerializeKeys) {
  WindConfig c;
  KeyRecorder r;
  c.Serialize(&r);
  const std::vector<std::string> expected = {"model",
                                             "mean",
                                             "mean_profile",
                                             "direction_deg",
                                             "roughness_length_m",
                                             "gusts",
                                             "preset",
                                             "w20_mps",
                                             "sigma_override",
                                             "altitude_m",
                                             "airspeed_min_mps",
                                             "force_constant_N",
                                             "force_sigma_N",
                                             "force_tau_s",
                                             "field_points_per_scale",
                                             "field_margin_scales"};
  EXPECT_EQ(r.keys, expected);
  GustConfig g;
  KeyRecorder rg;
  g.Serialize(&rg);
  EXPECT_EQ(rg.keys, (std::vector<std::string>{"start_s", "duration_s", "amplitude"}));
}

}  // namespace
}  // namespace quadloop::sim
