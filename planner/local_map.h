#pragma once
// LocalMap: the occupancy grid the closed loop keeps around the vehicle, a sliding window.
//
// The window is a square (2-D) or box (3-D) of side window_size_m centred near the vehicle. When
// the vehicle moves more than a quarter of the side away from the centre, the window is shifted
// by whole cells (its origin stays on the resolution lattice), keeping every cell the two windows
// share; cells that enter are kUnknown. Scans are inserted with planner/scan_insertion.h.
#include <Eigen/Core>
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

  /// Shifts the window if p_W is more than a quarter side from its centre. Returns true if it
  /// moved.
  bool Follow(const Eigen::Vector3d& p_W);
  /// Recentres the window on p_W (whole cells), keeping the overlap.
  void Recenter(const Eigen::Vector3d& p_W);

  /// Inserts one scan taken from from_W (rays: end points and hit flags).
  void Insert(const Eigen::Vector3d& from_W, const std::vector<ScanRay>& rays);
  /// The cells the vehicle's body occupies hold no obstacle: every kUnknown cell whose box
  /// intersects (closed sets) one of `parts` placed at body origin p_W becomes kFree; kFree and
  /// kOccupied cells are left as they are (a later hit still marks a cell occupied). The same
  /// grade of approximation as a ray freeing every cell it crosses: the body may touch only part
  /// of a cell. Returns the number of cells changed.
  long MarkBodyFree(const Eigen::Vector3d& p_W, const std::vector<BodyPart>& parts);

  const OccupancyGrid& grid() const { return grid_; }
  Eigen::Vector3d center() const;
  /// Number of cells that are not kUnknown.
  long KnownCells() const;

 private:
  OccupancyGrid grid_;
  double z_center_m_;
};

}  // namespace quadloop::planner
