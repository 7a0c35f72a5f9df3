#pragma once
// The `lidar:` section of a scenario (sim/lidar.h has the sensor).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "config/param.h"

namespace quadloop::sim {

/// Which range sensor the closed loop flies with.
enum class LidarModel {
  kAuto,    // planar in 2-D planning, vlp16 in 3-D planning (loop.planning_dim)
  kPlanar,  // the planar scanner of this section (sim/sensors/lidar.h)
  kVlp16,   // the multi-beam spinning lidar of the lidar3d section (sim/sensors/spinning_lidar.h)
};
inline const auto& EnumNames(LidarModel) {
  static constexpr config::EnumName<LidarModel> kNames[] = {
      {LidarModel::kAuto, "auto"}, {LidarModel::kPlanar, "planar"}, {LidarModel::kVlp16, "vlp16"}};
  return kNames;
}

/// `lidar:` section of the scenario YAML (keys declared in Serialize). Defaults: Hokuyo UTM-30LX.
struct LidarConfig {
  LidarModel model = LidarModel::kAuto;
  double rate_hz = 40.0;
  double fov_deg = 270.0;
  double yaw_offset_deg = 0.0;
  int beams = 1081;
  double range_min = 0.1;
  double range_max = 30.0;
  double noise_sigma_near = 0.01;
  double noise_sigma_far = 0.03;
  double noise_switch_range = 10.0;
  bool enabled = true;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("model", &model,
             {"", "",
              "sensor of the closed loop: auto = planar when loop.planning_dim is 2, vlp16 when "
              "3; planar = this section's scanner; vlp16 = the lidar3d section's"});
    a->Visit("rate_hz", &rate_hz,
             {"Hz", "(0, 1000]", "scans per second; the closed loop scans at this rate"});
    a->Visit("fov_deg", &fov_deg,
             {"deg", "(0, 360]", "field of view, centred on yaw_offset_deg from sensor +x"});
    a->Visit("yaw_offset_deg", &yaw_offset_deg,
             {"deg", "[-180, 180]",
              "where the field of view points: its centre, counter-clockwise from the body "
              "heading (sensor +x) about sensor z; the map learns only what the beams cover"});
    a->Visit("beams", &beams,
             {"", "[1, 100000]",
              "beams per scan, evenly spaced over fov_deg (first at yaw_offset - fov/2, last at "
              "yaw_offset + fov/2)"});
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

/// `lidar3d:` section: a multi-beam spinning lidar (sim/sensors/spinning_lidar.h). Defaults: the
/// Velodyne VLP-16 (Puck) data sheet (Velodyne LiDAR doc. 63-9229; VLP-16 User Manual 63-9243
/// Rev. D, 2018, "Specifications"): 16 channels, vertical FOV +-15 deg (2 deg apart), 360 deg
/// horizontal at 0.1-0.4 deg for 5-20 Hz (0.2 deg at 10 Hz), range up to 100 m, range accuracy
/// up to +-3 cm (typical; taken as the noise sigma). range_min is not on the data sheet.
struct SpinningLidarConfig {
  double rate_hz = 10.0;
  int channels = 16;
  double elevation_min_deg = -15.0;
  double elevation_max_deg = 15.0;
  double azimuth_resolution_deg = 0.2;
  double range_min = 0.1;
  double range_max = 100.0;
  double noise_sigma = 0.03;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("rate_hz", &rate_hz,
             {"Hz", "(0, 1000]",
              "turns (scans) per second; VLP-16 data sheet: 5 to 20 Hz, default 10 Hz"});
    a->Visit("channels", &channels,
             {"", "[1, 256]",
              "lasers, evenly spaced from elevation_min_deg to elevation_max_deg; VLP-16: 16"});
    a->Visit("elevation_min_deg", &elevation_min_deg,
             {"deg", "[-90, 90]", "lowest channel above the sensor x-y plane; VLP-16: -15"});
    a->Visit("elevation_max_deg", &elevation_max_deg,
             {"deg", "[-90, 90]",
              "highest channel; > elevation_min_deg when channels > 1; VLP-16: +15"});
    a->Visit("azimuth_resolution_deg", &azimuth_resolution_deg,
             {"deg", "[0.01, 360]",
              "azimuth step, beams per channel = round(360 / step); VLP-16 data sheet: 0.1 to "
              "0.4 (0.2 at 10 Hz)"});
    a->Visit("range_min", &range_min, {"m", ">= 0", "nearer returns are invalid; < range_max"});
    a->Visit("range_max", &range_max,
             {"m", "(0, 1000]", "no return farther than this; VLP-16 data sheet: up to 100 m"});
    a->Visit("noise_sigma", &noise_sigma,
             {"m", "[0, 1]",
              "Gaussian range noise; VLP-16 data sheet: range accuracy up to +-3 cm (typical)"});
  }
  /// Beams per channel (one turn, no beam repeated).
  int azimuth_beams() const;
  /// Throws std::invalid_argument "<key>: <value>: allowed <range>".
  void Validate() const;
};

}  // namespace quadloop::sim
