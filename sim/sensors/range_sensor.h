#pragma once
// The range sensor the closed loop flies with: the planar Lidar or the SpinningLidar, chosen by
// lidar.model (auto: planar in 2-D planning, vlp16 in 3-D).
#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>

#include "sim/scenario/lidar_config.h"
#include "sim/sensors/lidar.h"
#include "sim/sensors/spinning_lidar.h"

namespace quadloop::sim {

/// One scan at a time into a LidarScan, every period() seconds.
class RangeSensor {
 public:
  virtual ~RangeSensor() = default;
  /// Fast (pruned) scan of the current kinematics of d.
  virtual void Scan(const mjData* d, LidarScan* out) = 0;
  virtual double period() const = 0;  // s between scans
};

/// The model lidar.model selects for this planning dimension (never kAuto).
LidarModel ResolveLidarModel(LidarModel model, int planning_dim);

/// The sensor of `lidar` / `lidar3d` that ResolveLidarModel(lidar.model, planning_dim) selects,
/// on site_id of the vehicle rooted at vehicle_root_body. Throws as the sensors' constructors do.
std::unique_ptr<RangeSensor> MakeRangeSensor(const mjModel* m, const LidarConfig& lidar,
                                             const SpinningLidarConfig& lidar3d, int planning_dim,
                                             int site_id, int vehicle_root_body,
                                             std::uint64_t seed);

}  // namespace quadloop::sim
