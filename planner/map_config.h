// MapConfig: the `map:` section of a scenario YAML (the occupancy map the closed loop builds from
// lidar scans). Keys declared once in Serialize (config/param.h); Validate() enforces their
// ranges and the cross-key limits, throwing std::invalid_argument("<key>: <value>: allowed ...").
// How unknown cells are planned through is the planner's key, planner.unknown_is_occupied.
#pragma once

#include <cmath>
#include <limits>

#include "config/param.h"
#include "planner/scan_insertion.h"

namespace quadloop::planner {

/// A switch whose auto setting depends on the planning dimension (map.body_free, map.fence).
enum class AutoOnOff {
  kAuto,  // on for 3-D planning, off for 2-D
  kOn,
  kOff,
};
inline const auto& EnumNames(AutoOnOff) {
  static constexpr config::EnumName<AutoOnOff> kNames[] = {
      {AutoOnOff::kAuto, "auto"}, {AutoOnOff::kOn, "on"}, {AutoOnOff::kOff, "off"}};
  return kNames;
}
/// `map.body_free`: whether the cells the vehicle's body occupies count as observed free
/// (LocalMap::MarkBodyFree at every scan).
using BodyFree = AutoOnOff;

/// The switch resolved for a planning dimension (2 or 3).
inline bool SwitchOn(AutoOnOff s, int planning_dim) {
  return s == AutoOnOff::kOn || (s == AutoOnOff::kAuto && planning_dim == 3);
}

/// `map.free_rays`: which beams of a scan free the cells they cross (scan_insertion.h, FreeRays).
enum class FreeRaysRule {
  kEveryBeam,      // every scan, every beam
  kOnePerEndCell,  // every scan, the first beam per last cell (FreeRays::kOnePerEndCell)
  kFullAtReplan,   // kOnePerEndCell, and before each re-plan the latest scan's other beams
  kBatchAtReplan,  // hits at every scan; free cells of the scans since the last insertion in one
                   // batch (InsertScanBatch) when the map is read
};
inline const auto& EnumNames(FreeRaysRule) {
  static constexpr config::EnumName<FreeRaysRule> kNames[] = {
      {FreeRaysRule::kEveryBeam, "every_beam"},
      {FreeRaysRule::kOnePerEndCell, "one_per_end_cell"},
      {FreeRaysRule::kFullAtReplan, "full_at_replan"},
      {FreeRaysRule::kBatchAtReplan, "batch_at_replan"}};
  return kNames;
}

struct MapConfig {
  double resolution = 0.1;
  double window_size_m = 24.0;
  double height_m = 4.0;
  BodyFree body_free = BodyFree::kAuto;
  AutoOnOff fence = AutoOnOff::kAuto;
  FreeRaysRule free_rays = FreeRaysRule::kBatchAtReplan;
  double distance_cap_m = config::AutoValue();

  /// distance_cap_m resolved for a planning dimension: auto = exact (+infinity) in 2-D, 1 m in
  /// 3-D.
  double DistanceCapM(int planning_dim) const {
    if (!config::IsAuto(distance_cap_m)) return distance_cap_m;
    return planning_dim == 3 ? 1.0 : std::numeric_limits<double>::infinity();
  }

  /// body_free and fence resolved for a planning dimension (2 or 3).
  bool BodyFreeOn(int planning_dim) const { return SwitchOn(body_free, planning_dim); }
  bool FenceOn(int planning_dim) const { return SwitchOn(fence, planning_dim); }

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("resolution", &resolution, {"m", "[0.01, 2]", "cell side"});
    a->Visit("window_size_m", &window_size_m,
             {"m", "[1, 1000]",
              "side of the square sliding window around the vehicle that the closed loop plans "
              "in; >= 4 * resolution"});
    a->Visit("height_m", &height_m,
             {"m", "(0, 100]", "vertical extent of 3-D maps; >= resolution"});
    a->Visit("body_free", &body_free,
             {"", "",
              "cells the vehicle's collision geoms (upright) intersect count as observed free "
              "at every scan (the vehicle is there): auto = on for 3-D planning (a +-15 deg "
              "multi-beam lidar never sees the cells just below and above the vehicle), off "
              "for 2-D (the flights of the 2-D studies, unchanged)"});
    a->Visit("fence", &fence,
             {"", "",
              "cells outside the world's bounds (its quadloop_bounds box, the fly-away box) are "
              "occupied at every scan (LocalMap::MarkOutsideOccupied), and a 3-D window stays "
              "inside the bounds' z range where it fits (LocalMap::KeepZWithin): the flight "
              "volume is known beforehand, so no plan leaves it and the floor or the top stays "
              "in view (windows.xml: its walls end at the bounds' top, 4 m, open sky above); "
              "auto = on for 3-D planning, off for 2-D (it stands in for wall cells not yet "
              "seen, which changes 2-D flights: the 2-D studies were flown without it)"});
    a->Visit("free_rays", &free_rays,
             {"", "",
              "which beams of a scan free the cells they cross (hits are marked either way): "
              "every_beam; one_per_end_cell = of the beams whose last cell in the window is the "
              "same, only the first (OctoMap's discretize: a subset of the free cells, 0.5 % "
              "fewer per planar scan and 1.4 % per VLP-16 scan, for about a third of the ray "
              "steps; the cells missed, far out between the beams kept, stay unknown until a "
              "later scan crosses them); full_at_replan = one_per_end_cell, and before each "
              "re-plan the latest scan's other beams, so that the map every plan is made on "
              "holds every beam of the latest scan (the flights before session 16 were flown "
              "with every_beam); batch_at_replan = hits at every scan, and the free cells of the "
              "scans since the last insertion in one batch when the map is read (each re-plan, "
              "a window move, the seen-path meter entering a cell not yet free): every beam of "
              "the latest scan, and of the older ones, newest first, one beam per last cell not "
              "yet traced in the batch (planar scans: about a quarter of full_at_replan's ray "
              "steps; the corridor flights of full_at_replan, unchanged; session 17)"});
    a->Visit(
        "distance_cap_m", &distance_cap_m,
        {"m", "auto or > 0",
         "the planning map's distance field holds min(distance, cap) (whole cells, raised to "
         "planner.robot_radius + one cell): a min-plus filter, faster than the exact "
         "transform (3-D window: about 8 ms instead of 17 ms per re-plan at 1 m); the inflation, "
         "the escape check and the collision cost's field (capped at d_thr + one cell) are "
         "exact, the search's clearance shortcut is weaker beyond it, and the plans' logged "
         "min_clearance_m is capped; auto = exact in 2-D (the 2-D studies' plans.csv, "
         "unchanged), 1 m in 3-D; 1000: exact"});
  }

  void Validate() const {
    using config::FailValue;
    using config::FormatValue;
    config::CheckParams(*this);
    if (window_size_m < 4.0 * resolution) {
      FailValue("window_size_m", FormatValue(window_size_m), ">= 4 * resolution");
    }
    if (height_m < resolution) FailValue("height_m", FormatValue(height_m), ">= resolution");
    // Cells in a window must stay addressable by OccupancyGrid (int per axis, <= 2^32 total).
    const double cells = std::pow(window_size_m / resolution, 2) * (height_m / resolution);
    if (cells > 4e9) {
      FailValue("window_size_m", FormatValue(window_size_m),
                "(window/resolution)^2 * height/resolution <= 4e9 cells");
    }
  }
};

}  // namespace quadloop::planner
