#include "sim/sensors/lidar.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiusMargin = kRayCullMargin;

template <typename T>
std::string Str(T v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Where a box (centre v, half-axes a[k] = k-th axis times half extent, all in sensor
// coordinates) cuts the scan plane z = 0, as seen from the sensor at the origin (ArcOfPoints of
// the cut polygon: kMiss when there is no cut).
Arc BoxCut(const double v[3], const double a[3][3], double* from, double* width, double* near) {
  double px[8], py[8], pz[8];
  for (int c = 0; c < 8; ++c) {
    const double s0 = (c & 1) ? 1.0 : -1.0, s1 = (c & 2) ? 1.0 : -1.0, s2 = (c & 4) ? 1.0 : -1.0;
    px[c] = v[0] + s0 * a[0][0] + s1 * a[1][0] + s2 * a[2][0];
    py[c] = v[1] + s0 * a[0][1] + s1 * a[1][1] + s2 * a[2][1];
    pz[c] = v[2] + s0 * a[0][2] + s1 * a[1][2] + s2 * a[2][2];
  }
  // vertices of the cut: corners on the plane and edge crossings
  double qx[12], qy[12];
  int nq = 0;
  for (int c = 0; c < 8; ++c) {
    if (pz[c] == 0.0) {
      qx[nq] = px[c];
      qy[nq] = py[c];
      ++nq;
    }
  }
  for (int k = 0; k < 3; ++k) {
    const int bit = 1 << k;
    for (int c = 0; c < 8; ++c) {
      if (c & bit) continue;
      const int e = c | bit;  // the edge c-e runs along axis k
      if ((pz[c] < 0.0 && pz[e] > 0.0) || (pz[c] > 0.0 && pz[e] < 0.0)) {
        const double t = pz[c] / (pz[c] - pz[e]);
        qx[nq] = px[c] + t * (px[e] - px[c]);
        qy[nq] = py[c] + t * (py[e] - py[c]);
        ++nq;
      }
    }
  }
  return ArcOfPoints(qx, qy, nq, from, width, near);
}

}  // namespace

Lidar::Lidar(const mjModel* m, const LidarConfig& config, int site_id, int vehicle_root_body,
             std::uint64_t seed)
    : m_(m), config_(config), site_id_(site_id), vehicle_root_body_(vehicle_root_body), rng_(seed) {
  CheckArguments();
  // Beam angles are fixed: their sines and cosines once, not per scan.
  PrecomputeBeams();
  // Which geoms a scan can hit, and a box for culling each.
  caster_ = std::make_unique<PrunedRayCaster>(m, vehicle_root_body);
}

void Lidar::CheckArguments() {
  if (m_ == nullptr) throw std::invalid_argument("Lidar: model is null");
  config_.Validate();
  if (site_id_ < 0 || site_id_ >= m_->nsite) {
    throw std::invalid_argument("Lidar: site_id: " + Str(site_id_) + ": allowed [0, " +
                                Str(m_->nsite) + ")");
  }
  if (vehicle_root_body_ <= 0 || vehicle_root_body_ >= m_->nbody) {
    throw std::invalid_argument("Lidar: vehicle_root_body: " + Str(vehicle_root_body_) +
                                ": allowed [1, " + Str(m_->nbody) + ")");
  }
}

// Beam i of n over the field of view, from sensor +x: yaw_offset - fov/2 + fov i / (n - 1).
double Lidar::BeamAngle(int i) const {
  const int n = config_.beams;
  const double fov = config_.fov_deg * kPi / 180.0;
  const double offset = config_.yaw_offset_deg * kPi / 180.0;
  return offset + (n == 1 ? 0.0 : -0.5 * fov + fov * i / (n - 1));
}

void Lidar::PrecomputeBeams() {
  const int n = config_.beams;
  cos_.resize(n);
  sin_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double angle = BeamAngle(i);
    cos_[i] = std::cos(angle);
    sin_[i] = std::sin(angle);
  }
}

Lidar::~Lidar() = default;

bool Lidar::IsVehicleGeom(int g) const { return caster_->IsVehicleGeom(g); }

void Lidar::BeginScan(const mjData* d, LidarScan* out) {
  const double* p = d->site_xpos + 3 * site_id_;
  const double* R = d->site_xmat + 9 * site_id_;  // row-major; columns are the site axes
  out->time = d->time;
  out->p_WS = Eigen::Vector3d(p[0], p[1], p[2]);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out->R_WS(r, c) = R[3 * r + c];
  }
  const int n = config_.beams;
  caster_->Begin(p, n);
  for (int i = 0; i < n; ++i) {
    // dir = cos(angle) * x_S + sin(angle) * y_S, in world
    double* dir = caster_->dir(i);
    for (int k = 0; k < 3; ++k) dir[k] = cos_[i] * R[3 * k] + sin_[i] * R[3 * k + 1];
  }
}

void Lidar::Scan(const mjData* d, LidarScan* out) {
  BeginScan(d, out);
  // 1. Culling: which beams can each geom hit, and how near can the hit be (lower bound).
  const AngleFan fan = Fan();
  for (int k = 0; k < caster_->num_visible(); ++k) CullGeom(d, k, fan);
  // 2. Nearest first, so that a beam already ending nearer than a geom's bound skips the geom.
  caster_->Trace(d);
  FinishScan(out);
}

AngleFan Lidar::Fan() const {
  AngleFan fan;
  fan.n = config_.beams;
  const double fov = config_.fov_deg * kPi / 180.0;
  fan.angle0 = BeamAngle(0);
  fan.step = fan.n == 1 ? 0.0 : fov / (fan.n - 1);
  fan.pad = std::max(fan.step, 1e-9);  // one beam of slack on each side
  return fan;
}

void Lidar::CullGeom(const mjData* d, int k, const AngleFan& fan) {
  const int g = caster_->visible_geom(k);
  const int n = fan.n;
  if (caster_->is_always(k)) return caster_->AddCandidate(0.0, g, 0, n - 1);
  const double* R = d->site_xmat + 9 * site_id_;
  const double* origin = caster_->origin();
  const double range_max = config_.range_max;
  // bounding sphere in sensor coordinates
  const double* c = d->geom_xpos + 3 * g;
  const double dx = c[0] - origin[0], dy = c[1] - origin[1], dz = c[2] - origin[2];
  const double v[3] = {R[0] * dx + R[3] * dy + R[6] * dz, R[1] * dx + R[4] * dy + R[7] * dz,
                       R[2] * dx + R[5] * dy + R[8] * dz};
  const double r = m_->geom_rbound[g] + kRadiusMargin;
  if (std::abs(v[2]) > r) return;  // the scan plane misses the sphere
  // the sphere cuts the plane in a disc of radius rp around (v[0], v[1])
  const double rp2 = r * r - v[2] * v[2];
  const double rho2 = v[0] * v[0] + v[1] * v[1];
  const double rho = std::sqrt(rho2), rp = std::sqrt(rp2);
  if (rho - rp > range_max) return;  // every hit would be beyond range
  const bool inside = rho2 <= rp2;
  const double half = inside ? kPi : std::asin(std::min(1.0, rp / rho));
  // Elongated geoms (trunks, logs, walls) cut the plane in much less than their sphere does:
  // use their bounding box when the sphere spans more than a few beams.
  const double* box = caster_->box_half(k);
  if (box[0] > 0.0 && (inside || half > 4.0 * fan.pad)) return CullBox(d, g, v, box, fan);
  if (inside) return caster_->AddCandidate(0.0, g, 0, n - 1);  // every direction may hit
  const double center = std::atan2(v[1], v[0]);
  caster_->AddInterval(rho - rp - kRadiusMargin, g, center - half, center + half, fan);
}

void Lidar::CullBox(const mjData* d, int g, const double v[3], const double* box,
                    const AngleFan& fan) {
  const double* R = d->site_xmat + 9 * site_id_;
  const double* M = d->geom_xmat + 9 * g;  // columns: geom axes in world
  double a[3][3];
  for (int ax = 0; ax < 3; ++ax) {
    const double wx = M[ax], wy = M[3 + ax], wz = M[6 + ax];
    for (int row = 0; row < 3; ++row) {
      a[ax][row] = (R[row] * wx + R[3 + row] * wy + R[6 + row] * wz) * box[ax];
    }
  }
  double from = 0.0, width = 0.0, near = 0.0;
  const Arc cut = BoxCut(v, a, &from, &width, &near);
  if (cut == Arc::kMiss) return;
  if (cut == Arc::kAround) {
    caster_->AddCandidate(0.0, g, 0, fan.n - 1);
  } else if (near - kRadiusMargin <= config_.range_max) {
    caster_->AddInterval(near - kRadiusMargin, g, from, from + width, fan);
  }
}

void Lidar::ScanWithMjRay(const mjData* d, LidarScan* out) {
  BeginScan(d, out);
  caster_->TraceWithMjRay(d);
  FinishScan(out);
}

void Lidar::FinishScan(LidarScan* out) {
  const int n = config_.beams;
  const LidarConfig& c = config_;
  out->beams.resize(n);
  out->num_hits = 0;
  for (int i = 0; i < n; ++i) {
    LidarBeam& beam = out->beams[i];
    beam.angle = BeamAngle(i);
    const double* dir = caster_->dir(i);
    beam.dir_W = Eigen::Vector3d(dir[0], dir[1], dir[2]);
    const double t = caster_->best_t(i);
    const bool in_range = t >= 0.0 && t <= c.range_max;
    beam.range_true = in_range ? t : c.range_max;
    beam.geom_id = in_range ? caster_->best_g(i) : -1;
    beam.too_near = in_range && t < c.range_min;
    beam.hit = in_range && !beam.too_near;
    if (beam.hit) {
      const double sigma = t <= c.noise_switch_range ? c.noise_sigma_near : c.noise_sigma_far;
      double r = t;
      if (sigma > 0.0) r += sigma * normal_(rng_);
      beam.range = std::clamp(r, c.range_min, c.range_max);
      ++out->num_hits;
    } else {
      beam.range = c.range_max;
    }
    beam.point_W = out->p_WS + beam.range * beam.dir_W;
  }
}

}  // namespace quadloop::sim
