#pragma once
// Planar scanning lidar (Hokuyo UTM-30LX class) fixed to the vehicle body: beams lie in the x-y
// plane of a MuJoCo site and tilt with the vehicle. Two scanners over the same model that agree
// to the last bit before noise: Lidar::Scan (angular culling + mju_rayGeom on the candidates of
// each beam) and Lidar::ScanWithMjRay (the reference: one mj_ray per beam). See
// `quadloop bench lidar` for the speed ratio, test/sim/lidar_test.cc for the agreement.
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "config/param.h"
#include "sim/scenario/lidar_config.h"
#include "sim/sensors/ray_caster.h"

namespace quadloop::sim {

/// One beam of a scan. Frames: S = sensor (the site), W = world.
struct LidarBeam {
  double angle = 0.0;       // rad, in the scan plane from sensor +x towards +y,
                            // yaw_offset + [-fov/2, fov/2]
  double elevation = 0.0;   // rad, above the sensor x-y plane (0 for the planar lidar)
  double range = 0.0;       // m, measured: range_true + noise, clamped to [range_min,
                            // range_max]; range_max when !hit
  double range_true = 0.0;  // m, exact distance to the nearest surface, before noise;
                            // range_max when nothing within range_max; may be < range_min
                            // (then too_near)
  bool hit = false;         // a return with range_min <= range_true <= range_max
  bool too_near = false;    // a surface nearer than range_min (!hit, range = range_max)
  int geom_id = -1;         // MuJoCo geom of the nearest surface within range_max, else -1
  Eigen::Vector3d dir_W{Eigen::Vector3d::Zero()};    // unit beam direction, world
  Eigen::Vector3d point_W{Eigen::Vector3d::Zero()};  // p_WS + range * dir_W, world, m (the
                                                     // measured end point; max range if !hit)
};

/// One scan: all beams at one instant (the sensor is modelled as sweeping instantaneously).
struct LidarScan {
  double time = 0.0;                                  // s, mjData::time of the scan
  Eigen::Vector3d p_WS{Eigen::Vector3d::Zero()};      // sensor origin, world, m
  Eigen::Matrix3d R_WS{Eigen::Matrix3d::Identity()};  // sensor-to-world rotation
  std::vector<LidarBeam> beams;                       // config.beams, by increasing angle
  int num_hits = 0;                                   // beams with hit
};

/// Planar lidar over a MuJoCo model.
///
/// Inputs: an mjData whose kinematics are current (after mj_forward, mj_step or mj_kinematics):
/// the sensor pose is site_xpos/site_xmat of the site, geom poses are geom_xpos/geom_xmat.
/// The scan plane is the site's x-y plane, beam 0 at angle yaw_offset - fov/2 (right, looking
/// along the field of view's centre; yaw_offset 0: along +x).
///
/// What a beam sees is exactly what mj_ray(m, d, p, dir, geomgroup=NULL, flg_static=1,
/// bodyexclude, ...) sees: every geom except those of the vehicle's body subtree, geoms whose
/// rgba alpha is 0 (no material) and geoms whose material alpha is 0. mj_ray can exclude one
/// body only; for a vehicle with child bodies (models/pelican.xml has a `lidar` child body)
/// the reference ScanWithMjRay runs mj_ray on a private copy of the model in which the geoms of
/// the vehicle's child bodies are made invisible (alpha 0, no material), so it still costs one
/// mj_ray per beam and still excludes the whole vehicle. Geom visibility (rgba, material) is
/// read at construction: changing it afterwards in the model is not seen by Scan.
///
/// Noise: range = range_true + N(0, sigma), sigma = noise_sigma_near for range_true <=
/// noise_switch_range, else noise_sigma_far; drawn from the Lidar's own std::mt19937_64 (seeded
/// in the constructor), one draw per hit beam, in beam order.
///
/// Throws std::invalid_argument from the constructor for an invalid config, site or body id.
/// The model must outlive the Lidar.
class Lidar {
 public:
  /// site_id: sensor frame (x forward, scan plane = site x-y plane). vehicle_root_body: root of
  /// the vehicle's body subtree (> 0), all of whose geoms are never hit. seed: noise RNG seed.
  Lidar(const mjModel* m, const LidarConfig& config, int site_id, int vehicle_root_body,
        std::uint64_t seed);
  ~Lidar();
  Lidar(const Lidar&) = delete;
  Lidar& operator=(const Lidar&) = delete;

  /// The fast scan. Fills *out (resized to config().beams). Not thread-safe (scratch, RNG).
  /// Once per scan, each visible geom is culled against the scan plane and range_max with its
  /// bounding sphere, and for boxes, cylinders, capsules and ellipsoids spanning more than a
  /// few beams, with the polygon where its bounding box cuts the plane; what is left gives the
  /// beams it can hit (an angular interval, padded by one beam, split at the +-180 deg wrap;
  /// every beam if the cut surrounds the sensor; planes and hfields: every beam) and a lower
  /// bound on the hit distance. Candidates are then visited nearest bound first and a beam
  /// skips a geom whose bound is beyond the beam's current nearest hit; the rest call the same
  /// mju_rayGeom / mj_rayMesh / mj_rayHfield that mj_ray calls, on the same inputs, so ranges
  /// equal ScanWithMjRay's bit for bit (equal distances go to the lower geom id, as in mj_ray).
  /// Geom poses are read from d every scan, so moving and mocap geoms are handled too.
  void Scan(const mjData* d, LidarScan* out);
  /// The reference scan: one mj_ray per beam; same output, same noise model, same RNG.
  void ScanWithMjRay(const mjData* d, LidarScan* out);

  const LidarConfig& config() const { return config_; }
  double period() const { return 1.0 / config_.rate_hz; }  // s between scans
  int site_id() const { return site_id_; }
  int vehicle_root_body() const { return vehicle_root_body_; }
  /// True if geom g belongs to the vehicle's body subtree (never hit).
  bool IsVehicleGeom(int g) const;
  /// Number of geoms the fast scan considers (visible, not the vehicle's).
  int num_candidate_geoms() const { return caster_->num_visible(); }

 private:
  // Construction stages, in order.
  void CheckArguments();
  void PrecomputeBeams();

  AngleFan Fan() const;
  double BeamAngle(int i) const;  // rad, from sensor +x (lidar.yaw_offset_deg included)
  // Scan stages: culling adds candidates to the caster, which then traces them.
  void CullGeom(const mjData* d, int k, const AngleFan& fan);  // k: the caster's visible geom
  void CullBox(const mjData* d, int g, const double v[3], const double* box, const AngleFan& fan);

  // Sensor pose and beam directions in world, shared by both scans so inputs are identical.
  void BeginScan(const mjData* d, LidarScan* out);
  // Apply range limits and noise to the caster's nearest hits, fill beams.
  void FinishScan(LidarScan* out);

  const mjModel* m_;
  LidarConfig config_;
  int site_id_;
  int vehicle_root_body_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::unique_ptr<PrunedRayCaster> caster_;  // visible geoms, candidates, nearest hits
  std::vector<double> cos_, sin_;            // per beam, of the beam angle
};

}  // namespace quadloop::sim
