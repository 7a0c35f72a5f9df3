#pragma once
// The `lidar:` section of a scenario (sim/lidar.h has the sensor).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "config/param.h"

namespace quadloop::sim {

/// `lidar:` section of the scenario YAML (keys declared in Serialize). Defaults: Hokuyo UTM-30LX.
struct LidarConfig {
  double rate_hz = 40.0;
  double fov_deg = 270.0;
  int beams = 1081;
  double range_min = 0.1;
  double range_max = 30.0;
  double noise_sigma_near = 0.01;
  double noise_sigma_far = 0.03;
  double noise_switch_range = 10.0;
  bool enabled = true;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("rate_hz", &rate_hz,
             {"Hz", "(0, 1000]", "scans per second; the closed loop scans at this rate"});
    a->Visit("fov_deg", &fov_deg, {"deg", "(0, 360]", "field of view centred on sensor +x"});
    a->Visit("beams", &beams,
             {"", "[1, 100000]",
              "beams per scan, evenly spaced over fov_deg (first at -fov/2, last at +fov/2)"});
    a->Visit("range_min", &range_min, {"m", ">= 0", "nearer returns are invalid; < range_max"});
    a->Visit("range_max", &range_max,
             {"m", "(0, 1000]", "no return farther than this (reported as range_max, flagged)"});
    a->Visit("noise_sigma_near", &noise_sigma_near,
             {"m", "[0, 1]", "Gaussian range noise up to noise_switch_range"});
    a->Visit("noise_sigma_far", &noise_sigma_far,
             {"m", "[0, 1]", "Gaussian range noise beyond noise_switch_range"});
    a->Visit("noise_switch_range", &noise_switch_range,
             {"m", "[0, 1000]", "true range where the noise switches from near to far"});
    a->Visit("enabled", &enabled,
             {"", "", "false: the closed loop takes no scans (no map: it flies blind)"});
  }
  /// Throws std::invalid_argument "<key>: <value>: allowed <range>".
  void Validate() const;
};

}  // namespace quadloop::sim
