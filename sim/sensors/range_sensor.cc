#include "sim/sensors/range_sensor.h"

namespace quadloop::sim {
namespace {

template <typename Sensor>
class SensorOf final : public RangeSensor {
 public:
  template <typename Config>
  SensorOf(const mjModel* m, const Config& config, int site_id, int body, std::uint64_t seed)
      : sensor_(m, config, site_id, body, seed) {}
  void Scan(const mjData* d, LidarScan* out) override { sensor_.Scan(d, out); }
  double period() const override { return sensor_.period(); }

 private:
  Sensor sensor_;
};

}  // namespace

LidarModel ResolveLidarModel(LidarModel model, int planning_dim) {
  if (model != LidarModel::kAuto) return model;
  return planning_dim == 3 ? LidarModel::kVlp16 : LidarModel::kPlanar;
}

std::unique_ptr<RangeSensor> MakeRangeSensor(const mjModel* m, const LidarConfig& lidar,
                                             const SpinningLidarConfig& lidar3d, int planning_dim,
                                             int site_id, int vehicle_root_body,
                                             std::uint64_t seed) {
  if (ResolveLidarModel(lidar.model, planning_dim) == LidarModel::kVlp16) {
    return std::make_unique<SensorOf<SpinningLidar>>(m, lidar3d, site_id, vehicle_root_body, seed);
  }
  return std::make_unique<SensorOf<Lidar>>(m, lidar, site_id, vehicle_root_body, seed);
}

}  // namespace quadloop::sim
