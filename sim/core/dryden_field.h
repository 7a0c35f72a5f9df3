// Frozen Dryden turbulence in space: `wind.model: dryden_field`.
//
// Taylor's hypothesis (G. I. Taylor, "The spectrum of turbulence", Proc. R. Soc. A 164, 1938):
// while a vehicle crosses an eddy the turbulence hardly evolves, so it is a spatial field carried
// by the mean wind. The air velocity at the vehicle is
//   v_air(t) = mean + gusts(t) + axes_W T(p_W - mean t),
// T the field in turbulence axes (u along the horizontal mean, v horizontal across, w up;
// TurbulenceAxes_W). One field per seed: every planner flown with that seed meets the same gust at
// the same place, whenever it gets there (common random numbers). A probe moving through the air
// at V sees T along its path: the temporal Dryden spectra of wind.h with V its airspeed. No
// airspeed floor is needed (wind.airspeed_min_mps is not used): a vehicle hovering in still air
// sees a constant turbulence, which is what frozen turbulence is. Gusts and the direct force
// disturbance are the dryden model's (same streams for the same seed).
//
// Spectra. Sigmas and scale lengths are DrydenLowAltitude(config, altitude) (MIL-F-8785C /
// MIL-HDBK-1797 low altitude) at one altitude for the whole field: wind.altitude_m when > 0,
// else WindDomain::altitude_m (the Simulator passes the mission start's altitude), clamped to
// [10, 1000] ft like the dryden model. Isotropic incompressible turbulence with longitudinal
// correlation f(r) = e^{-r/L} (von Karman & Howarth 1938; Batchelor, "The theory of homogeneous
// turbulence", 1953) has the energy spectrum
//   E(k) = (8/pi) sigma^2 L^5 k^4 / (1 + L^2 k^2)^3     (int_0^inf E dk = 3/2 sigma^2),
// the spectrum tensor Phi_ij = E / (4 pi k^4) (k^2 delta_ij - k_i k_j) and the correlation
// tensor R_ij(r) = sigma^2 [g delta_ij + (f - g) r_i r_j / r^2], g = f + r f'/2 = e^{-r/L}(1 -
// r/2L) (the MIL-HDBK-1797 Dryden form). The low-altitude model is not isotropic (L_w = h < L_u =
// L_v, sigma_w < sigma_u), so each component i is an independent scalar Gaussian field whose
// covariance is the diagonal entry of the isotropic tensor built with its own L_i and sigma_i:
//   R_ii(r) = sigma_i^2 e^{-r/L_i} (1 - (r^2 - r_i^2) / (2 L_i r)),   r_i = r . e_i,
// spectral density Phi_ii(k) = E_i(k) / (4 pi k^2) (1 - k_i^2 / k^2) >= 0, so R_ii is positive
// definite (a scalar field with covariance e^{-r/L}(1 - r/2L) in every direction would not be in
// 3-D). Along the mean wind u has e^{-r/L_u} and v, w have e^{-r/L}(1 - r/2L): at r = V tau these
// are exactly DrydenShapingFilter::Autocorrelation, and the off-diagonal R_ij vanish there, as in
// the temporal model's independent axes. Off that line the cross-correlations and the
// incompressibility of the isotropic tensor are left out.
//
// Synthesis: circulant embedding (C. R. Dietrich and G. N. Newsam, SIAM J. Sci. Comput. 18, 1997;
// A. T. A. Wood and G. Chan, J. Comput. Graph. Stat. 3, 1994). Component i lives on its own
// periodic grid, spacing h_i = L_i / wind.field_points_per_scale, period per axis = the box's
// extent + wind.field_margin_scales L_i, rounded up to 2^a 3^b 5^c nodes. The node covariance is
// the periodised C(d) = sum_m R_ii(d + m P) (images |m_a| <= 1, those closer than 15 L_i); its DFT
// lambda(k) is Phi_ii folded into the grid's band, aliasing included, so the nodes carry the
// model's covariance exactly (up to the periodic images, < 2 % of sigma^2 for two points of the
// box at margin 4), not the Nyquist-truncated spectrum's (which loses ~5 % of the energy at 12
// points per L and raises the correlations by as much after renormalising). The field is
// FFT(sqrt(lambda / N) zeta) with Hermitian unit normals zeta: real, and two components sharing a
// grid (u, v) come out of one complex FFT as its real and imaginary parts. Negative lambda from
// the image truncation (measured < 1e-5 of the total) are set to zero.
//
// Variance correction: a periodic grid's node variance is C(0) = sigma^2 + sum_{m != 0} R_ii(mP),
// not sigma^2: the box has no modes longer than its period and samples Phi_ii at discrete
// wavenumbers (Poisson summation), and the images of the negative lobe of g (Phi_ii(0) = 0, so
// int R_ii d^3r = 0) pull it below (0.98 sigma^2 for u at a period of 6 L_u). lambda is scaled
// by sigma_i^2 / mean(lambda), so each component's node variance is sigma_i^2 exactly and every
// correlation keeps its shape (it changes by that factor, a few per cent at most).
//
// Sampling: trilinear interpolation of float nodes, periodic wrap (the field repeats with the
// period; the mean wind carries it through the wrap). Interpolation keeps the covariance at lags
// >= h (to O((h/L)^2)) and drops the sub-grid variance: between nodes the variance is
// v(t) sigma^2, v averaged over a cell = CellMeanVarianceFactor, 0.915 at 12 points per L (0.935
// at 16): the Dryden spectrum is kept below about V / (4 h) and rolls off above. It is not
// rescaled per sample: that would restore the point variance but raise, by 1 / v, the
// low-frequency spectrum the closed loop responds to.
//
// Cost, corridor world (box 43 x 7 x 6.5 m), any W20 at the 10 ft clamp (L_u = L_v = 23.05 m,
// L_w = 3.05 m), 12 points per L, margin 4: u and v share a 72^3 grid (h 1.92 m, period 138 m),
// w has 225 x 80 x 75 nodes (h 0.254 m, period 57 x 20 x 19 m); 8.4 MB of float nodes, a
// transient 22 MB complex buffer, 8.4 MB per memoised spectrum. Synthesis 1.5-1.9 s the first
// time (the covariance's periodic images dominate), 0.32 s once the spectra are memoised (every
// further trial of a Monte Carlo cell: noise + one FFT per grid), measured on a shared 2-core
// machine at load ~6 (CorridorGridSizeAndCost prints it). Sampling: 3 trilinear lookups a step.
// The spectra are memoised process-wide (a pure function of grid, axes and L; mutex-guarded).
//
// Randomness: a NormalSource per grid, seeded from the wind seed only (DeriveSeed(seed, 0), the
// stream of the dryden model's turbulence, then the grid's first component), drawn in a fixed
// order, one thread: the same seed gives the same field for any thread count or load.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/core/wind.h"

namespace quadloop::sim {

/// Dryden energy spectrum E(k) / sigma^2 (1/(rad/m)) of longitudinal correlation e^{-r/L}.
double DrydenEnergySpectrum(double k_radpm, double scale_length_m);

/// R_ii(r) / sigma_i^2 of the component along unit `axis` (see above), r in m.
double DrydenComponentCorrelation(const Eigen::Vector3d& r_m, const Eigen::Vector3d& axis,
                                  double scale_length_m);

/// One component's periodic grid: node (i, j, k) at origin_W + h (i, j, k), index
/// (k n_y + j) n_x + i; the field repeats with period n h per axis.
struct FieldGrid {
  Eigen::Vector3i n{Eigen::Vector3i::Ones()};         // nodes per axis
  double spacing_m = 1.0;                             // h, m
  Eigen::Vector3d origin_W{Eigen::Vector3d::Zero()};  // node (0, 0, 0), world, m
  std::size_t size() const { return static_cast<std::size_t>(n.prod()); }
  Eigen::Vector3d period_m() const { return spacing_m * n.cast<double>(); }
  bool operator==(const FieldGrid& o) const {
    return n == o.n && spacing_m == o.spacing_m && origin_W == o.origin_W;
  }
};

/// The grid of a component of scale length L over `domain`'s box (see above). Throws
/// ConfigError naming wind.field_points_per_scale when it would exceed kMaxFieldNodes.
FieldGrid MakeFieldGrid(const WindDomain& domain, double scale_length_m, double points_per_scale,
                        double margin_scales);
constexpr std::size_t kMaxFieldNodes = std::size_t{1} << 23;
/// No period is shorter than this many scale lengths (see the variance correction above).
constexpr double kMinPeriodScales = 6.0;

/// Variance of the trilinear interpolant over sigma^2, averaged over a cell of `grid`, for a
/// field whose node covariance is R_ii (axis, L): what the vehicle sees between nodes.
double CellMeanVarianceFactor(const FieldGrid& grid, const Eigen::Vector3d& axis,
                              double scale_length_m);

/// One frozen turbulence field: components u, v, w (turbulence axes) on their grids.
class DrydenField {
 public:
  /// Synthesises the three components (a zero sigma gives a zero component, no grid). Throws
  /// ConfigError for a grid over kMaxFieldNodes.
  DrydenField(const DrydenParameters& params, const Eigen::Matrix3d& axes_W,
              const WindDomain& domain, double points_per_scale, double margin_scales,
              std::uint64_t seed);

  /// Component c (0 u, 1 v, 2 w), m/s, at position p (field frame = world at t = 0), trilinear.
  double Sample(int c, const Eigen::Vector3d& p_m) const;
  /// The turbulence vector at p in world axes, m/s (zero for a non-finite p).
  Eigen::Vector3d Sample_W(const Eigen::Vector3d& p_m) const;
  /// Node value of component c, m/s (indices wrap).
  double Node(int c, int i, int j, int k) const;

  bool has(int c) const { return !values_[c].empty(); }
  /// Node values of component c in grid index order (empty for a zero component).
  const std::vector<float>& values(int c) const { return values_[c]; }
  const FieldGrid& grid(int c) const { return grids_[c]; }
  /// sigma_c^2 / mean(lambda): the variance correction applied (1 for a zero component).
  double variance_correction(int c) const { return variance_correction_[c]; }
  /// Negative lambda set to zero, as a fraction of sum |lambda|.
  double clipped_fraction(int c) const { return clipped_fraction_[c]; }
  const Eigen::Matrix3d& axes_W() const { return axes_W_; }
  /// Bytes held by the node values.
  std::size_t bytes() const;

 private:
  void Synthesise(const std::vector<int>& components, std::uint64_t seed);

  DrydenParameters params_;
  Eigen::Matrix3d axes_W_;
  std::array<FieldGrid, 3> grids_;
  std::array<std::vector<float>, 3> values_;
  std::array<double, 3> variance_correction_{{1.0, 1.0, 1.0}};
  std::array<double, 3> clipped_fraction_{{0.0, 0.0, 0.0}};
};

/// The dryden_field WindModel: mean + gusts + force disturbance as the dryden model (same seed
/// streams), turbulence sampled from one DrydenField at p_W - mean t. config must be valid.
std::unique_ptr<WindModel> MakeDrydenFieldWindModel(const WindConfig& config, std::uint64_t seed,
                                                    const WindDomain& domain);

}  // namespace quadloop::sim
