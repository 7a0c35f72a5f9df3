#include "sim/sensors/lidar.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Bounding spheres are grown by this much (m) and angular intervals by one beam, so rounding in
// the culling can only add candidates, never drop one.
constexpr double kRadiusMargin = 1e-6;

template <typename T>
std::string Str(T v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// mj_ray's visibility rules for geomgroup == NULL, flg_static == 1 (engine_ray.c,
// ray_eliminate), apart from the body exclusion.
bool VisibleToMjRay(const mjModel* m, int g) {
  const int mat = m->geom_matid[g];
  if (mat < 0) return m->geom_rgba[4 * g + 3] != 0.0f;
  return m->mat_rgba[4 * mat + 3] != 0.0f;
}

// Where a box (centre v, half-axes a[k] = k-th axis times half extent, all in sensor
// coordinates) cuts the scan plane z = 0, as seen from the sensor at the origin: kMiss (no cut),
// kAround (the cut polygon contains or touches the origin: any direction), or kArc (directions
// [*from, *from + *width], width < pi, no point of the cut nearer than *near).
enum class Cut { kMiss, kAround, kArc };
Cut BoxCut(const double v[3], const double a[3][3], double* from, double* width, double* near) {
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
  if (nq == 0) return Cut::kMiss;
  // The origin is outside the convex cut iff the vertices' directions leave a gap > pi.
  double ang[12];
  for (int i = 0; i < nq; ++i) {
    if (qx[i] == 0.0 && qy[i] == 0.0) return Cut::kAround;
    ang[i] = std::atan2(qy[i], qx[i]);
  }
  std::sort(ang, ang + nq);
  double gap = ang[0] + 2.0 * kPi - ang[nq - 1];
  int after = 0;  // index of the first direction after the largest gap
  for (int i = 1; i < nq; ++i) {
    if (ang[i] - ang[i - 1] > gap) {
      gap = ang[i] - ang[i - 1];
      after = i;
    }
  }
  if (gap <= kPi + 1e-9) return Cut::kAround;
  *from = ang[after];
  *width = 2.0 * kPi - gap;
  // the cut lies beyond its nearest vertex along the arc's bisector (a linear bound)
  const double mid = *from + 0.5 * *width, ux = std::cos(mid), uy = std::sin(mid);
  double lo = 1e300;
  for (int i = 0; i < nq; ++i) lo = std::min(lo, qx[i] * ux + qy[i] * uy);
  *near = std::max(0.0, lo);
  return Cut::kArc;
}

// Vehicle subtree: a body is in it if its parent chain reaches the root (body 0 is its own
// parent, so the walk ends there).
std::vector<char> VehicleBodies(const mjModel* m, int vehicle_root_body) {
  std::vector<char> in_vehicle(m->nbody, 0);
  for (int b = 1; b < m->nbody; ++b) {
    for (int a = b; a > 0; a = m->body_parentid[a]) {
      if (a == vehicle_root_body) {
        in_vehicle[b] = 1;
        break;
      }
    }
  }
  return in_vehicle;
}

// Half extents of a box around geom g in its frame (before the margin); 0s: none.
void CullingBox(const mjModel* m, int g, double box[3]) {
  const int type = m->geom_type[g];
  const double* size = m->geom_size + 3 * g;
  box[0] = box[1] = box[2] = 0.0;
  if (type == mjGEOM_BOX || type == mjGEOM_ELLIPSOID) {
    std::copy(size, size + 3, box);
  } else if (type == mjGEOM_CYLINDER || type == mjGEOM_CAPSULE) {
    box[0] = box[1] = size[0];
    box[2] = type == mjGEOM_CYLINDER ? size[1] : size[1] + size[0];
  }
}

}  // namespace

Lidar::Lidar(const mjModel* m, const LidarConfig& config, int site_id, int vehicle_root_body,
             std::uint64_t seed)
    : m_(m), config_(config), site_id_(site_id), vehicle_root_body_(vehicle_root_body), rng_(seed) {
  CheckArguments();
  // Beam angles are fixed: their sines and cosines once, not per scan.
  PrecomputeBeams();
  // Which geoms a scan can hit, and a box for culling each.
  const bool child_body_geoms = ClassifyGeoms(VehicleBodies(m, vehicle_root_body));
  // mj_ray excludes one body: hide the child bodies' geoms from it in a private model copy.
  if (child_body_geoms) MakeRayModel();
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

void Lidar::PrecomputeBeams() {
  const int n = config_.beams;
  const double fov = config_.fov_deg * kPi / 180.0;
  cos_.resize(n);
  sin_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double angle = n == 1 ? 0.0 : -0.5 * fov + fov * i / (n - 1);
    cos_[i] = std::cos(angle);
    sin_[i] = std::sin(angle);
  }
  dir_.resize(3 * n);
  best_t_.resize(n);
  best_g_.resize(n);
}

bool Lidar::ClassifyGeoms(const std::vector<char>& in_vehicle) {
  vehicle_geom_.assign(m_->ngeom, 0);
  bool child_body_geoms = false;
  for (int g = 0; g < m_->ngeom; ++g) {
    const int body = m_->geom_bodyid[g];
    vehicle_geom_[g] = in_vehicle[body];
    if (in_vehicle[body] && body != vehicle_root_body_) child_body_geoms = true;
    if (vehicle_geom_[g] || !VisibleToMjRay(m_, g)) continue;
    visible_geoms_.push_back(g);
    // Planes have no bounding sphere (rbound 0) and hfields are few: test them on every beam.
    const int type = m_->geom_type[g];
    const bool always = type == mjGEOM_PLANE || type == mjGEOM_HFIELD || m_->geom_rbound[g] <= 0.0;
    is_always_.push_back(always);
    double box[3];
    CullingBox(m_, g, box);
    for (int k = 0; k < 3; ++k) {
      box_half_.push_back(box[0] > 0.0 ? box[k] + kRadiusMargin : 0.0);
    }
  }
  return child_body_geoms;
}

void Lidar::MakeRayModel() {
  ray_model_.reset(mj_copyModel(nullptr, m_));
  if (ray_model_ == nullptr) throw std::runtime_error("Lidar: mj_copyModel failed");
  for (int g = 0; g < m_->ngeom; ++g) {
    if (vehicle_geom_[g] && m_->geom_bodyid[g] != vehicle_root_body_) {
      ray_model_->geom_matid[g] = -1;
      ray_model_->geom_rgba[4 * g + 3] = 0.0f;
    }
  }
}

Lidar::~Lidar() = default;

bool Lidar::IsVehicleGeom(int g) const {
  return g >= 0 && g < static_cast<int>(vehicle_geom_.size()) && vehicle_geom_[g];
}

void Lidar::BeginScan(const mjData* d, LidarScan* out) {
  const double* p = d->site_xpos + 3 * site_id_;
  const double* R = d->site_xmat + 9 * site_id_;  // row-major; columns are the site axes
  out->time = d->time;
  out->p_WS = Eigen::Vector3d(p[0], p[1], p[2]);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out->R_WS(r, c) = R[3 * r + c];
  }
  origin_[0] = p[0];
  origin_[1] = p[1];
  origin_[2] = p[2];
  const int n = config_.beams;
  for (int i = 0; i < n; ++i) {
    // dir = cos(angle) * x_S + sin(angle) * y_S, in world
    for (int k = 0; k < 3; ++k) dir_[3 * i + k] = cos_[i] * R[3 * k] + sin_[i] * R[3 * k + 1];
    best_t_[i] = -1.0;
    best_g_[i] = -1;
  }
}

double Lidar::RayGeom(const mjData* d, int g, const double* pnt, const double* vec) const {
  switch (m_->geom_type[g]) {
    case mjGEOM_MESH:
      return mj_rayMesh(m_, d, g, pnt, vec);
    case mjGEOM_HFIELD:
      return mj_rayHfield(m_, d, g, pnt, vec);
    default:
      return mju_rayGeom(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, m_->geom_size + 3 * g, pnt,
                         vec, m_->geom_type[g]);
  }
}

void Lidar::Scan(const mjData* d, LidarScan* out) {
  BeginScan(d, out);
  // 1. Culling: which beams can each geom hit, and how near can the hit be (lower bound).
  const BeamFan fan = Fan();
  candidates_.clear();
  for (int k = 0; k < static_cast<int>(visible_geoms_.size()); ++k) CullGeom(d, k, fan);
  // 2. Nearest first, so that a beam already ending nearer than a geom's bound skips the geom.
  TraceCandidates(d);
  FinishScan(out);
}

Lidar::BeamFan Lidar::Fan() const {
  BeamFan fan;
  fan.n = config_.beams;
  const double fov = config_.fov_deg * kPi / 180.0;
  fan.angle0 = fan.n == 1 ? 0.0 : -0.5 * fov;
  fan.step = fan.n == 1 ? 0.0 : fov / (fan.n - 1);
  fan.pad = std::max(fan.step, 1e-9);  // one beam of slack on each side
  return fan;
}

void Lidar::AddCandidate(double near, int g, int lo, int hi) {
  if (lo <= hi) candidates_.push_back({near, g, lo, hi});
}

// Beams whose angle lies in [a, b] (b - a < pi): a is shifted into [angle0, angle0 + 2 pi),
// then the interval is also tried one turn lower (it may straddle the +-pi wrap).
void Lidar::AddInterval(double near, int g, double a, double b, const BeamFan& fan) {
  if (fan.step == 0.0) {
    const double c = std::remainder(0.5 * (a + b), 2.0 * kPi);  // single beam at angle 0
    if (std::abs(c) <= 0.5 * (b - a) + fan.pad) AddCandidate(near, g, 0, 0);
    return;
  }
  double lo = a - fan.angle0;
  lo -= 2.0 * kPi * std::floor(lo / (2.0 * kPi));
  for (int turn = 0; turn < 2; ++turn) {
    const double s = lo - turn * 2.0 * kPi;
    AddCandidate(
        near, g, std::max(0, static_cast<int>(std::ceil((s - fan.pad) / fan.step))),
        std::min(fan.n - 1, static_cast<int>(std::floor((s + (b - a) + fan.pad) / fan.step))));
  }
}

void Lidar::CullGeom(const mjData* d, int k, const BeamFan& fan) {
  const int g = visible_geoms_[k];
  const int n = fan.n;
  if (is_always_[k]) return AddCandidate(0.0, g, 0, n - 1);
  const double* R = d->site_xmat + 9 * site_id_;
  const double range_max = config_.range_max;
  // bounding sphere in sensor coordinates
  const double* c = d->geom_xpos + 3 * g;
  const double dx = c[0] - origin_[0], dy = c[1] - origin_[1], dz = c[2] - origin_[2];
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
  const double* box = box_half_.data() + 3 * k;
  if (box[0] > 0.0 && (inside || half > 4.0 * fan.pad)) return CullBox(d, g, v, box, fan);
  if (inside) return AddCandidate(0.0, g, 0, n - 1);  // every direction may hit
  const double center = std::atan2(v[1], v[0]);
  AddInterval(rho - rp - kRadiusMargin, g, center - half, center + half, fan);
}

void Lidar::CullBox(const mjData* d, int g, const double v[3], const double* box,
                    const BeamFan& fan) {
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
  const Cut cut = BoxCut(v, a, &from, &width, &near);
  if (cut == Cut::kMiss) return;
  if (cut == Cut::kAround) {
    AddCandidate(0.0, g, 0, fan.n - 1);
  } else if (near - kRadiusMargin <= config_.range_max) {
    AddInterval(near - kRadiusMargin, g, from, from + width, fan);
  }
}

void Lidar::TraceCandidates(const mjData* d) {
  // Ties in distance go to the lower geom id, as in mj_ray (strict comparison in id order).
  std::sort(candidates_.begin(), candidates_.end(),
            [](const Candidate& a, const Candidate& b) { return a.near < b.near; });
  for (const Candidate& cand : candidates_) {
    const int g = cand.geom;
    for (int i = cand.lo; i <= cand.hi; ++i) {
      const double best = best_t_[i];
      if (best >= 0.0 && cand.near > best) continue;
      const double t = RayGeom(d, g, origin_, &dir_[3 * i]);
      if (t >= 0.0 && (best < 0.0 || t < best || (t == best && g < best_g_[i]))) {
        best_t_[i] = t;
        best_g_[i] = g;
      }
    }
  }
}

void Lidar::ScanWithMjRay(const mjData* d, LidarScan* out) {
  BeginScan(d, out);
  const mjModel* m = ray_model_ != nullptr ? ray_model_.get() : m_;
  for (int i = 0; i < config_.beams; ++i) {
    int geom = -1;
    best_t_[i] = mj_ray(m, d, origin_, &dir_[3 * i], nullptr, 1, vehicle_root_body_, &geom);
    best_g_[i] = best_t_[i] >= 0.0 ? geom : -1;
  }
  FinishScan(out);
}

void Lidar::FinishScan(LidarScan* out) {
  const int n = config_.beams;
  const double fov = config_.fov_deg * kPi / 180.0;
  const LidarConfig& c = config_;
  out->beams.resize(n);
  out->num_hits = 0;
  for (int i = 0; i < n; ++i) {
    LidarBeam& beam = out->beams[i];
    beam.angle = n == 1 ? 0.0 : -0.5 * fov + fov * i / (n - 1);
    beam.dir_W = Eigen::Vector3d(dir_[3 * i], dir_[3 * i + 1], dir_[3 * i + 2]);
    const double t = best_t_[i];
    const bool in_range = t >= 0.0 && t <= c.range_max;
    beam.range_true = in_range ? t : c.range_max;
    beam.geom_id = in_range ? best_g_[i] : -1;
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
