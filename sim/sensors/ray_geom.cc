#include "sim/sensors/ray_geom.h"

#include <cmath>

// Every expression below keeps MuJoCo 2.2.2's operand order (engine_ray.c), so that the
// rounding is the same; do not "simplify" them.
namespace quadloop::sim {
namespace {

// ray_quad: the solution of a x^2 + 2 b x + c = 0 that ray_quad returns (-1: none).
inline mjtNum RayQuad(mjtNum a, mjtNum b, mjtNum c) {
  mjtNum det = b * b - a * c;
  if (det < mjMINVAL) return -1;
  det = std::sqrt(det);
  const mjtNum x0 = (-b - det) / a;
  if (x0 >= 0) return x0;
  const mjtNum x1 = (-b + det) / a;
  return x1 >= 0 ? x1 : -1;
}

}  // namespace

bool GeomRayReplicatesMuJoCo() {
  static const bool same = mj_version() == 222;
  return same;
}

GeomRay::GeomRay(const mjtNum* pos, const mjtNum* mat, const mjtNum* size, int geomtype,
                 const mjtNum* pnt)
    : pos_(pos), mat_(mat), size_(size), pnt_(pnt), type_(geomtype) {
  if (!GeomRayReplicatesMuJoCo()) return;
  if (geomtype == mjGEOM_BOX) {
    kind_ = Kind::kBox;
  } else if (geomtype == mjGEOM_CYLINDER) {
    kind_ = Kind::kCylinder;
  } else if (geomtype == mjGEOM_PLANE) {
    kind_ = Kind::kPlane;
  } else {
    return;
  }
  // ray_map's dif and lpnt (the same in ray_sphere's dif)
  const mjtNum dif[3] = {pnt[0] - pos[0], pnt[1] - pos[1], pnt[2] - pos[2]};
  for (int i = 0; i < 3; ++i) dif_[i] = dif[i];
  lpnt_[0] = mat[0] * dif[0] + mat[3] * dif[1] + mat[6] * dif[2];
  lpnt_[1] = mat[1] * dif[0] + mat[4] * dif[1] + mat[7] * dif[2];
  lpnt_[2] = mat[2] * dif[0] + mat[5] * dif[1] + mat[8] * dif[2];
  // the bounding sphere of ray_box / ray_cylinder, its ray_sphere c
  mjtNum ssz = 0;
  if (kind_ == Kind::kBox) {
    ssz = std::sqrt(size[0] * size[0] + size[1] * size[1] + size[2] * size[2]);
  } else if (kind_ == Kind::kCylinder) {
    ssz = std::sqrt(size[0] * size[0] + size[1] * size[1]);
    cyl_c_ = lpnt_[0] * lpnt_[0] + lpnt_[1] * lpnt_[1] - size[0] * size[0];
  }
  sphere_c_ = dif[0] * dif[0] + dif[1] * dif[1] + dif[2] * dif[2] - ssz * ssz;
}

mjtNum GeomRay::Distance(const mjtNum* vec, mjtNum vec_dot) const {
  if (kind_ == Kind::kMuJoCo) return mju_rayGeom(pos_, mat_, size_, pnt_, vec, type_);
  const mjtNum* mat = mat_;
  const mjtNum* size = size_;
  const mjtNum* lpnt = lpnt_;
  if (kind_ == Kind::kPlane) {
    // ray_plane
    const mjtNum lvec2 = mat[2] * vec[0] + mat[5] * vec[1] + mat[8] * vec[2];
    if (lvec2 > -mjMINVAL) return -1;
    const mjtNum x = -lpnt[2] / lvec2;
    if (x < 0) return -1;
    const mjtNum lvec0 = mat[0] * vec[0] + mat[3] * vec[1] + mat[6] * vec[2];
    const mjtNum lvec1 = mat[1] * vec[0] + mat[4] * vec[1] + mat[7] * vec[2];
    const mjtNum p0 = lpnt[0] + x * lvec0;
    const mjtNum p1 = lpnt[1] + x * lvec1;
    if ((size[0] <= 0 || std::fabs(p0) <= size[0]) && (size[1] <= 0 || std::fabs(p1) <= size[1])) {
      return x;
    }
    return -1;
  }
  // bounding sphere test (ray_sphere with its a = vec_dot)
  const mjtNum b = vec[0] * dif_[0] + vec[1] * dif_[1] + vec[2] * dif_[2];
  if (RayQuad(vec_dot, b, sphere_c_) < 0) return -1;
  // ray_map's lvec
  const mjtNum lvec[3] = {mat[0] * vec[0] + mat[3] * vec[1] + mat[6] * vec[2],
                          mat[1] * vec[0] + mat[4] * vec[1] + mat[7] * vec[2],
                          mat[2] * vec[0] + mat[5] * vec[1] + mat[8] * vec[2]};
  mjtNum x = -1;
  if (kind_ == Kind::kBox) {
    // ray_box (all == NULL)
    constexpr int kFace[3][2] = {{1, 2}, {0, 2}, {0, 1}};
    for (int i = 0; i < 3; ++i) {
      if (std::fabs(lvec[i]) > mjMINVAL) {
        for (int side = -1; side <= 1; side += 2) {
          const mjtNum sol = (side * size[i] - lpnt[i]) / lvec[i];
          if (sol >= 0) {
            const int j0 = kFace[i][0], j1 = kFace[i][1];
            const mjtNum p0 = lpnt[j0] + sol * lvec[j0];
            const mjtNum p1 = lpnt[j1] + sol * lvec[j1];
            if (std::fabs(p0) <= size[j0] && std::fabs(p1) <= size[j1]) {
              if (x < 0 || sol < x) x = sol;
            }
          }
        }
      }
    }
    return x;
  }
  // ray_cylinder: flat sides, then the round side between them
  if (std::fabs(lvec[2]) > mjMINVAL) {
    for (int side = -1; side <= 1; side += 2) {
      const mjtNum sol = (side * size[1] - lpnt[2]) / lvec[2];
      if (sol >= 0) {
        const mjtNum p0 = lpnt[0] + sol * lvec[0];
        const mjtNum p1 = lpnt[1] + sol * lvec[1];
        if (p0 * p0 + p1 * p1 <= size[0] * size[0]) {
          if (x < 0 || sol < x) x = sol;
        }
      }
    }
  }
  const mjtNum a = lvec[0] * lvec[0] + lvec[1] * lvec[1];
  const mjtNum bb = lvec[0] * lpnt[0] + lvec[1] * lpnt[1];
  const mjtNum sol = RayQuad(a, bb, cyl_c_);
  if (sol >= 0 && std::fabs(lpnt[2] + sol * lvec[2]) <= size[1]) {
    if (x < 0 || sol < x) x = sol;
  }
  return x;
}

}  // namespace quadloop::sim
