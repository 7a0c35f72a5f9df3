#pragma once
// mju_rayGeom for one geom and many rays from one point, with what does not depend on the ray
// computed once (sim/sensors/ray_caster.h uses it: every ray of a scan starts at the sensor).
//
// For boxes, cylinders and planes the arithmetic is MuJoCo 2.2.2's own (engine_ray.c: ray_box,
// ray_cylinder, ray_plane, their bounding-sphere test ray_sphere and ray_quad), operation for
// operation in the same order, so the distances are bit for bit mju_rayGeom's: MuJoCo is built
// without fused multiply-add, and this file is compiled with -ffp-contract=off. Other geom types,
// and any MuJoCo other than 2.2.2 (mj_version() != 222, checked at run time), call mju_rayGeom
// itself. test/sim/sensors/ray_geom_test.cc checks the equality on random geoms and rays,
// grazing ones included.
#include <mujoco/mujoco.h>

namespace quadloop::sim {

class GeomRay {
 public:
  /// Geom at pos (world) with rotation mat (row-major, columns the geom's axes) and size, as
  /// mju_rayGeom takes them; rays start at pnt (world). The pointers must outlive the object.
  GeomRay(const mjtNum* pos, const mjtNum* mat, const mjtNum* size, int geomtype,
          const mjtNum* pnt);

  /// mju_rayGeom(pos, mat, size, pnt, vec, geomtype): distance along vec to the surface, -1 if
  /// none. vec_dot = vec[0]*vec[0] + vec[1]*vec[1] + vec[2]*vec[2] (once per ray, not per geom).
  mjtNum Distance(const mjtNum* vec, mjtNum vec_dot) const;

  /// True if this geom takes MuJoCo 2.2.2's arithmetic here (false: mju_rayGeom is called).
  bool replicated() const { return kind_ != Kind::kMuJoCo; }

 private:
  enum class Kind { kMuJoCo, kBox, kCylinder, kPlane };
  Kind kind_ = Kind::kMuJoCo;
  const mjtNum *pos_, *mat_, *size_, *pnt_;
  int type_;
  mjtNum lpnt_[3] = {0, 0, 0};  // ray_map's lpnt: mat' (pnt - pos)
  mjtNum dif_[3] = {0, 0, 0};   // ray_sphere's dif: pnt - pos
  mjtNum sphere_c_ = 0;         // ray_sphere's c for the bounding sphere
  mjtNum cyl_c_ = 0;            // ray_cylinder's c of the round side
};

/// True when this process runs MuJoCo 2.2.2, whose arithmetic GeomRay replicates.
bool GeomRayReplicatesMuJoCo();

}  // namespace quadloop::sim
