#pragma once
// WorldGeometry: the static world's geoms, cached once, with an exact signed distance query and
// rasterisation to planner occupancy grids ("ground truth" maps and clearance logging).
//
// Distance model, per MuJoCo geom type (all exact signed distance functions, negative inside,
// hence 1-Lipschitz, which the pruning below relies on):
//   sphere, capsule, cylinder (finite, with flat caps), box: closed-form exact SDF.
//   ellipsoid: exact distance to the surface by Eberly's robust bisection ("Distance from a Point
//     to an Ellipse, an Ellipsoid, or a Hyperellipsoid"), to ~1e-12 relative.
//   plane: the half-space below the plane (geom z < 0 is inside); skipped unless
//     WorldGeometryOptions::include_planes, because the ground is not an obstacle for the clearance
//     we log (the vehicle takes off from it).
//   mesh, hfield: replaced by their oriented bounding box in the geom frame (mesh vertices; hfield
//     x, y, z_top, z_bottom). The box contains the geom, so the distance is a LOWER bound of the
//     true one: clearance is under-estimated, never over-estimated (conservative), and occupancy
//     may be over-marked. Geom::bounding_box_only says so per geom.
//
// Pruning (WorldGeometryOptions::prune, default on; off = brute force over all geoms, same
// answer): a uniform grid over the world's bounds stores, per cell with centre c and half
// diagonal h, the geoms g with d_g(c) <= min_k d_k(c) + 2h. Because every d_g is 1-Lipschitz, no
// other geom can be the nearest anywhere in the cell, so a query evaluates only these candidates
// (typically 1..5). Outside the grid a two-pass best-first scan over axis-aligned bounding-box
// lower bounds is used. Both give the same value as brute force (tested).
//
// Thread safety: all const members are safe to call concurrently (no mutable state).
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "planner/occupancy_grid.h"

struct mjModel_;
struct mjData_;

namespace quadloop::sim {

class Simulator;

struct WorldGeometryOptions {
  bool include_planes = false;         // planes as half-space obstacles (ground is not, by default)
  bool include_non_colliding = false;  // geoms with contype = conaffinity = 0 (visual only)
  bool prune = true;                   // spatial grid / best-first pruning (false: brute force)
  int max_grid_cells = 1 << 16;        // pruning grid size limit, cells
  double min_grid_cell_m = 0.25;       // pruning grid smallest cell side, m
};

/// Result of a nearest-geom query.
struct GeomDistance {
  double distance = 0.0;  // signed distance to the nearest surface, m (negative inside); +inf if
                          // the world has no geom
  int geom = -1;          // MuJoCo geom id of the nearest geom, -1 if none
};

class WorldGeometry {
 public:
  enum class Shape { kSphere, kCapsule, kCylinder, kBox, kEllipsoid, kPlane };

  /// One cached static geom, world frame.
  struct Geom {
    int id = -1;                                        // MuJoCo geom id
    std::string name;                                   // geom name ("geom<id>" if unnamed)
    Shape shape = Shape::kBox;                          // shape the distance is computed for
    bool bounding_box_only = false;                     // mesh/hfield replaced by its box
    Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};       // centre of the shape, world, m
    Eigen::Matrix3d R_WG{Eigen::Matrix3d::Identity()};  // shape-to-world rotation
    // m: sphere (r, 0, 0); capsule, cylinder (r, half length along local z, 0); box half
    // extents; ellipsoid radii sorted descending (R_WG's columns permuted alike); plane zeros.
    Eigen::Vector3d size{Eigen::Vector3d::Zero()};
    Eigen::Vector3d aabb_min_W{Eigen::Vector3d::Zero()};  // world axis-aligned bounds, m
    Eigen::Vector3d aabb_max_W{Eigen::Vector3d::Zero()};  // (+-inf for planes)
  };

  /// Caches every geom of `m` for which `exclude(g)` is false, at the poses in `d` (kinematics
  /// must be current, e.g. after mj_forward). bounds_min/max: the region queried most (pruning
  /// grid) and the default raster bounds, m. Throws WorldError naming the geom if a kept geom is
  /// not static (its body is not welded to the world) or has an unknown type.
  WorldGeometry(const mjModel_* m, const mjData_* d, const std::function<bool(int)>& exclude,
                const Eigen::Vector3d& bounds_min_W, const Eigen::Vector3d& bounds_max_W,
                const WorldGeometryOptions& options = {});
  /// The world of a simulator: all geoms but the vehicle's (Simulator::IsVehicleGeom), bounds
  /// from Simulator::world() (the world's quadloop_bounds).
  explicit WorldGeometry(const Simulator& sim, const WorldGeometryOptions& options = {});

  /// Signed Euclidean distance from p_W (world, m) to the nearest geom surface, m; negative
  /// inside a geom; +infinity if there is no geom.
  double Distance(const Eigen::Vector3d& p_W) const { return Nearest(p_W).distance; }
  /// Distance and id of the nearest geom (ties: either).
  GeomDistance Nearest(const Eigen::Vector3d& p_W) const;
  /// MuJoCo id of the nearest geom, -1 if there is none.
  int NearestGeom(const Eigen::Vector3d& p_W) const { return Nearest(p_W).geom; }
  /// True if p_W is inside or on some geom (Distance <= 0).
  bool Inside(const Eigen::Vector3d& p_W) const { return Distance(p_W) <= 0.0; }
  /// Reference answer: every geom evaluated, no pruning.
  GeomDistance NearestBruteForce(const Eigen::Vector3d& p_W) const;
  /// Signed distance from p_W to one cached geom (index into geoms()), m.
  double GeomSignedDistance(std::size_t index, const Eigen::Vector3d& p_W) const;

  /// 2-D grid of the horizontal slice at altitude_m (world z, m), cells of resolution_m (m)
  /// covering [min_W, max_W] in x, y (z of the corners ignored; origin().z() = altitude).
  /// A cell is kOccupied iff its square (at that altitude) overlaps some geom, decided
  /// conservatively: every cell that overlaps a geom is occupied, and a free-space cell is marked
  /// only if its square comes within resolution_m * sqrt(2) / 2^(kRefineLevels+1) of a geom
  /// (sub-cell refinement of the distance query). Everything else is kFree. The grid the planner
  /// should see as ground truth. Throws std::invalid_argument for a resolution <= 0, a
  /// non-finite altitude, or max_W not above min_W.
  planner::OccupancyGrid Rasterize2D(double altitude_m, double resolution_m,
                                     const Eigen::Vector3d& min_W,
                                     const Eigen::Vector3d& max_W) const;
  /// Same over the default bounds (bounds_min() .. bounds_max()).
  planner::OccupancyGrid Rasterize2D(double altitude_m, double resolution_m) const;
  /// 3-D grid over [min_W, max_W], cubes of resolution_m; same occupancy rule with cubes
  /// (margin resolution_m * sqrt(3) / 2^(kRefineLevels+1)).
  planner::OccupancyGrid Rasterize3D(double resolution_m, const Eigen::Vector3d& min_W,
                                     const Eigen::Vector3d& max_W) const;
  planner::OccupancyGrid Rasterize3D(double resolution_m) const;

  /// Sub-cell refinement depth of the rasterisers.
  static constexpr int kRefineLevels = 3;

  const std::vector<Geom>& geoms() const { return geoms_; }
  const Eigen::Vector3d& bounds_min() const { return bounds_min_W_; }
  const Eigen::Vector3d& bounds_max() const { return bounds_max_W_; }
  const WorldGeometryOptions& options() const { return options_; }
  /// Pruning grid cells per axis (zero if there is no grid) and mean candidates per cell.
  const Eigen::Vector3i& prune_grid_size() const { return grid_size_; }
  double mean_candidates_per_cell() const;
  /// Pruning grids built so far in this process; a WorldGeometry of a world, bounds and options
  /// seen before takes that grid (a memo; same grid, so same answers).
  static long PruningGridBuilds();

 private:
  GeomDistance NearestBestFirst(const Eigen::Vector3d& p_W) const;
  double LowerBound(std::size_t index, const Eigen::Vector3d& p_W) const;
  void BuildPruningGrid();
  void BuildPruningGridMemo();
  planner::OccupancyGrid Rasterize(int dim, double altitude_m, double resolution_m,
                                   const Eigen::Vector3d& min_W,
                                   const Eigen::Vector3d& max_W) const;

  WorldGeometryOptions options_;
  std::vector<Geom> geoms_;
  Eigen::Vector3d bounds_min_W_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d bounds_max_W_{Eigen::Vector3d::Zero()};
  // Pruning grid of cubes: cell (i, j, k) covers grid_origin_W_ + [i, i+1) * grid_cell_m_ per
  // axis; its candidates are candidates_[offsets_[idx] .. offsets_[idx + 1]) (indices into geoms_).
  Eigen::Vector3d grid_origin_W_{Eigen::Vector3d::Zero()};
  double grid_cell_m_ = 1.0;
  Eigen::Vector3i grid_size_{Eigen::Vector3i::Zero()};
  std::vector<int> offsets_;
  std::vector<int> candidates_;
};

}  // namespace quadloop::sim
