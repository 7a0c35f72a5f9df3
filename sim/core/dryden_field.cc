#include "sim/core/dryden_field.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <deque>
#include <mutex>
#include <string>
#include <unsupported/Eigen/FFT>
#include <utility>

#include "config/check.h"
#include "config/param.h"
#include "sim/core/seed.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Images farther than this many scale lengths are left out of the periodised covariance:
// |R_ii| <= e^{-x} (1 + x/2) < 5e-5 there.
constexpr double kImageReachScales = 12.0;

using Complex = std::complex<double>;

// Smallest n' >= n whose prime factors are 2, 3, 5 (fast FFT sizes).
int SmoothSize(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int p : {2, 3, 5}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

// Signed lag of index j on a periodic axis of n nodes: j for j <= n/2, j - n above.
int SignedIndex(int j, int n) { return j <= n / 2 ? j : j - n; }

// In-place forward 3-D DFT (unscaled, e^{-i}) of a (k n_y + j) n_x + i array, axis by axis.
void Fft3d(std::vector<Complex>* a, const Eigen::Vector3i& n) {
  Eigen::FFT<double> fft;
  const int nx = n.x(), ny = n.y(), nz = n.z();
  std::vector<Complex> in, out;
  auto axis = [&](int len, std::size_t stride, auto&& starts) {
    in.resize(len);
    out.resize(len);
    starts([&](std::size_t base) {
      for (int q = 0; q < len; ++q) in[q] = (*a)[base + q * stride];
      fft.fwd(out.data(), in.data(), len);
      for (int q = 0; q < len; ++q) (*a)[base + q * stride] = out[q];
    });
  };
  if (nx > 1) {
    axis(nx, 1, [&](auto&& f) {
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) f((static_cast<std::size_t>(k) * ny + j) * nx);
    });
  }
  if (ny > 1) {
    axis(ny, nx, [&](auto&& f) {
      for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i) f(static_cast<std::size_t>(k) * ny * nx + i);
    });
  }
  if (nz > 1) {
    axis(nz, static_cast<std::size_t>(nx) * ny, [&](auto&& f) {
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) f(static_cast<std::size_t>(j) * nx + i);
    });
  }
}

// Periodic image offsets (in periods) of lag index j that lie within reach (see above).
std::vector<int> ImageOffsets(int j, int n, double h, double reach) {
  std::vector<int> m;
  const double d = SignedIndex(j, n) * h;
  const double period = n * h;
  for (int o = -1; o <= 1; ++o) {
    if (o == 0 || std::abs(d + o * period) < reach) m.push_back(o);
  }
  return m;
}

// Wrapped cell coordinate: x in node units -> (node index in [0, n), fraction in [0, 1)).
void WrapCoordinate(double x, int n, int* i, double* t) {
  double w = std::fmod(x, static_cast<double>(n));
  if (w < 0.0) w += n;
  double f = std::floor(w);
  *t = w - f;
  int k = static_cast<int>(f);
  if (k >= n) k -= n;  // w rounded up to n
  *i = k;
}

std::string BoxText(const WindDomain& d) {
  return config::FormatValue(d.min_W) + " .. " + config::FormatValue(d.max_W);
}

// Mean + gusts + force of the dryden model, turbulence from the frozen field.
class DrydenFieldWindModel final : public WindModel {
 public:
  DrydenFieldWindModel(const WindConfig& config, std::uint64_t seed, const WindDomain& domain)
      : mean_W_(MeanWind_W(config, domain.altitude_m)),
        base_(MakeWindModel(WithoutTurbulence(config, mean_W_), seed)),
        field_(DrydenLowAltitude(config, domain.altitude_m), TurbulenceAxes_W(mean_W_), domain,
               config.field_points_per_scale, config.field_margin_scales, DeriveSeed(seed, 0)) {}

  WindSample Step(double t_s, double dt_s, const Eigen::Vector3d& p_W,
                  const Eigen::Vector3d& v_W) override {
    WindSample out = base_->Step(t_s, dt_s, p_W, v_W);  // checks t and dt
    // Taylor: the field moves with the mean wind; the vehicle at p_W meets the air that was at
    // p_W - mean t when the field was laid down.
    out.turbulence_W = field_.Sample_W(p_W - mean_W_ * t_s);
    out.v_air_W += out.turbulence_W;
    return out;
  }

 private:
  // The mean (the profile's at the field's altitude, or `mean`) as given + gusts; the force
  // applies whatever the model. One mean for the whole flight: the field is advected by it.
  static WindConfig WithoutTurbulence(WindConfig config, const Eigen::Vector3d& mean_W) {
    config.model = WindModelKind::kGusts;
    config.mean = mean_W;
    return config;
  }

  Eigen::Vector3d mean_W_;
  std::unique_ptr<WindModel> base_;
  DrydenField field_;
};

}  // namespace

double DrydenEnergySpectrum(double k_radpm, double scale_length_m) {
  const double x2 = k_radpm * k_radpm * scale_length_m * scale_length_m;
  return 8.0 / kPi * scale_length_m * x2 * x2 / std::pow(1.0 + x2, 3);
}

double DrydenComponentCorrelation(const Eigen::Vector3d& r_m, const Eigen::Vector3d& axis,
                                  double scale_length_m) {
  const double r2 = r_m.squaredNorm();
  if (r2 == 0.0) return 1.0;
  const double r = std::sqrt(r2);
  const double ri = r_m.dot(axis);
  return std::exp(-r / scale_length_m) * (1.0 - (r2 - ri * ri) / (2.0 * scale_length_m * r));
}

FieldGrid MakeFieldGrid(const WindDomain& domain, double scale_length_m, double points_per_scale,
                        double margin_scales) {
  QUADLOOP_CHECK(scale_length_m > 0.0 && points_per_scale > 0.0 && margin_scales >= 0.0,
                 "MakeFieldGrid needs L > 0, points per scale > 0, margin >= 0");
  FieldGrid g;
  g.spacing_m = scale_length_m / points_per_scale;
  g.origin_W = domain.min_W;
  const Eigen::Vector3d extent = (domain.max_W - domain.min_W).cwiseMax(0.0);
  double nodes = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double period =
        std::max(extent[a] + margin_scales * scale_length_m, kMinPeriodScales * scale_length_m);
    const double need = std::ceil(period / g.spacing_m - 1e-9);
    nodes *= need;
    if (nodes > static_cast<double>(kMaxFieldNodes)) break;
    g.n[a] = SmoothSize(static_cast<int>(need));
  }
  if (nodes > static_cast<double>(kMaxFieldNodes) ||
      g.size() > static_cast<std::size_t>(kMaxFieldNodes)) {
    throw ConfigError(config::BadValueMessage(
        "wind.field_points_per_scale", config::FormatValue(points_per_scale),
        "a value giving at most " + std::to_string(kMaxFieldNodes) +
            " nodes per component (lower it or wind.field_margin_scales)",
        "the dryden_field grid of scale length " + config::FormatValue(scale_length_m) +
            " m over the world box " + BoxText(domain) + " would have too many nodes"));
  }
  return g;
}

double CellMeanVarianceFactor(const FieldGrid& grid, const Eigen::Vector3d& axis,
                              double scale_length_m) {
  // Var = sum_ab E[w_a w_b] R(x_a - x_b); per axis E[(1-t)^2] = E[t^2] = 1/3, E[t (1-t)] = 1/6.
  double v = 0.0;
  for (int a = 0; a < 8; ++a) {
    for (int b = 0; b < 8; ++b) {
      double w = 1.0;
      Eigen::Vector3d d;
      for (int q = 0; q < 3; ++q) {
        const int ca = (a >> q) & 1, cb = (b >> q) & 1;
        w *= ca == cb ? 1.0 / 3.0 : 1.0 / 6.0;
        d[q] = (ca - cb) * grid.spacing_m;
      }
      v += w * DrydenComponentCorrelation(d, axis, scale_length_m);
    }
  }
  return v;
}

DrydenField::DrydenField(const DrydenParameters& params, const Eigen::Matrix3d& axes_W,
                         const WindDomain& domain, double points_per_scale, double margin_scales,
                         std::uint64_t seed)
    : params_(params), axes_W_(axes_W) {
  std::vector<int> active;
  for (int c = 0; c < 3; ++c) {
    if (params_.sigma_mps[c] <= 0.0) continue;
    grids_[c] = MakeFieldGrid(domain, params_.scale_length_m[c], points_per_scale, margin_scales);
    active.push_back(c);
  }
  // Components on equal grids share one FFT (real and imaginary parts), two at a time.
  std::vector<bool> done(3, false);
  for (int c : active) {
    if (done[c]) continue;
    std::vector<int> job{c};
    for (int d : active) {
      if (d > c && !done[d] && grids_[d] == grids_[c]) {
        job.push_back(d);
        break;
      }
    }
    for (int d : job) done[d] = true;
    Synthesise(job, DeriveSeed(seed, static_cast<std::uint64_t>(c)));
  }
}

namespace {

// Normalised amplitudes sqrt(lambda / sum lambda) of one grid's components (a, and b when
// paired), with the variance correction and clipped fraction of each. Depends on the grid, the
// axes and the scale lengths only (not on sigma or the seed).
struct FieldSpectrum {
  std::vector<float> amplitude[2];
  double variance_correction[2] = {1.0, 1.0};
  double clipped_fraction[2] = {0.0, 0.0};
};

struct SpectrumKey {
  FieldGrid grid;
  bool pair = false;
  Eigen::Vector3d axis[2];
  double scale_length[2] = {0.0, 0.0};
  bool operator==(const SpectrumKey& o) const {
    return grid == o.grid && pair == o.pair && axis[0] == o.axis[0] && axis[1] == o.axis[1] &&
           scale_length[0] == o.scale_length[0] && scale_length[1] == o.scale_length[1];
  }
};

std::shared_ptr<const FieldSpectrum> ComputeSpectrum(const SpectrumKey& key) {
  const FieldGrid& g = key.grid;
  const int nx = g.n.x(), ny = g.n.y(), nz = g.n.z();
  const std::size_t total = g.size();
  const double h = g.spacing_m;
  const Eigen::Vector3d period = g.period_m();
  const int parts = key.pair ? 2 : 1;

  // 1. The periodised covariance C(d) / sigma^2 at every lag (real: a, imaginary: b). C is even,
  // so each mirrored lag is copied.
  const double reach = kImageReachScales * std::max(key.scale_length[0], key.scale_length[1]);
  std::vector<std::vector<int>> images_x(nx), images_y(ny), images_z(nz);
  for (int i = 0; i < nx; ++i) images_x[i] = ImageOffsets(i, nx, h, reach);
  for (int j = 0; j < ny; ++j) images_y[j] = ImageOffsets(j, ny, h, reach);
  for (int k = 0; k < nz; ++k) images_z[k] = ImageOffsets(k, nz, h, reach);
  std::vector<Complex> buffer(total);
  for (int k = 0; k < nz; ++k) {
    const int kn = (nz - k) % nz;
    for (int j = 0; j < ny; ++j) {
      const int jn = (ny - j) % ny;
      for (int i = 0; i < nx; ++i) {
        const std::size_t q = (static_cast<std::size_t>(k) * ny + j) * nx + i;
        const std::size_t qn = (static_cast<std::size_t>(kn) * ny + jn) * nx + (nx - i) % nx;
        if (qn < q) {
          buffer[q] = buffer[qn];
          continue;
        }
        const Eigen::Vector3d d(SignedIndex(i, nx) * h, SignedIndex(j, ny) * h,
                                SignedIndex(k, nz) * h);
        double sum[2] = {0.0, 0.0};
        for (int mz : images_z[k]) {
          for (int my : images_y[j]) {
            for (int mx : images_x[i]) {
              const Eigen::Vector3d r = d + Eigen::Vector3d(mx, my, mz).cwiseProduct(period);
              for (int s = 0; s < parts; ++s) {
                sum[s] += DrydenComponentCorrelation(r, key.axis[s], key.scale_length[s]);
              }
            }
          }
        }
        buffer[q] = Complex(sum[0], sum[1]);
      }
    }
  }

  // 2. Eigenvalues lambda = DFT(C) (real, even); clip the negative ones; the node variance of
  // the periodic field is mean(lambda) (its C(0)): the variance correction is its inverse.
  Fft3d(&buffer, g.n);
  auto out = std::make_shared<FieldSpectrum>();
  for (int s = 0; s < parts; ++s) {
    double sum_pos = 0.0, sum_neg = 0.0;
    for (const Complex& z : buffer) {
      const double v = s == 0 ? z.real() : z.imag();
      (v < 0.0 ? sum_neg : sum_pos) += std::abs(v);
    }
    QUADLOOP_CHECK(sum_pos > 0.0, "dryden_field: a covariance with no positive eigenvalue");
    out->variance_correction[s] = static_cast<double>(total) / sum_pos;
    out->clipped_fraction[s] = sum_neg / (sum_pos + sum_neg);
    std::vector<float>& amp = out->amplitude[s];
    amp.resize(total);
    for (std::size_t q = 0; q < total; ++q) {
      const double v = s == 0 ? buffer[q].real() : buffer[q].imag();
      amp[q] = static_cast<float>(std::sqrt(std::max(v, 0.0) / sum_pos));
    }
  }
  return out;
}

// A memo of ComputeSpectrum, a pure function: Monte Carlo trials of one cell (same world, wind
// parameters and grid; any seed) share it. Guarded by a mutex; results never depend on which
// thread filled it. Holds the last few spectra only.
std::shared_ptr<const FieldSpectrum> CachedSpectrum(const SpectrumKey& key) {
  constexpr std::size_t kEntries = 4;
  static std::mutex mutex;
  static std::deque<std::pair<SpectrumKey, std::shared_ptr<const FieldSpectrum>>> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& e : cache) {
      if (e.first == key) return e.second;
    }
  }
  std::shared_ptr<const FieldSpectrum> spectrum = ComputeSpectrum(key);
  std::lock_guard<std::mutex> lock(mutex);
  cache.emplace_back(key, spectrum);
  if (cache.size() > kEntries) cache.pop_front();
  return spectrum;
}

}  // namespace

void DrydenField::Synthesise(const std::vector<int>& components, std::uint64_t seed) {
  const FieldGrid& g = grids_[components[0]];
  const int nx = g.n.x(), ny = g.n.y(), nz = g.n.z();
  const std::size_t total = g.size();
  const bool pair = components.size() == 2;
  SpectrumKey key;
  key.grid = g;
  key.pair = pair;
  for (std::size_t s = 0; s < components.size(); ++s) {
    key.axis[s] = axes_W_.col(components[s]);
    key.scale_length[s] = params_.scale_length_m[components[s]];
  }
  const std::shared_ptr<const FieldSpectrum> spectrum = CachedSpectrum(key);
  double sigma[2] = {0.0, 0.0};
  for (std::size_t s = 0; s < components.size(); ++s) {
    const int c = components[s];
    sigma[s] = params_.sigma_mps[c];
    variance_correction_[c] = spectrum->variance_correction[s];
    clipped_fraction_[c] = spectrum->clipped_fraction[s];
  }
  std::vector<Complex> buffer(total);

  // 3. Hermitian unit normals zeta times the amplitudes, in a fixed order, then one DFT: the
  // real part is component a, the imaginary part component b.
  NormalSource noise(seed);
  const double inv_sqrt2 = 1.0 / std::sqrt(2.0);
  for (int k = 0; k < nz; ++k) {
    const int kn = (nz - k) % nz;
    for (int j = 0; j < ny; ++j) {
      const int jn = (ny - j) % ny;
      for (int i = 0; i < nx; ++i) {
        const int in = (nx - i) % nx;
        const std::size_t q = (static_cast<std::size_t>(k) * ny + j) * nx + i;
        const std::size_t qn = (static_cast<std::size_t>(kn) * ny + jn) * nx + in;
        if (qn < q) continue;  // set with its mirror
        const double sa = sigma[0] * spectrum->amplitude[0][q];
        const double sb = pair ? sigma[1] * spectrum->amplitude[1][q] : 0.0;
        if (qn == q) {
          const double za = noise.Next();
          const double zb = pair ? noise.Next() : 0.0;
          buffer[q] = Complex(sa * za, sb * zb);
          continue;
        }
        const double a_re = noise.Next() * inv_sqrt2, a_im = noise.Next() * inv_sqrt2;
        double b_re = 0.0, b_im = 0.0;
        if (pair) {
          b_re = noise.Next() * inv_sqrt2;
          b_im = noise.Next() * inv_sqrt2;
        }
        // Y_q = sa zeta_a + i sb zeta_b, Y_qn = sa conj(zeta_a) + i sb conj(zeta_b).
        buffer[q] = Complex(sa * a_re - sb * b_im, sa * a_im + sb * b_re);
        buffer[qn] = Complex(sa * a_re + sb * b_im, -sa * a_im + sb * b_re);
      }
    }
  }
  Fft3d(&buffer, g.n);
  for (int s = 0; s < (pair ? 2 : 1); ++s) {
    std::vector<float>& v = values_[components[s]];
    v.resize(total);
    for (std::size_t q = 0; q < total; ++q) {
      v[q] = static_cast<float>(s == 0 ? buffer[q].real() : buffer[q].imag());
    }
  }
}

double DrydenField::Node(int c, int i, int j, int k) const {
  if (!has(c)) return 0.0;
  const FieldGrid& g = grids_[c];
  auto wrap = [](int x, int n) { return ((x % n) + n) % n; };
  const std::size_t q =
      (static_cast<std::size_t>(wrap(k, g.n.z())) * g.n.y() + wrap(j, g.n.y())) * g.n.x() +
      wrap(i, g.n.x());
  return values_[c][q];
}

double DrydenField::Sample(int c, const Eigen::Vector3d& p_m) const {
  if (!has(c)) return 0.0;
  const FieldGrid& g = grids_[c];
  const std::vector<float>& v = values_[c];
  int i0[3], i1[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    WrapCoordinate((p_m[a] - g.origin_W[a]) / g.spacing_m, g.n[a], &i0[a], &t[a]);
    i1[a] = i0[a] + 1 == g.n[a] ? 0 : i0[a] + 1;
  }
  const std::size_t nx = g.n.x(), nxy = nx * g.n.y();
  auto at = [&](int i, int j, int k) { return static_cast<double>(v[k * nxy + j * nx + i]); };
  const double c00 = at(i0[0], i0[1], i0[2]) * (1 - t[0]) + at(i1[0], i0[1], i0[2]) * t[0];
  const double c10 = at(i0[0], i1[1], i0[2]) * (1 - t[0]) + at(i1[0], i1[1], i0[2]) * t[0];
  const double c01 = at(i0[0], i0[1], i1[2]) * (1 - t[0]) + at(i1[0], i0[1], i1[2]) * t[0];
  const double c11 = at(i0[0], i1[1], i1[2]) * (1 - t[0]) + at(i1[0], i1[1], i1[2]) * t[0];
  const double c0 = c00 * (1 - t[1]) + c10 * t[1];
  const double c1 = c01 * (1 - t[1]) + c11 * t[1];
  return c0 * (1 - t[2]) + c1 * t[2];
}

Eigen::Vector3d DrydenField::Sample_W(const Eigen::Vector3d& p_m) const {
  if (!p_m.allFinite()) return Eigen::Vector3d::Zero();
  return axes_W_ * Eigen::Vector3d(Sample(0, p_m), Sample(1, p_m), Sample(2, p_m));
}

std::size_t DrydenField::bytes() const {
  std::size_t b = 0;
  for (const auto& v : values_) b += v.size() * sizeof(float);
  return b;
}

std::unique_ptr<WindModel> MakeDrydenFieldWindModel(const WindConfig& config, std::uint64_t seed,
                                                    const WindDomain& domain) {
  config.Validate();
  return std::make_unique<DrydenFieldWindModel>(config, seed, domain);
}

}  // namespace quadloop::sim
