#include "sim/core/dryden_field.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sim/core/seed.h"
#include "sim/core/simulator.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

using Form = DrydenShapingFilter::Form;

Form FormOf(int c) { return c == 0 ? Form::kLongitudinal : Form::kTransverse; }

// ---------- The spectrum and the component correlations ----------

// E(k) integrates to 3/2 (sigma = 1) and its longitudinal correlation
// f(r) = 2 int E(k) [sin(kr)/(kr)^3 - cos(kr)/(kr)^2] dk is e^{-r/L} (Batchelor 1953, eq. 3.4.16).
TEST(DrydenField, EnergySpectrumGivesTheVarianceAndTheExponentialCorrelation) {
  const double L = 2.5;
  const double k_max = 4000.0 / L, dk = 0.002 / L;  // tail beyond k_max: (8/pi)/(L k_max) ~ 6e-4
  double total = 0.0;
  double f[3] = {0.0, 0.0, 0.0};
  const double r[3] = {0.25 * L, 0.5 * L, L};
  for (double k = 0.5 * dk; k < k_max; k += dk) {
    const double e = DrydenEnergySpectrum(k, L) * dk;
    total += e;
    for (int i = 0; i < 3; ++i) {
      const double x = k * r[i];
      f[i] += 2.0 * e * (std::sin(x) / (x * x * x) - std::cos(x) / (x * x));
    }
  }
  const double tail =
      8.0 / (3.14159265358979 * L * k_max);  // int_{k_max}^inf of E ~ (8/pi)/(L k)^2
  EXPECT_NEAR(total + tail, 1.5, 2e-5);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], std::exp(-r[i] / L), 1e-4) << "r " << r[i];
}

// R_ii along its own axis is e^{-x}; across it (1 - x/2) e^{-x}: the dryden filters' forms.
TEST(DrydenField, ComponentCorrelationIsTheDrydenFormAlongAndAcrossItsAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 0.5).normalized();
  const Eigen::Vector3d across = axis.cross(Eigen::Vector3d::UnitZ()).normalized();
  const double L = 3.0;
  for (double x : {0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0}) {
    EXPECT_NEAR(DrydenComponentCorrelation(x * L * axis, axis, L),
                DrydenShapingFilter::Autocorrelation(Form::kLongitudinal, x), 1e-14);
    EXPECT_NEAR(DrydenComponentCorrelation(x * L * across, axis, L),
                DrydenShapingFilter::Autocorrelation(Form::kTransverse, x), 1e-14);
  }
}

// ---------- Grids ----------

TEST(DrydenField, GridCoversTheBoxPlusTheMarginAtItsSpacing) {
  const WindDomain box{{-1.5, -3.5, -0.5}, {41.5, 3.5, 6.0}, 1.5};
  for (double L : {3.048, 23.05}) {
    const FieldGrid g = MakeFieldGrid(box, L, 12.0, 4.0);
    EXPECT_DOUBLE_EQ(g.spacing_m, L / 12.0);
    EXPECT_EQ(g.origin_W, box.min_W);
    for (int a = 0; a < 3; ++a) {
      const double extent = box.max_W[a] - box.min_W[a];
      EXPECT_GE(g.period_m()[a], std::max(extent + 4.0 * L, kMinPeriodScales * L) - 1e-9);
      // Rounded up to a 2^a 3^b 5^c size, never by more than a few per cent here.
      EXPECT_LT(g.period_m()[a],
                1.08 * std::max(extent + 4.0 * L, kMinPeriodScales * L) + g.spacing_m);
      int m = g.n[a];
      for (int p : {2, 3, 5}) {
        while (m % p == 0) m /= p;
      }
      EXPECT_EQ(m, 1) << g.n[a];
    }
  }
  // A grid over the node limit is a user error naming the key.
  const WindDomain huge{{-500, -500, 0}, {500, 500, 100}, 1.5};
  try {
    MakeFieldGrid(huge, 3.048, 12.0, 4.0);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wind.field_points_per_scale: 12"), std::string::npos)
        << e.what();
  }
}

// ---------- Statistics over many independent fields ----------

// Test fields: short scale lengths (the statistics need many L per period, and the real
// L_u = 23 m would need a large box), the low-altitude ratio sigma_u = sigma_v > sigma_w and
// L_w < L_u, 8 points per L (node lags 2, 4, 8 h = 0.25, 0.5, 1 L) and a period of 8 L (images
// change a correlation by < 0.003).
constexpr double kPointsPerScale = 8.0;
constexpr double kMargin = 8.0;
constexpr int kFields = 80;

DrydenParameters TestParameters() {
  DrydenParameters p;
  p.altitude_m = 3.048;
  p.sigma_mps = Eigen::Vector3d(1.5, 1.5, 0.9);
  p.scale_length_m = Eigen::Vector3d(4.0, 4.0, 2.0);
  return p;
}

const std::vector<DrydenField>& FieldsAlongX() {
  static const std::vector<DrydenField>* fields = [] {
    auto* v = new std::vector<DrydenField>();
    const Eigen::Matrix3d axes = TurbulenceAxes_W(Eigen::Vector3d(5.0, 0.0, 0.0));
    for (int s = 0; s < kFields; ++s) {
      v->emplace_back(TestParameters(), axes, WindDomain{{0, 0, 0}, {0, 0, 0}, 3.0},
                      kPointsPerScale, kMargin, DeriveSeed(1000, s));
    }
    return v;
  }();
  return *fields;
}

struct MeanAndError {
  double mean = 0.0;
  double standard_error = 0.0;
};
MeanAndError Summarise(const std::vector<double>& x) {
  MeanAndError m;
  for (double v : x) m.mean += v;
  m.mean /= x.size();
  double ss = 0.0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.standard_error = std::sqrt(ss / (x.size() - 1) / x.size());
  return m;
}

// Node sigma per component within 5 % of the model, and the correlation along the mean wind at
// 0.25, 0.5 and 1 L against the Dryden forms (u longitudinal, v and w transverse). Each field's
// estimate averages all its nodes; the spread over the 40 fields gives the standard error, and
// the test first checks that it is small enough for the tolerance to mean something: sigma within
// 5 % <=> variance within ~10 %, asserted at a standard error < 2 % (5 standard errors); the
// correlations within 0.03 at a standard error < 0.008 (about 4 standard errors; 40 fields gave
// 0.011 for u, hence 80), the periodic images' bias being < 0.003.
TEST(DrydenField, NodeSigmaAndCorrelationAlongTheMeanWindMatchTheModel) {
  const std::vector<DrydenField>& fields = FieldsAlongX();
  const DrydenParameters p = TestParameters();
  for (int c = 0; c < 3; ++c) {
    const FieldGrid& g = fields[0].grid(c);
    ASSERT_NEAR(g.spacing_m, p.scale_length_m[c] / kPointsPerScale, 1e-12);
    const int lags[3] = {2, 4, 8};
    std::vector<double> variance;
    std::vector<std::vector<double>> correlation(3);
    for (const DrydenField& f : fields) {
      const std::vector<float>& x = f.values(c);
      double sum0 = 0.0, sum[3] = {0.0, 0.0, 0.0};
      const int nx = g.n.x();
      for (std::size_t row = 0; row < g.size(); row += nx) {
        for (int i = 0; i < nx; ++i) {
          const double xi = x[row + i];
          sum0 += xi * xi;
          for (int l = 0; l < 3; ++l) sum[l] += xi * x[row + (i + lags[l]) % nx];
        }
      }
      const double s2 = p.sigma_mps[c] * p.sigma_mps[c] * g.size();
      variance.push_back(sum0 / s2);
      for (int l = 0; l < 3; ++l) correlation[l].push_back(sum[l] / s2);
    }
    const MeanAndError v = Summarise(variance);
    std::printf(
        "component %d: sigma / model %.4f (variance s.e. %.4f), correction %.4f, clipped %.1e\n", c,
        std::sqrt(v.mean), v.standard_error, fields[0].variance_correction(c),
        fields[0].clipped_fraction(c));
    ASSERT_LT(v.standard_error, 0.02);
    EXPECT_NEAR(std::sqrt(v.mean), 1.0, 0.05) << "component " << c;
    EXPECT_NEAR(fields[0].variance_correction(c), 1.0, 0.01) << "a period of 8 L";
    EXPECT_LT(fields[0].clipped_fraction(c), 1e-4);
    for (int l = 0; l < 3; ++l) {
      const double x = lags[l] / kPointsPerScale;
      const double model = DrydenShapingFilter::Autocorrelation(FormOf(c), x);
      const MeanAndError r = Summarise(correlation[l]);
      std::printf("  lag %.2f L: field %.4f (s.e. %.4f) model %.4f error %+.4f\n", x, r.mean,
                  r.standard_error, model, r.mean - model);
      ASSERT_LT(r.standard_error, 0.01);
      EXPECT_NEAR(r.mean, model, 0.03) << "component " << c << " lag " << x << " L";
    }
  }
}

// Exact covariance over sigma^2 of the trilinear interpolant between p and q (node covariance
// R_ii; p = q: its variance): what a probe should see off the nodes.
double InterpolatedCovarianceFactor(const FieldGrid& g, const Eigen::Vector3d& axis, double L,
                                    const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  Eigen::Vector3d tp, tq, base;
  for (int a = 0; a < 3; ++a) {
    const double xp = (p[a] - g.origin_W[a]) / g.spacing_m;
    const double xq = (q[a] - g.origin_W[a]) / g.spacing_m;
    tp[a] = xp - std::floor(xp);
    tq[a] = xq - std::floor(xq);
    base[a] = (std::floor(xp) - std::floor(xq)) * g.spacing_m;
  }
  double v = 0.0;
  for (int a = 0; a < 8; ++a) {
    for (int b = 0; b < 8; ++b) {
      double w = 1.0;
      Eigen::Vector3d d = base;
      for (int k = 0; k < 3; ++k) {
        const int ca = (a >> k) & 1, cb = (b >> k) & 1;
        w *= (ca ? tp[k] : 1 - tp[k]) * (cb ? tq[k] : 1 - tq[k]);
        d[k] += (ca - cb) * g.spacing_m;
      }
      v += w * DrydenComponentCorrelation(d, axis, L);
    }
  }
  return v;
}

// A probe moving at V = 5 m/s through the field along the mean wind sees the temporal Dryden
// autocorrelation R(tau) / sigma^2 at V tau = 0.25, 0.5, 1 L of each component, sampled by
// trilinear interpolation (8 probes per field on rows at different cell fractions in y and z, so
// every fraction is crossed). Each probe flies one period (the path would repeat after it). The
// correlation is taken relative to each field's own probe variance (a ratio estimator: the
// common-mode fluctuation of the large eddies cancels) and scaled by the interpolant's variance.
// Its variance is the interpolant's, predicted exactly from the node covariance (below 1: the
// sub-grid variance trilinear interpolation leaves out). Two checks per lag: the probe against the
// interpolant's exact covariance (statistics: within 0.04 at a standard error asserted below
// 0.012, >= 3.3 s.e.; u measured 0.003 / 0.007 / 0.012 at the three lags), and the interpolant
// against the Dryden form (the grid's resolution bias, deterministic: trilinear weights on
// transverse neighbours lower the covariance by ~ h^2 / (2 L tau V), 0.03 at 0.25 L and 8 points
// per L, a third of that at the default 12). The variance: within 0.06 of the interpolant's at a
// standard error below 0.025 (u measured 0.021: each field's large eddies make it noisy), which
// still tells the interpolant's ~0.89 from a variance rescaled to 1.
TEST(DrydenField, ProbeMovingThroughTheFieldSeesTheTemporalDrydenAutocorrelation) {
  const std::vector<DrydenField>& fields = FieldsAlongX();
  const DrydenParameters p = TestParameters();
  const double speed = 5.0, dt = 0.01;
  const Eigen::Vector3d mean(speed, 0.0, 0.0);
  const Eigen::Matrix3d axes = TurbulenceAxes_W(mean);
  for (int c = 0; c < 3; ++c) {
    const double L = p.scale_length_m[c];
    const FieldGrid& g = fields[0].grid(c);
    const int steps = static_cast<int>(std::lround(g.period_m().x() / (speed * dt)));
    const int lags[3] = {static_cast<int>(std::lround(0.25 * L / (speed * dt))),
                         static_cast<int>(std::lround(0.5 * L / (speed * dt))),
                         static_cast<int>(std::lround(L / (speed * dt)))};
    std::vector<double> variance, predicted;
    std::vector<std::vector<double>> correlation(3), predicted_lag(3);
    for (const DrydenField& f : fields) {
      double s0 = 0.0, s[3] = {0.0, 0.0, 0.0}, pred = 0.0, pred_lag[3] = {0.0, 0.0, 0.0};
      int pred_n = 0;
      for (int row = 0; row < 8; ++row) {
        const Eigen::Vector3d start(0.37 * g.spacing_m, (row + 0.13 * row) * g.period_m().y() / 8.0,
                                    (row + 0.29 * ((row * 3) % 8)) * g.period_m().z() / 8.0);
        std::vector<double> y(steps);
        for (int n = 0; n < steps; ++n) {
          const Eigen::Vector3d at = start - mean * (n * dt);  // Taylor: p - mean t
          y[n] = f.Sample(c, at) / p.sigma_mps[c];
          if (n % 8 == 0) {
            pred += InterpolatedCovarianceFactor(g, axes.col(c), L, at, at);
            for (int l = 0; l < 3; ++l) {
              pred_lag[l] +=
                  InterpolatedCovarianceFactor(g, axes.col(c), L, at, at - mean * (lags[l] * dt));
            }
            ++pred_n;
          }
        }
        for (int n = 0; n < steps; ++n) {
          s0 += y[n] * y[n];
          for (int l = 0; l < 3; ++l) s[l] += y[n] * y[(n + lags[l]) % steps];  // periodic path
        }
      }
      predicted.push_back(pred / pred_n);
      for (int l = 0; l < 3; ++l) predicted_lag[l].push_back(pred_lag[l] / pred_n);
      variance.push_back(s0 / (8.0 * steps));
      // Each field's correlation over its own variance (the fluctuation of the large eddies common
      // to all lags cancels), times the interpolant's predicted variance: R(tau) / sigma^2.
      for (int l = 0; l < 3; ++l) correlation[l].push_back(s[l] / s0 * predicted.back());
    }
    const MeanAndError v = Summarise(variance);
    const double expected_variance = Summarise(predicted).mean;
    std::printf("component %d: probe variance / sigma^2 %.4f (s.e. %.4f), interpolant %.4f\n", c,
                v.mean, v.standard_error, expected_variance);
    ASSERT_LT(v.standard_error, 0.025);
    EXPECT_NEAR(v.mean, expected_variance, 0.06);
    EXPECT_LT(expected_variance, 1.0);
    for (int l = 0; l < 3; ++l) {
      const double x = lags[l] * speed * dt / L;
      const double model = DrydenShapingFilter::Autocorrelation(FormOf(c), x);
      const double interpolant = Summarise(predicted_lag[l]).mean;
      const MeanAndError r = Summarise(correlation[l]);
      std::printf(
          "  V tau = %.2f L: probe %.4f (s.e. %.4f) interpolant %.4f model %.4f error "
          "%+.4f\n",
          x, r.mean, r.standard_error, interpolant, model, r.mean - model);
      ASSERT_LT(r.standard_error, 0.012);
      EXPECT_NEAR(r.mean, interpolant, 0.04) << "component " << c << " V tau " << x << " L";
      EXPECT_NEAR(interpolant, model, 0.035) << "component " << c << " V tau " << x << " L";
    }
  }
}

// ---------- Determinism ----------

bool SameNodes(const DrydenField& a, const DrydenField& b) {
  for (int c = 0; c < 3; ++c) {
    if (a.has(c) != b.has(c) || !(a.grid(c) == b.grid(c))) return false;
    const FieldGrid& g = a.grid(c);
    for (int k = 0; k < g.n.z(); ++k)
      for (int j = 0; j < g.n.y(); ++j)
        for (int i = 0; i < g.n.x(); ++i)
          if (a.Node(c, i, j, k) != b.Node(c, i, j, k)) return false;
  }
  return true;
}

// Same seed, same field (bit for bit), whether built alone, again, or by four threads at once
// (racing to fill the spectrum memo: fresh scale lengths make it cold); another seed, another
// field.
TEST(DrydenField, SameSeedSameFieldForAnyThreadCountOtherSeedOtherField) {
  DrydenParameters p = TestParameters();
  p.scale_length_m = Eigen::Vector3d(3.7, 3.7, 1.9);
  const Eigen::Matrix3d axes = TurbulenceAxes_W(Eigen::Vector3d(1.0, 2.0, 0.0));
  const WindDomain box{{0, 0, 0}, {3, 2, 1}, 3.0};
  std::vector<std::unique_ptr<DrydenField>> threaded(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back(
        [&, t] { threaded[t] = std::make_unique<DrydenField>(p, axes, box, 6.0, 4.0, 77); });
  }
  for (auto& t : threads) t.join();
  const DrydenField once(p, axes, box, 6.0, 4.0, 77);
  const DrydenField again(p, axes, box, 6.0, 4.0, 77);
  const DrydenField other(p, axes, box, 6.0, 4.0, 78);
  EXPECT_TRUE(SameNodes(once, again));
  for (const auto& f : threaded) EXPECT_TRUE(SameNodes(once, *f));
  EXPECT_FALSE(SameNodes(once, other));
  int differ = 0;
  for (int i = 0; i < 50; ++i) differ += once.Node(2, i, 0, 0) != other.Node(2, i, 0, 0);
  EXPECT_EQ(differ, 50);
}

// ---------- The wind model ----------

// dryden_field = the mean + gusts + force of the dryden model (same seed: same force) + the
// field at p - mean t, with the parameters at wind.altitude_m (else the domain's altitude).
TEST(DrydenField, WindModelSamplesTheAdvectedFieldOnTopOfMeanGustsAndForce) {
  WindConfig config;
  config.model = WindModelKind::kDrydenField;
  config.preset = WindPreset::kMilModerate;
  config.mean = Eigen::Vector3d(1.0, 2.0, 0.0);
  config.gusts.push_back(GustConfig{0.5, 2.0, Eigen::Vector3d(0.0, 0.0, 1.0)});
  config.force_sigma_N = 0.3;
  config.field_points_per_scale = 6.0;
  const WindDomain box{{0, 0, 0}, {5, 4, 3}, 1.5};
  const std::uint64_t seed = 11;
  std::unique_ptr<WindModel> model = MakeWindModel(config, seed, box);
  WindConfig dryden = config;
  dryden.model = WindModelKind::kDryden;
  std::unique_ptr<WindModel> reference = MakeWindModel(dryden, seed);
  const DrydenParameters params = DrydenLowAltitude(config, box.altitude_m);
  EXPECT_DOUBLE_EQ(params.altitude_m, 3.048);  // 1.5 m clamped to 10 ft
  const DrydenField field(params, TurbulenceAxes_W(config.mean), box, 6.0, 4.0,
                          DeriveSeed(seed, 0));
  const double dt = 0.001;
  double max_turbulence = 0.0;
  for (int n = 0; n < 3000; ++n) {
    const double t = n * dt;
    const Eigen::Vector3d p(1.0 + 0.5 * t, 2.0 - 0.3 * t, 1.5);
    const Eigen::Vector3d v(0.5, -0.3, 0.0);
    const WindSample s = model->Step(t, n ? dt : 0.0, p, v);
    const WindSample r = reference->Step(t, n ? dt : 0.0, p, v);
    const Eigen::Vector3d turbulence = field.Sample_W(p - config.mean * t);
    EXPECT_EQ(s.turbulence_W, turbulence);
    EXPECT_EQ(s.v_air_W, config.mean + GustVelocity_W(config.gusts, t) + turbulence);
    EXPECT_EQ(s.force_W, r.force_W);
    max_turbulence = std::max(max_turbulence, turbulence.norm());
  }
  EXPECT_GT(max_turbulence, 0.1);
  EXPECT_EQ(TurbulenceSigma(config, 1.5), params.sigma_mps);
  EXPECT_GT(MaxAirSpeedBound(config, 1.5),
            config.mean.norm() + 1.0 + 3.0 * params.sigma_mps.norm() - 1e-9);
}

// The corridor's field: grid sizes, memory and synthesis time (printed, not asserted: timing
// depends on the machine), cold and with the spectra memoised as in a Monte Carlo cell.
TEST(DrydenField, CorridorGridSizeAndCost) {
  const ScenarioConfig scenario = LoadScenario("config/default.yaml", {});
  const Simulator sim(scenario);
  WindConfig config = scenario.wind;
  config.model = WindModelKind::kDrydenField;
  config.preset = WindPreset::kMilModerate;
  config.mean = Eigen::Vector3d(0.0, 2.0, 0.0);
  const WindDomain box{sim.world().bounds_min, sim.world().bounds_max, sim.mission_start().z()};
  const DrydenParameters params = DrydenLowAltitude(config, box.altitude_m);
  double seconds[2];
  std::size_t bytes = 0;
  for (int run = 0; run < 2; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    const DrydenField field(params, TurbulenceAxes_W(config.mean), box,
                            config.field_points_per_scale, config.field_margin_scales, 100 + run);
    seconds[run] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bytes = field.bytes();
    if (run == 0) {
      for (int c = 0; c < 3; ++c) {
        const FieldGrid& g = field.grid(c);
        std::printf(
            "component %d: L %.2f m sigma %.2f m/s grid %d x %d x %d h %.3f m period "
            "%.1f x %.1f x %.1f m correction %.4f clipped %.1e mean interpolant "
            "variance %.3f\n",
            c, params.scale_length_m[c], params.sigma_mps[c], g.n.x(), g.n.y(), g.n.z(),
            g.spacing_m, g.period_m().x(), g.period_m().y(), g.period_m().z(),
            field.variance_correction(c), field.clipped_fraction(c),
            CellMeanVarianceFactor(g, field.axes_W().col(c), params.scale_length_m[c]));
        EXPECT_NEAR(field.variance_correction(c), 1.0, 0.03);
        EXPECT_LT(field.clipped_fraction(c), 1e-4);
      }
    }
  }
  std::printf(
      "corridor field: %.1f MB of nodes; synthesis %.3f s cold, %.3f s with the spectra "
      "memoised\n",
      bytes / 1e6, seconds[0], seconds[1]);
  EXPECT_LT(bytes, std::size_t{64} << 20);
}

// `quadloop run` of the default corridor with wind.model=dryden_field flies a finite flight.
TEST(DrydenField, ClosedLoopRunOfTheDefaultScenarioIsFinite) {
  const auto dir = test::TempDir("dryden_field_run");
  const test::CommandResult r = test::RunQuadloop(
      "run --config config/default.yaml --set wind.model=dryden_field --set "
      "wind.preset=mil_moderate_30kt"
      " --set 'wind.mean=[0,2,0]' --out '" +
      dir.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream log(dir / "log.csv");
  std::string line;
  ASSERT_TRUE(std::getline(log, line));
  int rows = 0;
  double max_air = 0.0;
  while (std::getline(log, line)) {
    std::stringstream fields(line);
    std::string cell;
    int column = 0;
    while (std::getline(fields, cell, ',')) {
      const double v = std::stod(cell);
      ASSERT_TRUE(std::isfinite(v)) << "row " << rows << " column " << column;
      if (column >= 26 && column <= 28) max_air = std::max(max_air, std::abs(v));
      ++column;
    }
    ++rows;
  }
  EXPECT_GT(rows, 100);
  EXPECT_GT(max_air, 2.5);  // the 2 m/s mean plus turbulence
  std::ifstream summary(dir / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_EQ(text.find("\"diverged\""), std::string::npos);
  EXPECT_NE(text.find("\"outcome\""), std::string::npos);
}

}  // namespace
}  // namespace quadloop::sim
