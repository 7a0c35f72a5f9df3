#include "sim/sensors/spinning_lidar.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Elevation intervals are grown by this much (rad): rounding in asin/atan2 is ~1e-16.
constexpr double kElevationPad = 1e-7;

std::string Str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

SpinningLidar::SpinningLidar(const mjModel* m, const SpinningLidarConfig& config, int site_id,
                             int vehicle_root_body, std::uint64_t seed)
    : m_(m), config_(config), site_id_(site_id), vehicle_root_body_(vehicle_root_body), rng_(seed) {
  if (m_ == nullptr) throw std::invalid_argument("SpinningLidar: model is null");
  config_.Validate();
  if (site_id_ < 0 || site_id_ >= m_->nsite) {
    throw std::invalid_argument("SpinningLidar: site_id: " + Str(site_id_) + ": allowed [0, " +
                                Str(m_->nsite) + ")");
  }
  if (vehicle_root_body_ <= 0 || vehicle_root_body_ >= m_->nbody) {
    throw std::invalid_argument("SpinningLidar: vehicle_root_body: " + Str(vehicle_root_body_) +
                                ": allowed [1, " + Str(m_->nbody) + ")");
  }
  channels_ = config_.channels;
  azimuths_ = config_.azimuth_beams();
  const double deg = kPi / 180.0;
  elevation_.resize(channels_);
  for (int c = 0; c < channels_; ++c) {
    elevation_[c] =
        channels_ == 1
            ? 0.5 * (config_.elevation_min_deg + config_.elevation_max_deg) * deg
            : (config_.elevation_min_deg +
               c * (config_.elevation_max_deg - config_.elevation_min_deg) / (channels_ - 1)) *
                  deg;
  }
  azimuth_fan_.n = azimuths_;
  azimuth_fan_.angle0 = azimuths_ == 1 ? 0.0 : -kPi;
  azimuth_fan_.step = azimuths_ == 1 ? 0.0 : 2.0 * kPi / azimuths_;
  azimuth_fan_.pad = std::max(azimuth_fan_.step, 1e-9);
  // Beam directions are fixed in the sensor frame: once, not per scan.
  dir_S_.resize(3 * static_cast<std::size_t>(num_beams()));
  for (int c = 0; c < channels_; ++c) {
    const double ce = std::cos(elevation_[c]), se = std::sin(elevation_[c]);
    for (int j = 0; j < azimuths_; ++j) {
      const double a = azimuth_fan_.angle0 + j * azimuth_fan_.step;
      double* u = &dir_S_[3 * (static_cast<std::size_t>(c) * azimuths_ + j)];
      u[0] = ce * std::cos(a);
      u[1] = ce * std::sin(a);
      u[2] = se;
    }
  }
  caster_ = std::make_unique<PrunedRayCaster>(m, vehicle_root_body);
}

void SpinningLidar::BeginScan(const mjData* d, LidarScan* out) {
  const double* p = d->site_xpos + 3 * site_id_;
  const double* R = d->site_xmat + 9 * site_id_;  // row-major; columns are the site axes
  out->time = d->time;
  out->p_WS = Eigen::Vector3d(p[0], p[1], p[2]);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out->R_WS(r, c) = R[3 * r + c];
  }
  const int n = num_beams();
  caster_->Begin(p, n);
  for (int i = 0; i < n; ++i) {
    const double* u = &dir_S_[3 * static_cast<std::size_t>(i)];
    double* dir = caster_->dir(i);
    for (int k = 0; k < 3; ++k)
      dir[k] = R[3 * k] * u[0] + R[3 * k + 1] * u[1] + R[3 * k + 2] * u[2];
  }
}

void SpinningLidar::Scan(const mjData* d, LidarScan* out) {
  BeginScan(d, out);
  for (int k = 0; k < caster_->num_visible(); ++k) CullGeom(d, k);
  caster_->Trace(d);
  FinishScan(out);
}

void SpinningLidar::ScanWithMjRay(const mjData* d, LidarScan* out) {
  BeginScan(d, out);
  caster_->TraceWithMjRay(d);
  FinishScan(out);
}

void SpinningLidar::CullGeom(const mjData* d, int k) {
  const int g = caster_->visible_geom(k);
  if (caster_->is_always(k)) return caster_->AddCandidate(0.0, g, 0, num_beams() - 1);
  const double* R = d->site_xmat + 9 * site_id_;
  const double* origin = caster_->origin();
  // bounding sphere in sensor coordinates
  const double* c = d->geom_xpos + 3 * g;
  const double dx = c[0] - origin[0], dy = c[1] - origin[1], dz = c[2] - origin[2];
  const double v[3] = {R[0] * dx + R[3] * dy + R[6] * dz, R[1] * dx + R[4] * dy + R[7] * dz,
                       R[2] * dx + R[5] * dy + R[8] * dz};
  const double r = m_->geom_rbound[g] + kRayCullMargin;
  const double rho = std::sqrt(v[0] * v[0] + v[1] * v[1]);
  const double dist = std::sqrt(rho * rho + v[2] * v[2]);
  if (dist - r > config_.range_max) return;  // every hit would be beyond range
  double near = std::max(0.0, dist - r - kRayCullMargin);
  // Elevations the sphere subtends (a cone of half angle asin(r / dist) around its centre).
  double el_lo = -0.5 * kPi, el_hi = 0.5 * kPi;
  if (dist > r) {
    const double alpha = std::asin(std::min(1.0, r / dist)), el_c = std::atan2(v[2], rho);
    el_lo = el_c - alpha;
    el_hi = el_c + alpha;
  }
  // Azimuths: the arc of the box's projection on the x-y plane, else the sphere's.
  bool every_azimuth = true;
  double from = 0.0, width = 0.0;
  const double* box = caster_->box_half(k);
  if (box[0] > 0.0) {
    const double* M = d->geom_xmat + 9 * g;  // columns: geom axes in world
    double a[3][3];                          // a[axis]: half-axis in sensor coordinates
    for (int ax = 0; ax < 3; ++ax) {
      const double wx = M[ax], wy = M[3 + ax], wz = M[6 + ax];
      for (int row = 0; row < 3; ++row) {
        a[ax][row] = (R[row] * wx + R[3 + row] * wy + R[6 + row] * wz) * box[ax];
      }
    }
    double px[8], py[8], zmin = 1e300, zmax = -1e300, hmax = 0.0;
    for (int q = 0; q < 8; ++q) {
      const double s0 = (q & 1) ? 1.0 : -1.0, s1 = (q & 2) ? 1.0 : -1.0, s2 = (q & 4) ? 1.0 : -1.0;
      px[q] = v[0] + s0 * a[0][0] + s1 * a[1][0] + s2 * a[2][0];
      py[q] = v[1] + s0 * a[0][1] + s1 * a[1][1] + s2 * a[2][1];
      const double pz = v[2] + s0 * a[0][2] + s1 * a[1][2] + s2 * a[2][2];
      zmin = std::min(zmin, pz);
      zmax = std::max(zmax, pz);
      hmax = std::max(hmax, std::sqrt(px[q] * px[q] + py[q] * py[q]));
    }
    double near_h = 0.0;
    if (ArcOfPoints(px, py, 8, &from, &width, &near_h) == Arc::kArc) {
      every_azimuth = false;
      // a point of the box is at least near_h away horizontally, at most hmax, at height
      // [zmin, zmax]: its elevation is bounded by these corners of that region
      const double hmin = std::max(0.0, near_h - kRayCullMargin);
      near = std::max(near, hmin);
      if (near > config_.range_max) return;
      el_hi = std::min(el_hi, std::atan2(zmax, zmax >= 0.0 ? hmin : hmax));
      el_lo = std::max(el_lo, std::atan2(zmin, zmin <= 0.0 ? hmin : hmax));
    }
  } else if (rho > r) {
    every_azimuth = false;
    const double half = std::asin(std::min(1.0, r / rho)), center = std::atan2(v[1], v[0]);
    from = center - half;
    width = 2.0 * half;
  }
  // The channels whose elevation lies in [el_lo, el_hi].
  el_lo -= kElevationPad;
  el_hi += kElevationPad;
  int c_lo = 0, c_hi = channels_ - 1;
  if (channels_ == 1) {
    if (elevation_[0] < el_lo || elevation_[0] > el_hi) return;
  } else {
    const double e0 = elevation_[0], step = (elevation_[channels_ - 1] - e0) / (channels_ - 1);
    c_lo = std::max(0, static_cast<int>(std::ceil((el_lo - e0) / step)));
    c_hi = std::min(channels_ - 1, static_cast<int>(std::floor((el_hi - e0) / step)));
  }
  for (int ch = c_lo; ch <= c_hi; ++ch) {
    const int base = ch * azimuths_;
    if (every_azimuth) {
      caster_->AddCandidate(near, g, base, base + azimuths_ - 1);
    } else {
      caster_->AddInterval(near, g, from, from + width, azimuth_fan_, base);
    }
  }
}

void SpinningLidar::FinishScan(LidarScan* out) {
  const SpinningLidarConfig& c = config_;
  const int n = num_beams();
  out->beams.resize(n);
  out->num_hits = 0;
  for (int i = 0; i < n; ++i) {
    LidarBeam& beam = out->beams[i];
    beam.angle = azimuth_fan_.angle0 + (i % azimuths_) * azimuth_fan_.step;
    beam.elevation = elevation_[i / azimuths_];
    const double* dir = caster_->dir(i);
    beam.dir_W = Eigen::Vector3d(dir[0], dir[1], dir[2]);
    const double t = caster_->best_t(i);
    const bool in_range = t >= 0.0 && t <= c.range_max;
    beam.range_true = in_range ? t : c.range_max;
    beam.geom_id = in_range ? caster_->best_g(i) : -1;
    beam.too_near = in_range && t < c.range_min;
    beam.hit = in_range && !beam.too_near;
    if (beam.hit) {
      double range = t;
      if (c.noise_sigma > 0.0) range += c.noise_sigma * normal_(rng_);
      beam.range = std::clamp(range, c.range_min, c.range_max);
      ++out->num_hits;
    } else {
      beam.range = c.range_max;
    }
    beam.point_W = out->p_WS + beam.range * beam.dir_W;
  }
}

}  // namespace quadloop::sim
