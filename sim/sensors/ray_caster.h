#pragma once
// The pruned ray caster shared by the range sensors (sim/sensors/lidar.h, spinning_lidar.h).
//
// A sensor lays out its rays, culls each visible geom against them (which rays can hit it, and a
// lower bound on the hit distance) through AddCandidate / AddInterval, then Trace visits the
// candidates nearest bound first: a ray skips a geom whose bound lies beyond the ray's current
// nearest hit, the rest call the same mju_rayGeom / mj_rayMesh / mj_rayHfield that mj_ray calls,
// on the same inputs (boxes, cylinders and planes through GeomRay, ray_geom.h: mju_rayGeom's own
// arithmetic with the per-geom part once per candidate), so the distances equal
// TraceWithMjRay's (one mj_ray per ray) bit for bit.
// What is visible is what mj_ray(m, d, p, dir, geomgroup=NULL, flg_static=1, bodyexclude, ...)
// sees, excluding the vehicle's whole body subtree (a private model copy hides child bodies'
// geoms from mj_ray, which can exclude one body only).
#include <mujoco/mujoco.h>

#include <vector>

#include "sim/core/mujoco_ptr.h"

namespace quadloop::sim {

/// Bounding spheres are grown by this much (m) and angular intervals by one ray, so rounding in
/// the culling can only add candidates, never drop one.
inline constexpr double kRayCullMargin = 1e-6;

/// Where a convex point set, given by the points (qx[i], qy[i]) of its hull (any order, n <= 16),
/// lies as seen from the origin of the x-y plane.
enum class Arc {
  kMiss,    // n == 0
  kAround,  // the set contains or touches the origin: any direction
  kArc,     // directions [*from, *from + *width], width < pi, no point nearer than *near
};
Arc ArcOfPoints(const double* qx, const double* qy, int n, double* from, double* width,
                double* near);

/// Rays at evenly spaced angles: ray j at angle0 + j * step (step 0: one ray at angle0), and
/// one ray of slack (pad) on each side of an interval.
struct AngleFan {
  int n = 0;
  double angle0 = 0.0, step = 0.0, pad = 0.0;
};

/// Half extents of a box around geom g in its frame (boxes, ellipsoids, cylinders, capsules;
/// before the margin); 0s: none.
void GeomCullingBox(const mjModel* m, int g, double box[3]);

class PrunedRayCaster {
 public:
  /// vehicle_root_body: root of the vehicle's body subtree (> 0, checked by the caller).
  PrunedRayCaster(const mjModel* m, int vehicle_root_body);

  // Geoms a ray can hit (visible to mj_ray, not the vehicle's), ascending id.
  int num_visible() const { return static_cast<int>(visible_geoms_.size()); }
  int visible_geom(int k) const { return visible_geoms_[k]; }
  /// Planes, hfields and geoms without a bounding sphere: test on every ray.
  bool is_always(int k) const { return is_always_[k]; }
  /// Three half extents (margin included) of a box around visible geom k, or 0s.
  const double* box_half(int k) const { return box_half_.data() + 3 * k; }
  bool IsVehicleGeom(int g) const;

  /// Starts a scan of num_rays rays from origin_W: clears candidates and hits. Then fill dir(i).
  void Begin(const double origin_W[3], int num_rays);
  double* dir(int i) { return &dir_[3 * i]; }  // world, as given to mju_rayGeom
  const double* origin() const { return origin_; }

  /// Rays [lo, hi] may hit geom g, no nearer than `near` (m). Empty ranges are ignored.
  void AddCandidate(double near, int g, int lo, int hi);
  /// The rays base + j of `fan` whose angle lies in [a, b] (b - a < pi; wraps at 2 pi).
  void AddInterval(double near, int g, double a, double b, const AngleFan& fan, int base = 0);

  /// Nearest hits of the candidates (nearest bound first).
  void Trace(const mjData* d);
  /// Nearest hits by one mj_ray per ray (the reference).
  void TraceWithMjRay(const mjData* d);

  double best_t(int i) const { return best_t_[i]; }  // ray distance, -1: none
  int best_g(int i) const { return best_g_[i]; }     // its geom, -1: none
  int num_candidates() const { return static_cast<int>(candidates_.size()); }

 private:
  double RayGeom(const mjData* d, int g, const double* pnt, const double* vec) const;

  const mjModel* m_;
  int vehicle_root_body_;
  ModelPtr ray_model_;  // model copy for TraceWithMjRay (only for multi-body vehicles)
  std::vector<int> visible_geoms_;
  std::vector<char> is_always_;
  std::vector<double> box_half_;
  std::vector<char> vehicle_geom_;  // per model geom
  struct Candidate {
    double near;
    int geom;
    int lo, hi;
  };
  // The candidate's rays that its bound does not rule out: distance(i) against their nearest hit.
  template <typename Distance>
  void TraceCandidate(const Candidate& cand, Distance distance);
  std::vector<Candidate> candidates_;
  std::vector<double> dir_;
  std::vector<double> dir_dot_;  // dir(i) . dir(i), as ray_sphere computes it
  std::vector<double> best_t_;
  std::vector<int> best_g_;
  double origin_[3] = {0, 0, 0};
};

}  // namespace quadloop::sim
