#include "sim/core/world_geometry.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "sim/core/simulator.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double v) { return std::to_string(v); }

// Exact signed distance of a box with half extents b, centred at the origin of q's frame.
double BoxSdf(const Eigen::Vector3d& q, const Eigen::Vector3d& b) {
  const Eigen::Vector3d a = q.cwiseAbs() - b;
  return a.cwiseMax(0.0).norm() + std::min(a.maxCoeff(), 0.0);
}

// Finite cylinder, axis z, radius r, half height h (flat caps): exact signed distance.
double CylinderSdf(const Eigen::Vector3d& q, double r, double h) {
  // (std::sqrt, not std::hypot: hypot's overflow care costs ~10x and world sizes are tame.)
  const double dr = std::sqrt(q.x() * q.x() + q.y() * q.y()) - r;
  const double dz = std::abs(q.z()) - h;
  const double or_ = std::max(dr, 0.0), oz = std::max(dz, 0.0);
  return std::min(std::max(dr, dz), 0.0) + std::sqrt(or_ * or_ + oz * oz);
}

// ---- Ellipsoid: Eberly, "Distance from a Point to an Ellipse, an Ellipsoid, or a
// Hyperellipsoid" (Geometric Tools): the case analysis and the normalised root equation
//   F(s) = sum_i (n_i / (s + r_i))^2 - 1 = 0,  r_i = (e_i / e_last)^2 >= 1,  s > -1,
// whose root gives the closest point x_i = r_i y_i / (s + r_i). Semi-axes e0 >= e1 (>= e2) > 0,
// point coordinates y >= 0 (first octant by symmetry). F is decreasing and convex on (-1, inf)
// and F(s) >= 0 below the root, so Newton's method started below it climbs monotonically to the
// root (no overshoot; Eberly bisects instead, ~60..250 steps; Newton takes ~6, at most ~10).
// Start: the largest of the lower bounds z_last - 1, n_i - r_i, |n| - r_0 of the root (each term
// of F is <= 1 at the root; r_0 is the largest r_i). Returns the unsigned distance to the
// surface, for points inside too.
template <int N>
double SolveRoot(const std::array<double, N>& n, const std::array<double, N>& r) {
  double norm2 = 0.0, s = n[N - 1] - 1.0;
  for (int i = 0; i < N; ++i) {
    norm2 += n[i] * n[i];
    s = std::max(s, n[i] - r[i]);
  }
  s = std::max(s, std::sqrt(norm2) - r[0]);
  for (int iter = 0; iter < 128; ++iter) {
    double f = -1.0, df = 0.0;
    for (int i = 0; i < N; ++i) {
      const double inv = 1.0 / (s + r[i]);
      const double ratio = n[i] * inv;
      f += ratio * ratio;
      df -= 2.0 * ratio * ratio * inv;
    }
    if (!(f > 0.0) || !(df < 0.0)) break;  // at the root (or rounding past it)
    const double next = s - f / df;
    if (!(next > s)) break;
    const double step = next - s;
    s = next;
    if (step <= 1e-15 * (1.0 + std::abs(s))) break;
  }
  return s;
}

double EllipseRoot(double r0, double z0, double z1) {
  return SolveRoot<2>({r0 * z0, z1}, {r0, 1.0});
}

double EllipseDistance(double e0, double e1, double y0, double y1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = y0 / e0, z1 = y1 / e1, g = z0 * z0 + z1 * z1 - 1.0;
      if (g == 0.0) return 0.0;
      const double r0 = (e0 / e1) * (e0 / e1);
      const double s = EllipseRoot(r0, z0, z1);
      const double x0 = r0 * y0 / (s + r0), x1 = y1 / (s + 1.0);
      return std::sqrt((x0 - y0) * (x0 - y0) + (x1 - y1) * (x1 - y1));
    }
    return std::abs(y1 - e1);
  }
  const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double xde0 = numer0 / denom0;
    const double x0 = e0 * xde0, x1 = e1 * std::sqrt(1.0 - xde0 * xde0);
    return std::sqrt((x0 - y0) * (x0 - y0) + x1 * x1);
  }
  return std::abs(y0 - e0);
}

double EllipsoidRoot(double r0, double r1, double z0, double z1, double z2) {
  return SolveRoot<3>({r0 * z0, r1 * z1, z2}, {r0, r1, 1.0});
}

double EllipsoidDistance(const Eigen::Vector3d& e, const Eigen::Vector3d& y) {
  const double e0 = e[0], e1 = e[1], e2 = e[2], y0 = y[0], y1 = y[1], y2 = y[2];
  if (y2 > 0.0) {
    if (y1 > 0.0) {
      if (y0 > 0.0) {
        const double z0 = y0 / e0, z1 = y1 / e1, z2 = y2 / e2;
        const double g = z0 * z0 + z1 * z1 + z2 * z2 - 1.0;
        if (g == 0.0) return 0.0;
        const double r0 = (e0 / e2) * (e0 / e2), r1 = (e1 / e2) * (e1 / e2);
        const double s = EllipsoidRoot(r0, r1, z0, z1, z2);
        const Eigen::Vector3d x(r0 * y0 / (s + r0), r1 * y1 / (s + r1), y2 / (s + 1.0));
        return (x - y).norm();
      }
      return EllipseDistance(e1, e2, y1, y2);
    }
    if (y0 > 0.0) return EllipseDistance(e0, e2, y0, y2);
    return std::abs(y2 - e2);
  }
  const double denom0 = e0 * e0 - e2 * e2, denom1 = e1 * e1 - e2 * e2;
  const double numer0 = e0 * y0, numer1 = e1 * y1;
  if (numer0 < denom0 && numer1 < denom1) {
    const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
    const double discr = 1.0 - xde0 * xde0 - xde1 * xde1;
    if (discr > 0.0) {
      const Eigen::Vector3d x(e0 * xde0, e1 * xde1, e2 * std::sqrt(discr));
      return (x - y).norm();
    }
  }
  return EllipseDistance(e0, e1, y0, y1);
}

double EllipsoidSdf(const Eigen::Vector3d& q, const Eigen::Vector3d& radii_descending) {
  const Eigen::Vector3d y = q.cwiseAbs();
  const double d = EllipsoidDistance(radii_descending, y);
  const bool inside = q.cwiseQuotient(radii_descending).squaredNorm() < 1.0;
  return inside ? -d : d;
}

// Signed distance of p_W to one cached geom.
double ShapeSdf(const WorldGeometry::Geom& g, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d q = g.R_WG.transpose() * (p_W - g.p_W);
  switch (g.shape) {
    case WorldGeometry::Shape::kSphere:
      return q.norm() - g.size[0];
    case WorldGeometry::Shape::kCapsule:
      return (q - Eigen::Vector3d(0.0, 0.0, std::clamp(q.z(), -g.size[1], g.size[1]))).norm() -
             g.size[0];
    case WorldGeometry::Shape::kCylinder:
      return CylinderSdf(q, g.size[0], g.size[1]);
    case WorldGeometry::Shape::kBox:
      return BoxSdf(q, g.size);
    case WorldGeometry::Shape::kEllipsoid:
      return EllipsoidSdf(q, g.size);
    case WorldGeometry::Shape::kPlane:
      return q.z();
  }
  return kInf;
}

// The ellipsoid's exact distance is the one costly shape: skip it when its bounding sphere (the
// largest radius, size[0]) is already no nearer than `best`.
bool SkipEllipsoid(const WorldGeometry::Geom& g, const Eigen::Vector3d& p_W, double best) {
  return g.shape == WorldGeometry::Shape::kEllipsoid && (p_W - g.p_W).norm() - g.size[0] >= best;
}

// World axis-aligned half extents of the cached shape around g.p_W.
Eigen::Vector3d AabbHalfExtents(const WorldGeometry::Geom& g) {
  const Eigen::Matrix3d& R = g.R_WG;
  const Eigen::Vector3d axis = R.col(2);
  Eigen::Vector3d half;
  switch (g.shape) {
    case WorldGeometry::Shape::kSphere:
      return Eigen::Vector3d::Constant(g.size[0]);
    case WorldGeometry::Shape::kCapsule:
      return g.size[1] * axis.cwiseAbs() + Eigen::Vector3d::Constant(g.size[0]);
    case WorldGeometry::Shape::kCylinder:
      // Disc of radius r with normal a: extent r sqrt(1 - a_i^2) along axis i.
      for (int i = 0; i < 3; ++i) {
        half[i] = g.size[1] * std::abs(axis[i]) +
                  g.size[0] * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
      }
      return half;
    case WorldGeometry::Shape::kBox:
      return R.cwiseAbs() * g.size;
    case WorldGeometry::Shape::kEllipsoid:
      // Support function of the ellipsoid along world axis i: sqrt(sum_j (R_ij e_j)^2).
      for (int i = 0; i < 3; ++i) half[i] = R.row(i).transpose().cwiseProduct(g.size).norm();
      return half;
    case WorldGeometry::Shape::kPlane:
      return Eigen::Vector3d::Constant(kInf);
  }
  return Eigen::Vector3d::Constant(kInf);
}

Eigen::Matrix3d Mat(const mjtNum* xmat) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = xmat[3 * r + c];
  }
  return R;
}

// Geoms the options leave out: excluded (the vehicle), planes, visual-only geoms.
bool Skipped(const mjModel* m, int g, const std::function<bool(int)>& exclude,
             const WorldGeometryOptions& options) {
  if (exclude && exclude(g)) return true;
  if (m->geom_type[g] == mjGEOM_PLANE && !options.include_planes) return true;
  return !options.include_non_colliding && m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0;
}

// Geom `g` with its id and name; throws WorldError if its body moves (the cache would go stale).
WorldGeometry::Geom NamedStaticGeom(const mjModel* m, int g) {
  WorldGeometry::Geom geom;
  geom.id = g;
  const char* name = mj_id2name(m, mjOBJ_GEOM, g);
  geom.name = name && *name ? name : "geom" + std::to_string(g);
  const int body = m->geom_bodyid[g];
  if (m->body_weldid[body] != 0 || m->body_mocapid[body] >= 0) {
    const char* body_name = mj_id2name(m, mjOBJ_BODY, body);
    throw WorldError("geom '" + geom.name + "' on body '" + (body_name ? body_name : "?") +
                     "': moves (joint or mocap): allowed only static world geoms");
  }
  return geom;
}

// Eberly's algorithm wants e0 >= e1 >= e2: permute the local axes (a reflection is fine for a
// distance).
void SortEllipsoidAxes(const mjtNum* size, WorldGeometry::Geom& geom) {
  geom.shape = WorldGeometry::Shape::kEllipsoid;
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  const Eigen::Matrix3d R = geom.R_WG;
  for (int k = 0; k < 3; ++k) {
    geom.size[k] = size[order[k]];
    geom.R_WG.col(k) = R.col(order[k]);
  }
}

// Conservative: the oriented bounding box of the vertices (geom frame) contains the mesh.
void MeshAsBox(const mjModel* m, int g, WorldGeometry::Geom& geom) {
  const int mesh = m->geom_dataid[g];
  if (mesh < 0 || m->mesh_vertnum[mesh] <= 0) {
    throw WorldError("geom '" + geom.name + "': mesh without vertices: not supported for " +
                     "clearance");
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
  for (int i = 0; i < m->mesh_vertnum[mesh]; ++i) {
    const Eigen::Vector3d p(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  geom.shape = WorldGeometry::Shape::kBox;
  geom.bounding_box_only = true;
  geom.size = 0.5 * (hi - lo);
  geom.p_W += geom.R_WG * (0.5 * (hi + lo));
}

// Conservative: the box x in [-sx, sx], y in [-sy, sy], z in [-z_bottom, z_top].
void HfieldAsBox(const mjModel* m, int g, WorldGeometry::Geom& geom) {
  const int hf = m->geom_dataid[g];
  const mjtNum* s = m->hfield_size + 4 * hf;
  geom.shape = WorldGeometry::Shape::kBox;
  geom.bounding_box_only = true;
  geom.size = {s[0], s[1], 0.5 * (s[2] + s[3])};
  geom.p_W += geom.R_WG * Eigen::Vector3d(0.0, 0.0, 0.5 * (s[2] - s[3]));
}

// Pose, shape and size of geom `g` (mesh and hfield as their boxes); throws for other types.
void PlaceShape(const mjModel* m, const mjData* d, int g, WorldGeometry::Geom& geom) {
  using Shape = WorldGeometry::Shape;
  geom.p_W = Eigen::Vector3d(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
  geom.R_WG = Mat(d->geom_xmat + 9 * g);
  const mjtNum* size = m->geom_size + 3 * g;
  const int type = m->geom_type[g];
  switch (type) {
    case mjGEOM_SPHERE:
      geom.shape = Shape::kSphere;
      geom.size = {size[0], 0.0, 0.0};
      return;
    case mjGEOM_CAPSULE:
      geom.shape = Shape::kCapsule;
      geom.size = {size[0], size[1], 0.0};
      return;
    case mjGEOM_CYLINDER:
      geom.shape = Shape::kCylinder;
      geom.size = {size[0], size[1], 0.0};
      return;
    case mjGEOM_BOX:
      geom.shape = Shape::kBox;
      geom.size = {size[0], size[1], size[2]};
      return;
    case mjGEOM_ELLIPSOID:
      return SortEllipsoidAxes(size, geom);
    case mjGEOM_PLANE:
      geom.shape = Shape::kPlane;
      geom.size.setZero();
      return;
    case mjGEOM_MESH:
      return MeshAsBox(m, g, geom);
    case mjGEOM_HFIELD:
      return HfieldAsBox(m, g, geom);
    default:
      throw WorldError("geom '" + geom.name + "': type " + std::to_string(type) +
                       ": not supported for clearance");
  }
}

// World axis-aligned bounds of the cached shape (all space for a plane).
void SetAabb(WorldGeometry::Geom& geom) {
  const Eigen::Vector3d half = AabbHalfExtents(geom);
  geom.aabb_min_W = geom.p_W - half;
  geom.aabb_max_W = geom.p_W + half;
  if (geom.shape == WorldGeometry::Shape::kPlane) {
    geom.aabb_min_W.setConstant(-kInf);
    geom.aabb_max_W.setConstant(kInf);
  }
}

void CheckRasterArgs(double resolution_m, double altitude_m, const Eigen::Vector3d& min_W,
                     const Eigen::Vector3d& max_W, int dim) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("resolution_m: " + Num(resolution_m) + ": allowed > 0");
  }
  if (!std::isfinite(altitude_m)) {
    throw std::invalid_argument("altitude_m: " + Num(altitude_m) + ": allowed finite");
  }
  for (int i = 0; i < dim; ++i) {
    if (!std::isfinite(min_W[i]) || !std::isfinite(max_W[i]) || !(max_W[i] > min_W[i])) {
      throw std::invalid_argument("max_W[" + std::to_string(i) + "]: " + Num(max_W[i]) +
                                  ": allowed finite and above min_W[" + std::to_string(i) +
                                  "] = " + Num(min_W[i]));
    }
  }
}

// Cells per axis of a grid of `resolution_m` over [min_W, max_W] (1 along unused axes).
Eigen::Vector3i RasterSize(int dim, double resolution_m, const Eigen::Vector3d& min_W,
                           const Eigen::Vector3d& max_W) {
  Eigen::Vector3i size = Eigen::Vector3i::Ones();
  for (int i = 0; i < dim; ++i) {
    // The small tolerance keeps e.g. 43 m / 0.1 m at 430 cells, not 431.
    const double n = std::ceil((max_W[i] - min_W[i]) / resolution_m - 1e-9);
    if (n > 1e9) {
      throw std::invalid_argument("resolution_m: " + Num(resolution_m) +
                                  ": allowed coarse enough for at most 1e9 cells per axis");
    }
    size[i] = std::max(1, static_cast<int>(n));
  }
  return size;
}

// One rasterisation: fills `grid` from the geometry's distance (see WorldGeometry::Rasterize).
struct Rasterizer {
  const WorldGeometry& geometry;
  planner::OccupancyGrid& grid;
  const Eigen::Vector3d& origin;
  double resolution_m;
  double altitude_m;
  bool planar;

  // Box of world points with the given centre and half extents (z half extent 0 in 2-D):
  // occupied iff some point is in a geom. Distance is 1-Lipschitz, so d(centre) > |half| means
  // free everywhere; d(centre) <= 0 means the centre itself is in a geom.
  bool Overlaps(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double d,
                int levels) const {
    if (d <= 0.0) return true;
    if (d > half.norm()) return false;
    if (levels == 0) return true;  // unresolved within the finest sub-cell: conservative
    const Eigen::Vector3d quarter = 0.5 * half;
    const int children = planar ? 4 : 8;
    for (int k = 0; k < children; ++k) {
      const Eigen::Vector3d sign((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0,
                                 planar ? 0.0 : ((k & 4) ? 1.0 : -1.0));
      const Eigen::Vector3d child = centre + sign.cwiseProduct(quarter);
      if (Overlaps(child, quarter, geometry.Distance(child), levels - 1)) return true;
    }
    return false;
  }

  // Blocks of cells [lo, hi): all free, all occupied, or split along the longest axis.
  void Fill(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
    Eigen::Vector3d centre = origin + 0.5 * (lo + hi).cast<double>() * resolution_m;
    Eigen::Vector3d half = 0.5 * (hi - lo).cast<double>() * resolution_m;
    if (planar) {
      centre.z() = altitude_m;
      half.z() = 0.0;
    }
    const double d = geometry.Distance(centre);
    const double half_diagonal = half.norm();
    if (d > half_diagonal) return;
    const Eigen::Vector3i span = hi - lo;
    if (d <= -half_diagonal) return SetAll(lo, hi);
    if (span.maxCoeff() == 1) {
      if (Overlaps(centre, half, d, WorldGeometry::kRefineLevels)) {
        grid.Set(lo, planner::kOccupied);
      }
      return;
    }
    int axis = 0;
    span.maxCoeff(&axis);
    Eigen::Vector3i mid_hi = hi, mid_lo = lo;
    mid_hi[axis] = lo[axis] + span[axis] / 2;
    mid_lo[axis] = mid_hi[axis];
    Fill(lo, mid_hi);
    Fill(mid_lo, hi);
  }

  void SetAll(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
    for (int z = lo.z(); z < hi.z(); ++z) {
      for (int y = lo.y(); y < hi.y(); ++y) {
        for (int x = lo.x(); x < hi.x(); ++x) grid.Set({x, y, z}, planner::kOccupied);
      }
    }
  }
};

}  // namespace

WorldGeometry::WorldGeometry(const mjModel* m, const mjData* d,
                             const std::function<bool(int)>& exclude,
                             const Eigen::Vector3d& bounds_min_W,
                             const Eigen::Vector3d& bounds_max_W,
                             const WorldGeometryOptions& options)
    : options_(options), bounds_min_W_(bounds_min_W), bounds_max_W_(bounds_max_W) {
  if (!m || !d) throw std::invalid_argument("WorldGeometry: null mjModel or mjData");
  for (int g = 0; g < m->ngeom; ++g) {
    if (Skipped(m, g, exclude, options_)) continue;
    // Each kept geom becomes one cached shape with its world bounds (for pruning).
    Geom geom = NamedStaticGeom(m, g);
    PlaceShape(m, d, g, geom);
    SetAabb(geom);
    geoms_.push_back(std::move(geom));
  }
  BuildPruningGridMemo();
}

WorldGeometry::WorldGeometry(const Simulator& sim, const WorldGeometryOptions& options)
    : WorldGeometry(
          sim.model(), sim.data(), [&sim](int g) { return sim.IsVehicleGeom(g); },
          sim.world().bounds_min, sim.world().bounds_max, options) {}

double WorldGeometry::GeomSignedDistance(std::size_t index, const Eigen::Vector3d& p_W) const {
  return ShapeSdf(geoms_[index], p_W);
}

// A lower bound of geom `index`'s signed distance: the signed distance to its world AABB (the
// AABB contains the geom, so it is nearer from outside and its boundary is nearer from inside).
double WorldGeometry::LowerBound(std::size_t index, const Eigen::Vector3d& p_W) const {
  const Geom& g = geoms_[index];
  if (g.shape == Shape::kPlane) return ShapeSdf(g, p_W);
  const Eigen::Vector3d centre = 0.5 * (g.aabb_min_W + g.aabb_max_W);
  return BoxSdf(p_W - centre, 0.5 * (g.aabb_max_W - g.aabb_min_W));
}

GeomDistance WorldGeometry::NearestBruteForce(const Eigen::Vector3d& p_W) const {
  GeomDistance best{kInf, -1};
  for (std::size_t i = 0; i < geoms_.size(); ++i) {
    const double d = ShapeSdf(geoms_[i], p_W);
    if (d < best.distance) best = {d, geoms_[i].id};
  }
  return best;
}

// Two passes: exact distance of the geom with the smallest lower bound, then exact distances of
// the geoms whose lower bound is below the best so far.
GeomDistance WorldGeometry::NearestBestFirst(const Eigen::Vector3d& p_W) const {
  GeomDistance best{kInf, -1};
  if (geoms_.empty()) return best;
  std::size_t first = 0;
  double first_bound = kInf;
  for (std::size_t i = 0; i < geoms_.size(); ++i) {
    const double b = LowerBound(i, p_W);
    if (b < first_bound) {
      first_bound = b;
      first = i;
    }
  }
  best = {ShapeSdf(geoms_[first], p_W), geoms_[first].id};
  for (std::size_t i = 0; i < geoms_.size(); ++i) {
    if (i == first || LowerBound(i, p_W) >= best.distance) continue;
    if (SkipEllipsoid(geoms_[i], p_W, best.distance)) continue;
    const double d = ShapeSdf(geoms_[i], p_W);
    if (d < best.distance) best = {d, geoms_[i].id};
  }
  return best;
}

GeomDistance WorldGeometry::Nearest(const Eigen::Vector3d& p_W) const {
  if (!p_W.allFinite()) return {std::numeric_limits<double>::quiet_NaN(), -1};
  if (!options_.prune) return NearestBruteForce(p_W);
  if (offsets_.empty()) return NearestBestFirst(p_W);
  const Eigen::Vector3d f = (p_W - grid_origin_W_) / grid_cell_m_;
  if ((f.array() < 0.0).any() || (f.array() >= grid_size_.cast<double>().array()).any()) {
    return NearestBestFirst(p_W);
  }
  const Eigen::Vector3i c = f.cast<int>();
  const std::size_t cell = static_cast<std::size_t>(
      c.x() + static_cast<std::int64_t>(grid_size_.x()) *
                  (c.y() + static_cast<std::int64_t>(grid_size_.y()) * c.z()));
  GeomDistance best{kInf, -1};
  for (int k = offsets_[cell]; k < offsets_[cell + 1]; ++k) {
    const Geom& g = geoms_[static_cast<std::size_t>(candidates_[static_cast<std::size_t>(k)])];
    if (SkipEllipsoid(g, p_W, best.distance)) continue;
    const double d = ShapeSdf(g, p_W);
    if (d < best.distance) best = {d, g.id};
  }
  return best;
}

namespace {

// The pruning grid of a world, as BuildPruningGrid leaves it.
struct PruningGrid {
  Eigen::Vector3d origin_W;
  double cell_m = 0.0;
  Eigen::Vector3i size;
  std::vector<int> offsets;
  std::vector<int> candidates;
};

std::atomic<long> pruning_grid_builds{0};

}  // namespace

long WorldGeometry::PruningGridBuilds() { return pruning_grid_builds.load(); }

// The grid is a pure function of the cached geoms (shape, pose, size, bounds; names aside), the
// bounds and the options, so a grid built for the same inputs before is that grid: every trial of
// a Monte Carlo batch flies the same world, and its grid (tens of ms) is built once per process.
// The key holds those inputs' bytes; the memo is bounded (cleared when full).
void WorldGeometry::BuildPruningGridMemo() {
  std::string key;
  auto put = [&key](const void* p, std::size_t n) { key.append(static_cast<const char*>(p), n); };
  for (const Geom& g : geoms_) {
    put(&g.id, sizeof g.id);
    put(&g.shape, sizeof g.shape);
    put(&g.bounding_box_only, sizeof g.bounding_box_only);
    put(g.p_W.data(), 3 * sizeof(double));
    put(g.R_WG.data(), 9 * sizeof(double));
    put(g.size.data(), 3 * sizeof(double));
    put(g.aabb_min_W.data(), 3 * sizeof(double));
    put(g.aabb_max_W.data(), 3 * sizeof(double));
  }
  put(bounds_min_W_.data(), 3 * sizeof(double));
  put(bounds_max_W_.data(), 3 * sizeof(double));
  put(&options_.include_planes, sizeof options_.include_planes);
  put(&options_.include_non_colliding, sizeof options_.include_non_colliding);
  put(&options_.prune, sizeof options_.prune);
  put(&options_.max_grid_cells, sizeof options_.max_grid_cells);
  put(&options_.min_grid_cell_m, sizeof options_.min_grid_cell_m);
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const PruningGrid>> memo;
  constexpr std::size_t kMaxEntries = 8;
  std::shared_ptr<const PruningGrid> grid;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = memo.find(key);
    if (it != memo.end()) grid = it->second;
  }
  if (grid == nullptr) {
    BuildPruningGrid();
    ++pruning_grid_builds;
    auto built = std::make_shared<PruningGrid>();
    built->origin_W = grid_origin_W_;
    built->cell_m = grid_cell_m_;
    built->size = grid_size_;
    built->offsets = offsets_;
    built->candidates = candidates_;
    const std::lock_guard<std::mutex> lock(mutex);
    if (memo.size() >= kMaxEntries) memo.clear();
    memo.emplace(std::move(key), std::move(built));
    return;
  }
  grid_origin_W_ = grid->origin_W;
  grid_cell_m_ = grid->cell_m;
  grid_size_ = grid->size;
  offsets_ = grid->offsets;
  candidates_ = grid->candidates;
}

void WorldGeometry::BuildPruningGrid() {
  offsets_.clear();
  candidates_.clear();
  grid_size_.setZero();
  // A handful of geoms is as fast without the grid.
  if (!options_.prune || geoms_.size() <= 4) return;
  const Eigen::Vector3d extent = bounds_max_W_ - bounds_min_W_;
  if (!extent.allFinite() || (extent.array() <= 0.0).any()) return;
  const double max_cells = std::max(1, options_.max_grid_cells);
  grid_cell_m_ = std::max(options_.min_grid_cell_m, std::cbrt(extent.prod() / max_cells));
  // Rounding up may exceed max_cells slightly; grow the cell until it fits.
  for (;;) {
    grid_size_ = (extent / grid_cell_m_).array().ceil().cast<int>().cwiseMax(1);
    if (grid_size_.cast<double>().prod() <= 1.5 * max_cells) break;
    grid_cell_m_ *= 1.1;
  }
  grid_origin_W_ = bounds_min_W_;
  const double half_diagonal = 0.5 * std::sqrt(3.0) * grid_cell_m_;
  const std::int64_t num_cells =
      static_cast<std::int64_t>(grid_size_.x()) * grid_size_.y() * grid_size_.z();
  offsets_.reserve(static_cast<std::size_t>(num_cells) + 1);
  offsets_.push_back(0);
  std::vector<std::pair<double, int>> cell_candidates;
  for (int z = 0; z < grid_size_.z(); ++z) {
    for (int y = 0; y < grid_size_.y(); ++y) {
      for (int x = 0; x < grid_size_.x(); ++x) {
        const Eigen::Vector3d centre =
            grid_origin_W_ + (Eigen::Vector3d(x, y, z).array() + 0.5).matrix() * grid_cell_m_;
        // Lipschitz: a geom farther than the nearest + 2 half diagonals at the centre cannot be
        // the nearest anywhere in the cell. The small slack absorbs rounding.
        const double threshold =
            NearestBestFirst(centre).distance + 2.0 * half_diagonal + 1e-9 * (1.0 + grid_cell_m_);
        cell_candidates.clear();
        for (std::size_t i = 0; i < geoms_.size(); ++i) {
          if (LowerBound(i, centre) > threshold) continue;
          const double d = ShapeSdf(geoms_[i], centre);
          if (d <= threshold) cell_candidates.emplace_back(d, static_cast<int>(i));
        }
        // Likely nearest first, so that the cheap bound can skip the costly ellipsoids.
        std::sort(cell_candidates.begin(), cell_candidates.end());
        for (const auto& [d, i] : cell_candidates) candidates_.push_back(i);
        offsets_.push_back(static_cast<int>(candidates_.size()));
      }
    }
  }
}

double WorldGeometry::mean_candidates_per_cell() const {
  if (offsets_.size() < 2) return 0.0;
  return static_cast<double>(candidates_.size()) / static_cast<double>(offsets_.size() - 1);
}

planner::OccupancyGrid WorldGeometry::Rasterize2D(double altitude_m, double resolution_m,
                                                  const Eigen::Vector3d& min_W,
                                                  const Eigen::Vector3d& max_W) const {
  return Rasterize(2, altitude_m, resolution_m, min_W, max_W);
}

planner::OccupancyGrid WorldGeometry::Rasterize2D(double altitude_m, double resolution_m) const {
  return Rasterize(2, altitude_m, resolution_m, bounds_min_W_, bounds_max_W_);
}

planner::OccupancyGrid WorldGeometry::Rasterize3D(double resolution_m, const Eigen::Vector3d& min_W,
                                                  const Eigen::Vector3d& max_W) const {
  return Rasterize(3, 0.0, resolution_m, min_W, max_W);
}

planner::OccupancyGrid WorldGeometry::Rasterize3D(double resolution_m) const {
  return Rasterize(3, 0.0, resolution_m, bounds_min_W_, bounds_max_W_);
}

planner::OccupancyGrid WorldGeometry::Rasterize(int dim, double altitude_m, double resolution_m,
                                                const Eigen::Vector3d& min_W,
                                                const Eigen::Vector3d& max_W) const {
  CheckRasterArgs(resolution_m, altitude_m, min_W, max_W, dim);
  const Eigen::Vector3i size = RasterSize(dim, resolution_m, min_W, max_W);
  Eigen::Vector3d origin = min_W;
  if (dim == 2) origin.z() = altitude_m;
  planner::OccupancyGrid grid(dim, origin, size, resolution_m, planner::kFree);
  // Blocks of cells are decided by distance at their centres, split only where undecided.
  Rasterizer raster{*this, grid, origin, resolution_m, altitude_m, dim == 2};
  if (!geoms_.empty()) raster.Fill(Eigen::Vector3i::Zero(), size);
  return grid;
}

}  // namespace quadloop::sim
