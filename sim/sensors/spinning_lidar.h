#pragma once
// Multi-beam spinning lidar (Velodyne VLP-16 / Ouster OS1 class) fixed to the vehicle body:
// `channels` lasers at evenly spaced elevations above the sensor site's x-y plane, each sampled at
// evenly spaced azimuths over a full turn, all at one instant. The same pruned ray casting as the
// planar Lidar (sim/sensors/ray_caster.h), so Scan equals ScanWithMjRay (one mj_ray per beam) to
// the last bit before noise; `quadloop bench lidar` prints the speed ratio,
// test/sim/sensors/spinning_lidar_test.cc checks the agreement.
#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "sim/scenario/lidar_config.h"
#include "sim/sensors/lidar.h"
#include "sim/sensors/ray_caster.h"

namespace quadloop::sim {

/// Spinning lidar over a MuJoCo model.
///
/// Beam layout: beam index = channel * azimuth_beams + j; channel c at elevation
/// elevation_min + c * (elevation_max - elevation_min) / (channels - 1) (one channel: their
/// mean), azimuth j at -180 deg + j * 360 deg / azimuth_beams, from sensor +x towards +y. The
/// beam direction in the sensor frame is (cos e cos a, cos e sin a, sin e). Output: a LidarScan
/// whose beams carry angle (azimuth) and elevation; the other fields as for the planar Lidar.
///
/// Culling, once per scan and per visible geom: its bounding sphere gives an elevation interval
/// (the cone it subtends) and, with the box around boxes, cylinders, capsules and ellipsoids, an
/// azimuth interval (the arc of the box's projection on the x-y plane, ArcOfPoints) and an
/// elevation bound from the box's height and horizontal distance; the channels it can meet get
/// that azimuth interval as candidates, with the larger of the sphere's and the box's distance
/// bounds. Planes and hfields: every beam.
///
/// Noise: range = range_true + N(0, noise_sigma) from the sensor's own std::mt19937_64, one draw
/// per hit beam in beam order. Throws std::invalid_argument from the constructor for an invalid
/// config, site or body id. The model must outlive the sensor.
class SpinningLidar {
 public:
  SpinningLidar(const mjModel* m, const SpinningLidarConfig& config, int site_id,
                int vehicle_root_body, std::uint64_t seed);
  SpinningLidar(const SpinningLidar&) = delete;
  SpinningLidar& operator=(const SpinningLidar&) = delete;

  /// The fast scan; fills *out (resized to num_beams()). Not thread-safe (scratch, RNG).
  void Scan(const mjData* d, LidarScan* out);
  /// The reference scan: one mj_ray per beam; same output, same noise model, same RNG.
  void ScanWithMjRay(const mjData* d, LidarScan* out);

  const SpinningLidarConfig& config() const { return config_; }
  double period() const { return 1.0 / config_.rate_hz; }  // s between scans
  int num_beams() const { return channels_ * azimuths_; }
  int channels() const { return channels_; }
  int azimuth_beams() const { return azimuths_; }
  double elevation(int channel) const { return elevation_[channel]; }  // rad
  /// Candidate (geom, beam range) pairs of the last fast scan (how much the culling left).
  int last_candidates() const { return caster_->num_candidates(); }

 private:
  void BeginScan(const mjData* d, LidarScan* out);
  void CullGeom(const mjData* d, int k);
  void FinishScan(LidarScan* out);

  const mjModel* m_;
  SpinningLidarConfig config_;
  int site_id_;
  int vehicle_root_body_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::unique_ptr<PrunedRayCaster> caster_;
  int channels_ = 0, azimuths_ = 0;
  AngleFan azimuth_fan_;
  std::vector<double> elevation_;  // rad, per channel
  std::vector<double> dir_S_;      // 3 x beams, sensor frame
};

}  // namespace quadloop::sim
