#pragma once
// LocalMap: the occupancy grid the closed loop keeps around the vehicle, a sliding window.
//
// The window is a square (2-D) or box (3-D) of side window_size_m centred near the vehicle. When
// the vehicle moves more than a quarter of the side away from the centre, the window is shifted
// by whole cells (its origin stays on the resolution lattice), keeping every cell the two windows
// share; cells that enter are kUnknown. Scans are inserted with planner/scan_insertion.h.
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "planner/occupancy_grid.h"
#include "planner/scan_insertion.h"

namespace quadloop::planner {

/// One collision geom of the vehicle as MarkBodyFree uses it, upright (the vehicle's attitude is
/// ignored): a vertical cylinder (round) of radius half_extents.x() and half height
/// half_extents.z(), or an axis-aligned box of half_extents, centred offset_m from the body
/// origin.
struct BodyPart {
  Eigen::Vector3d offset_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d half_extents_m{Eigen::Vector3d::Zero()};
  bool round = false;
};

class LocalMap {
 public:
  /// dim 2: a slice at altitude z_center_m; dim 3: height_m tall, centred at z_center_m.
  /// Throws std::invalid_argument for a non-positive size or resolution.
  LocalMap(int dim, double resolution_m, double window_size_m, double height_m, double z_center_m,
           const Eigen::Vector3d& center_W);

  /// Shifts the window if p_W is more than a quarter side from its centre (3-D: in z, from the
  /// centre KeepZWithin allows). Returns true if it moved.
  bool Follow(const Eigen::Vector3d& p_W);
  /// Whether Follow(p_W) would shift the window.
  bool WouldMove(const Eigen::Vector3d& p_W) const;
  /// Recentres the window on p_W (whole cells), keeping the overlap; in z on the nearest centre
  /// KeepZWithin allows.
  void Recenter(const Eigen::Vector3d& p_W);
  /// 3-D: from now on the window's z extent stays inside [lo_m, hi_m] where it fits (a range
  /// shorter than the window: the window is centred on it), the vehicle anywhere in it (a
  /// window 4 m tall in a world 4.5 m tall keeps the floor or the top in view, instead of
  /// following the vehicle out of the world). Not applied until the next Follow/Recenter.
  /// No effect in 2-D. Throws std::invalid_argument unless lo_m <= hi_m (finite).
  void KeepZWithin(double lo_m, double hi_m);

  /// Inserts one scan taken from from_W (rays: end points and hit flags; free_rays and skipped:
  /// which of them free cells, InsertScan in scan_insertion.h).
  void Insert(const Eigen::Vector3d& from_W, const std::vector<ScanRay>& rays,
              FreeRays free_rays = FreeRays::kEveryBeam, std::vector<ScanRay>* skipped = nullptr);
  /// Inserts scans[0, n) as one batch (InsertScanBatch in scan_insertion.h); returns the rays
  /// traced.
  long InsertBatch(const std::vector<SensorScan>& scans, std::size_t n) {
    return InsertScanBatch(&grid_, scans, n);
  }
  /// Marks the hits of a scan only (MarkHits in scan_insertion.h), end_cells as there.
  void MarkScanHits(const Eigen::Vector3d& from_W, const std::vector<ScanRay>& rays,
                    std::vector<long>* end_cells = nullptr) {
    MarkHits(&grid_, from_W, rays, end_cells);
  }
  /// The cells the vehicle's body occupies hold no obstacle: every kUnknown cell whose box
  /// intersects (closed sets) one of `parts` placed at body origin p_W becomes kFree; kFree and
  /// kOccupied cells are left as they are (a later hit still marks a cell occupied). The same
  /// grade of approximation as a ray freeing every cell it crosses: the body may touch only part
  /// of a cell. Returns the number of cells changed.
  long MarkBodyFree(const Eigen::Vector3d& p_W, const std::vector<BodyPart>& parts);

  /// The flight volume is known: every cell whose box is not inside the closed box [lo_W, hi_W]
  /// (2-D: x and y only; 1e-9 m of slack) becomes kOccupied, whatever it held (a ray through
  /// such a cell may have freed it since the last call). Touches only the cells outside the box
  /// (plus one test per row of the window). Returns the number of cells changed.
  long MarkOutsideOccupied(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W);

  const OccupancyGrid& grid() const { return grid_; }
  Eigen::Vector3d center() const;
  /// Number of cells that are not kUnknown.
  long KnownCells() const;

 private:
  // The centre height the window takes for a vehicle at z (KeepZWithin's range applied).
  double CenterZFor(double z) const;

  OccupancyGrid grid_;
  double z_center_m_;
  double z_lo_m_ = -std::numeric_limits<double>::infinity();
  double z_hi_m_ = std::numeric_limits<double>::infinity();
};

}  // namespace quadloop::planner
