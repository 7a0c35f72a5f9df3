#include "sim/render/chase_camera.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/core/simulator.h"
#include "sim/core/world_geometry.h"

namespace quadloop::sim {
namespace {

// Sphere tracing gives up (counts the cone as blocked) below this gap or after this many steps.
constexpr double kTraceTolerance = 1e-3;  // m
constexpr int kTraceMaxSteps = 200;
// Rounds of moving in and checking again.
constexpr int kMaxRounds = 8;

Eigen::Matrix3d YawRotation(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

Eigen::Vector3d ChasePlacement::position_W() const {
  // MuJoCo's free camera: forward = (cos el cos az, cos el sin az, sin el), at lookat - d forward.
  const Eigen::Vector3d forward(std::cos(elevation_rad) * std::cos(azimuth_rad),
                                std::cos(elevation_rad) * std::sin(azimuth_rad),
                                std::sin(elevation_rad));
  return lookat_W - distance_m * forward;
}

ChaseCamera::ChaseCamera(const Simulator& sim, double chase_distance, double chase_height,
                         bool occlusion)
    : chase_distance_(chase_distance), chase_height_(chase_height), occlusion_(occlusion) {
  if (!(chase_distance > 0.0)) throw std::invalid_argument("ChaseCamera: chase_distance <= 0");
  if (!occlusion_) return;
  WorldGeometryOptions options;
  options.include_planes = true;         // the ground hides what is below it
  options.include_non_colliding = true;  // visual-only geoms hide the vehicle too
  world_ = std::make_unique<WorldGeometry>(sim, options);

  // Sample points: each vehicle geom's centre, and for round geoms off the body's z axis (the
  // rotors) the point of their rim farthest out.
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  const int b = sim.vehicle_body();
  const Eigen::Vector3d p_W(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  const Eigen::Matrix3d R_WB =
      Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
  const auto add = [this](const Eigen::Vector3d& q) {
    for (const Eigen::Vector3d& p : points_B_) {
      if ((p - q).norm() < 0.01) return;
    }
    points_B_.push_back(q);
  };
  for (int g = 0; g < m->ngeom; ++g) {
    if (!sim.IsVehicleGeom(g)) continue;
    const Eigen::Vector3d c_B =
        R_WB.transpose() *
        (Eigen::Vector3d(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]) -
         p_W);
    add(c_B);
    const int type = m->geom_type[g];
    const bool round = type == mjGEOM_SPHERE || type == mjGEOM_CYLINDER || type == mjGEOM_CAPSULE ||
                       type == mjGEOM_ELLIPSOID;
    const Eigen::Vector3d radial(c_B.x(), c_B.y(), 0.0);
    if (round && radial.norm() > 0.05) add(c_B + radial.normalized() * m->geom_size[3 * g]);
  }
  if (points_B_.empty()) points_B_.push_back(Eigen::Vector3d::Zero());
}

ChaseCamera::~ChaseCamera() = default;

ChasePlacement ChaseCamera::Wanted(const ChasePose& pose) const {
  ChasePlacement c;
  c.lookat_W = pose.p_W;
  c.azimuth_rad = std::atan2(pose.R_WB(1, 0), pose.R_WB(0, 0));  // heading of body x
  c.elevation_rad = -std::atan2(chase_height_, chase_distance_);
  c.wanted_distance_m = std::hypot(chase_distance_, chase_height_);
  c.distance_m = c.wanted_distance_m;
  return c;
}

// Sphere tracing of the cone from `from` (radius 0) to `to` (radius kNearMargin): WorldGeometry's
// distance is 1-Lipschitz, so a step of (gap / (1 + slope)) cannot pass a geom. blocked_at: the
// fraction of the way where a geom comes within the cone.
bool ChaseCamera::ConeClear(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                            double* blocked_at) const {
  const Eigen::Vector3d delta = to - from;
  const double length = delta.norm();
  if (length < 1e-9) return true;
  const Eigen::Vector3d dir = delta / length;
  const double slope = kNearMargin / length;
  double t = 0.0;
  for (int step = 0; step < kTraceMaxSteps; ++step) {
    const double gap = world_->Distance(from + t * dir) - slope * t;
    if (gap < kTraceTolerance) {
      *blocked_at = t / length;
      return false;
    }
    t += gap / (1.0 + slope);
    if (t >= length) return true;
  }
  *blocked_at = t / length;
  return false;
}

double ChaseCamera::ClearDistance(const ChasePose& pose) const {
  const ChasePlacement wanted = Wanted(pose);
  if (!occlusion_) return wanted.distance_m;
  const Eigen::Vector3d u = (wanted.position_W() - pose.p_W) / wanted.distance_m;
  std::vector<Eigen::Vector3d> points;
  points.reserve(points_B_.size());
  for (const Eigen::Vector3d& q_B : points_B_) {
    const Eigen::Vector3d q = pose.p_W + pose.R_WB * q_B;
    // A point inside a geom (a crash) cannot be seen from anywhere: ignore it.
    if (world_->Distance(q) > 0.0) points.push_back(q);
  }
  const double s_min = std::min(kMinDistance, wanted.distance_m);
  double s = wanted.distance_m;
  for (int round = 0; round < kMaxRounds; ++round) {
    const Eigen::Vector3d camera = pose.p_W + s * u;
    double next = s;
    for (const Eigen::Vector3d& q : points) {
      double at = 1.0;
      if (ConeClear(q, camera, &at)) continue;
      // In front of the point where the cone is blocked, by the cone's width at the camera.
      const Eigen::Vector3d blocked = q + at * (camera - q);
      next = std::min(next, std::min(s - 0.01, (blocked - pose.p_W).dot(u) - kNearMargin));
    }
    if (next == s) return s;
    s = std::max(s_min, next);
    if (s == s_min) return s;
  }
  return s;
}

ChasePlacement ChaseCamera::Update(const ChasePose& pose) {
  ChasePlacement c = Wanted(pose);
  if (!occlusion_) return c;
  const double now = ClearDistance(pose);
  const double dt = pose.time_s - last_time_;
  const bool restart = !started_ || dt < 0.0 || dt > kMaxGap;
  // The acceleration since the last frame (none at a restart), at most kLookAheadAccel.
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
  if (!restart && dt > 0.0) {
    a_W = (pose.v_W - last_v_W_) / dt;
    const double n = a_W.norm();
    if (n > kLookAheadAccel) a_W *= kLookAheadAccel / n;
  }
  double target = now;
  for (int k = 1; k <= kLookAheadSteps; ++k) {
    const double tau = kLookAhead * k / kLookAheadSteps;
    ChasePose ahead = pose;
    ahead.time_s += tau;
    ahead.p_W += tau * pose.v_W + 0.5 * tau * tau * a_W;
    ahead.R_WB = YawRotation(tau * pose.yaw_rate) * pose.R_WB;
    target = std::min(target, ClearDistance(ahead));
  }
  if (dt != 0.0 || restart) last_v_W_ = pose.v_W;
  if (restart) {
    distance_ = target;
  } else if (dt == 0.0) {
    // The same instant drawn again: the same placement (as far as it is clear).
  } else if (target < distance_) {
    const double step = (distance_ - target) * (1.0 - std::exp(-dt / kTimeConstantIn));
    distance_ -= std::min(step, kSpeedIn * dt);
  } else {
    distance_ = std::min(target, distance_ + kSpeedOut * dt);
  }
  distance_ = std::min(distance_, now);
  started_ = true;
  last_time_ = pose.time_s;
  c.distance_m = distance_;
  return c;
}

}  // namespace quadloop::sim
