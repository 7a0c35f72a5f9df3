#include "sim/sensors/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/sensors/ray_geom.h"

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// mj_ray's visibility rules for geomgroup == NULL, flg_static == 1 (engine_ray.c,
// ray_eliminate), apart from the body exclusion.
bool VisibleToMjRay(const mjModel* m, int g) {
  const int mat = m->geom_matid[g];
  if (mat < 0) return m->geom_rgba[4 * g + 3] != 0.0f;
  return m->mat_rgba[4 * mat + 3] != 0.0f;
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

}  // namespace

Arc ArcOfPoints(const double* qx, const double* qy, int n, double* from, double* width,
                double* near) {
  if (n == 0) return Arc::kMiss;
  // The origin is outside the convex set iff the points' directions leave a gap > pi.
  double ang[16];
  for (int i = 0; i < n; ++i) {
    if (qx[i] == 0.0 && qy[i] == 0.0) return Arc::kAround;
    ang[i] = std::atan2(qy[i], qx[i]);
  }
  std::sort(ang, ang + n);
  double gap = ang[0] + 2.0 * kPi - ang[n - 1];
  int after = 0;  // index of the first direction after the largest gap
  for (int i = 1; i < n; ++i) {
    if (ang[i] - ang[i - 1] > gap) {
      gap = ang[i] - ang[i - 1];
      after = i;
    }
  }
  if (gap <= kPi + 1e-9) return Arc::kAround;
  *from = ang[after];
  *width = 2.0 * kPi - gap;
  // the set lies beyond its nearest point along the arc's bisector (a linear bound)
  const double mid = *from + 0.5 * *width, ux = std::cos(mid), uy = std::sin(mid);
  double lo = 1e300;
  for (int i = 0; i < n; ++i) lo = std::min(lo, qx[i] * ux + qy[i] * uy);
  *near = std::max(0.0, lo);
  return Arc::kArc;
}

void GeomCullingBox(const mjModel* m, int g, double box[3]) {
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

PrunedRayCaster::PrunedRayCaster(const mjModel* m, int vehicle_root_body)
    : m_(m), vehicle_root_body_(vehicle_root_body) {
  const std::vector<char> in_vehicle = VehicleBodies(m, vehicle_root_body);
  vehicle_geom_.assign(m->ngeom, 0);
  bool child_body_geoms = false;
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    vehicle_geom_[g] = in_vehicle[body];
    if (in_vehicle[body] && body != vehicle_root_body) child_body_geoms = true;
    if (vehicle_geom_[g] || !VisibleToMjRay(m, g)) continue;
    visible_geoms_.push_back(g);
    // Planes have no bounding sphere (rbound 0) and hfields are few: test them on every ray.
    const int type = m->geom_type[g];
    const bool always = type == mjGEOM_PLANE || type == mjGEOM_HFIELD || m->geom_rbound[g] <= 0.0;
    is_always_.push_back(always);
    double box[3];
    GeomCullingBox(m, g, box);
    for (int k = 0; k < 3; ++k) box_half_.push_back(box[0] > 0.0 ? box[k] + kRayCullMargin : 0.0);
  }
  // mj_ray excludes one body: hide the child bodies' geoms from it in a private model copy.
  if (child_body_geoms) {
    ray_model_.reset(mj_copyModel(nullptr, m));
    if (ray_model_ == nullptr) throw std::runtime_error("PrunedRayCaster: mj_copyModel failed");
    for (int g = 0; g < m->ngeom; ++g) {
      if (vehicle_geom_[g] && m->geom_bodyid[g] != vehicle_root_body) {
        ray_model_->geom_matid[g] = -1;
        ray_model_->geom_rgba[4 * g + 3] = 0.0f;
      }
    }
  }
}

bool PrunedRayCaster::IsVehicleGeom(int g) const {
  return g >= 0 && g < static_cast<int>(vehicle_geom_.size()) && vehicle_geom_[g];
}

void PrunedRayCaster::Begin(const double origin_W[3], int num_rays) {
  std::copy(origin_W, origin_W + 3, origin_);
  dir_.resize(3 * static_cast<std::size_t>(num_rays));
  best_t_.assign(num_rays, -1.0);
  best_g_.assign(num_rays, -1);
  candidates_.clear();
}

void PrunedRayCaster::AddCandidate(double near, int g, int lo, int hi) {
  if (lo <= hi) candidates_.push_back({near, g, lo, hi});
}

// a is shifted into [angle0, angle0 + 2 pi), then the interval is also tried one turn lower (it
// may straddle the wrap).
void PrunedRayCaster::AddInterval(double near, int g, double a, double b, const AngleFan& fan,
                                  int base) {
  if (fan.step == 0.0) {
    // the single ray, at fan.angle0
    const double c = std::remainder(0.5 * (a + b) - fan.angle0, 2.0 * kPi);
    if (std::abs(c) <= 0.5 * (b - a) + fan.pad) AddCandidate(near, g, base, base);
    return;
  }
  double lo = a - fan.angle0;
  lo -= 2.0 * kPi * std::floor(lo / (2.0 * kPi));
  for (int turn = 0; turn < 2; ++turn) {
    const double s = lo - turn * 2.0 * kPi;
    const int j0 = std::max(0, static_cast<int>(std::ceil((s - fan.pad) / fan.step)));
    const int j1 =
        std::min(fan.n - 1, static_cast<int>(std::floor((s + (b - a) + fan.pad) / fan.step)));
    AddCandidate(near, g, base + j0, base + j1);
  }
}

double PrunedRayCaster::RayGeom(const mjData* d, int g, const double* pnt,
                                const double* vec) const {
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

template <typename Distance>
void PrunedRayCaster::TraceCandidate(const Candidate& cand, Distance distance) {
  const int g = cand.geom;
  for (int i = cand.lo; i <= cand.hi; ++i) {
    const double best = best_t_[i];
    if (best >= 0.0 && cand.near > best) continue;
    const double t = distance(i);
    if (t >= 0.0 && (best < 0.0 || t < best || (t == best && g < best_g_[i]))) {
      best_t_[i] = t;
      best_g_[i] = g;
    }
  }
}

void PrunedRayCaster::Trace(const mjData* d) {
  // Ties in distance go to the lower geom id, as in mj_ray (strict comparison in id order).
  std::sort(candidates_.begin(), candidates_.end(),
            [](const Candidate& a, const Candidate& b) { return a.near < b.near; });
  // ray_sphere's a of every ray, once per scan (GeomRay::Distance takes it)
  const int n = static_cast<int>(best_t_.size());
  dir_dot_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double* v = &dir_[3 * i];
    dir_dot_[i] = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  }
  for (const Candidate& cand : candidates_) {
    const int g = cand.geom;
    const int type = m_->geom_type[g];
    if (type == mjGEOM_MESH || type == mjGEOM_HFIELD) {
      TraceCandidate(cand, [&](int i) { return RayGeom(d, g, origin_, &dir_[3 * i]); });
    } else {
      // what does not depend on the ray, once per candidate
      const GeomRay geom_ray(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, m_->geom_size + 3 * g,
                             type, origin_);
      TraceCandidate(cand, [&](int i) { return geom_ray.Distance(&dir_[3 * i], dir_dot_[i]); });
    }
  }
}

void PrunedRayCaster::TraceWithMjRay(const mjData* d) {
  const mjModel* m = ray_model_ != nullptr ? ray_model_.get() : m_;
  const int n = static_cast<int>(best_t_.size());
  for (int i = 0; i < n; ++i) {
    int geom = -1;
    best_t_[i] = mj_ray(m, d, origin_, &dir_[3 * i], nullptr, 1, vehicle_root_body_, &geom);
    best_g_[i] = best_t_[i] >= 0.0 ? geom : -1;
  }
}

}  // namespace quadloop::sim
