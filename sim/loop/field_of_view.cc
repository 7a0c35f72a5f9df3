#include "sim/loop/field_of_view.h"

#include <algorithm>

namespace quadloop::sim {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

}  // namespace

YawFollower::YawFollower(double yaw0, double rate_max, double acc_max, double hold_speed_mps,
                         double sensor_offset_rad)
    : yaw_(std::remainder(yaw0, kTwoPi)),
      rate_max_(rate_max),
      acc_max_(acc_max),
      hold_speed_(hold_speed_mps),
      offset_(sensor_offset_rad) {}

void YawFollower::Update(const Eigen::Vector3d& v_W, double dt) {
  const double speed = std::hypot(v_W.x(), v_W.y());
  const double target = speed > hold_speed_ ? std::atan2(v_W.y(), v_W.x()) - offset_ : yaw_;
  const double e = std::remainder(target - yaw_, kTwoPi);
  const double mag =
      std::min({rate_max_, std::sqrt(acc_max_ * std::abs(e)), kYawFollowGain * std::abs(e)});
  const double rate_des = std::copysign(mag, e);
  const double step = acc_max_ * dt;
  yaw_rate_ += std::clamp(rate_des - yaw_rate_, -step, step);
  yaw_ = std::remainder(yaw_ + yaw_rate_ * dt, kTwoPi);
}

Eigen::Vector3i SeenPathMeter::WorldCell(const Eigen::Vector3d& p_W,
                                         const planner::OccupancyGrid& map) {
  Eigen::Vector3i c = map.CellOf(p_W);
  for (int a = 0; a < map.dim(); ++a) {
    c[a] += static_cast<int>(std::lround(map.origin()[a] / map.resolution()));
  }
  return c;
}

void SeenPathMeter::Start(const Eigen::Vector3d& p_W, const planner::OccupancyGrid& map) {
  seen_ = SeenPath{};
  cell_ = WorldCell(p_W, map);
  cell_seen_ = true;
}

void SeenPathMeter::Step(const Eigen::Vector3d& p_from, const Eigen::Vector3d& p_to, double speed,
                         const planner::OccupancyGrid& map) {
  const bool fast = speed > fast_speed_;
  const Eigen::Vector3i cell = WorldCell(p_to, map);
  if (cell != cell_) {
    cell_ = cell;
    cell_seen_ = map.At(map.CellOf(p_to)) == planner::kFree;
    ++seen_.entries;
    if (!cell_seen_) {
      ++seen_.unseen_entries;
      if (fast) ++seen_.unseen_fast_entries;
    }
  }
  const double ds = (p_to - p_from).norm();
  seen_.path_m += ds;
  if (cell_seen_) seen_.seen_m += ds;
  if (fast) {
    seen_.fast_path_m += ds;
    if (cell_seen_) seen_.fast_seen_m += ds;
  }
}

}  // namespace quadloop::sim
