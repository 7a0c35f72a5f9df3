// MapConfig: the `map:` section of a scenario YAML (the occupancy map the closed loop builds from
// lidar scans). Keys declared once in Serialize (config/param.h); Validate() enforces their
// ranges and the cross-key limits, throwing std::invalid_argument("<key>: <value>: allowed ...").
// How unknown cells are planned through is the planner's key, planner.unknown_is_occupied.
#pragma once

#include <cmath>

#include "config/param.h"

namespace quadloop::planner {

/// `map.body_free`: whether the cells the vehicle's body occupies count as observed free
/// (LocalMap::MarkBodyFree at every scan).
enum class BodyFree {
  kAuto,  // on for 3-D planning, off for 2-D
  kOn,
  kOff,
};
inline const auto& EnumNames(BodyFree) {
  static constexpr config::EnumName<BodyFree> kNames[] = {
      {BodyFree::kAuto, "auto"}, {BodyFree::kOn, "on"}, {BodyFree::kOff, "off"}};
  return kNames;
}

struct MapConfig {
  double resolution = 0.1;
  double window_size_m = 24.0;
  double height_m = 4.0;
  BodyFree body_free = BodyFree::kAuto;

  /// body_free resolved for a planning dimension (2 or 3).
  bool BodyFreeOn(int planning_dim) const {
    return body_free == BodyFree::kOn || (body_free == BodyFree::kAuto && planning_dim == 3);
  }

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
