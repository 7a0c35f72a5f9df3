#include "sim/loop/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>

#include <mujoco/mujoco.h>

#include "controller/funnel.h"
#include "planner/planning_map.h"
#include "sim/scenario/config.h"
#include "sim/sensors/lidar.h"
#include "sim/scenario/errors.h"
#include "sim/core/seed.h"
#include "sim/core/world_geometry.h"

namespace quadloop::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// One quintic per axis from (p0, v0, a0) to (p1, v1 = 0, a1 = 0) over T.
planner::PolySegment Quintic(const planner::TrajectorySample& s, const Eigen::Vector3d& p1, double T) {
  planner::PolySegment seg;
  seg.duration = T;
  seg.coeffs.resize(3, 6);
  for (int a = 0; a < 3; ++a) {
    const double p0 = s.p[a], v0 = s.v[a], a0 = s.a[a], d = p1[a] - p0;
    seg.coeffs(a, 0) = p0;
    seg.coeffs(a, 1) = v0;
    seg.coeffs(a, 2) = 0.5 * a0;
    seg.coeffs(a, 3) = (20 * d - 12 * v0 * T - 3 * a0 * T * T) / (2 * std::pow(T, 3));
    seg.coeffs(a, 4) = (-30 * d + 16 * v0 * T + 3 * a0 * T * T) / (2 * std::pow(T, 4));
    seg.coeffs(a, 5) = (12 * d - 6 * v0 * T - a0 * T * T) / (2 * std::pow(T, 5));
  }
  return seg;
}

planner::Trajectory Hold(const Eigen::Vector3d& p, double yaw) {
  planner::Trajectory t;
  planner::PolySegment seg;
  seg.duration = 1.0;
  seg.coeffs = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 1);
  seg.coeffs.col(0) = p;
  t.Append(seg);
  t.yaw = yaw;
  return t;
}

// What `sim` took from the world or defaulted, written into the scenario it was built from.
void RecordResolved(const Simulator& sim, ScenarioConfig* config) {
  config->model = ResolveDataPath(config->model, "model");
  config->world = ResolveDataPath(config->world, "world");
  config->mission.start = sim.mission_start();
  config->mission.goal = sim.mission_goal();
  if (!config->IsGiven("mission.start_velocity")) {
    config->mission.start_velocity = Eigen::Vector3d::Zero();
  }
  config->given.insert({"model", "world", "mission.start", "mission.goal",
                        "mission.start_velocity"});
}

}  // namespace

ScenarioConfig ResolveScenario(const ScenarioConfig& config) {
  ScenarioConfig resolved = config;
  const Simulator sim(config);
  RecordResolved(sim, &resolved);
  return resolved;
}

planner::Trajectory MakeBrakingTrajectory(const planner::TrajectorySample& s, double a_max) {
  const double speed = s.v.cwiseAbs().maxCoeff();
  const double T = std::max(0.3, 2.0 * speed / a_max + s.a.cwiseAbs().maxCoeff() / a_max);
  const Eigen::Vector3d p1 = s.p + 0.5 * s.v * T + s.a * T * T / 12.0;
  planner::Trajectory t;
  t.Append(Quintic(s, p1, T));
  t.yaw = s.yaw;
  return t;
}

planner::Trajectory MakeSettleTrajectory(const planner::TrajectorySample& s,
                                         const Eigen::Vector3d& goal, double v_max, double a_max) {
  const double dist = (goal - s.p).norm();
  const double speed = s.v.norm();
  const double T = std::max({0.5, 1.875 * dist / v_max, 2.0 * speed / a_max,
                             std::sqrt(5.8 * dist / a_max)});
  planner::Trajectory t;
  t.Append(Quintic(s, goal, T));
  t.yaw = s.yaw;
  return t;
}

void AppendTrajectory(planner::Trajectory* head, const planner::Trajectory& tail) {
  for (const planner::PolySegment& s : tail.segments()) head->Append(s);
}

ClosedLoop::ClosedLoop(const ScenarioConfig& config, LoopParts parts)
    : config_(config), parts_(parts) {
  sim_ = std::make_unique<Simulator>(config_);
  RecordResolved(*sim_, &config_);
  goal_ = sim_->mission_goal();
  const Eigen::Vector3d start = sim_->mission_start();
  if (config_.loop.planning_dim == 2) {
    goal_.z() = config_.loop.altitude_m;
  }
  try {
    controller_ = std::make_unique<controller::TrackingController>(config_.controller,
                                                                    sim_->vehicle());
    noise_ = std::make_unique<controller::StateNoise>(config_.controller.estimate_noise,
                                                      DeriveSeed(config_.seed, kSeedEstimate));
    planner_ = planner::MakePlanner(config_.planner);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config_.source + ": " + e.what());
  }
  lidar_ = std::make_unique<Lidar>(sim_->model(), config_.lidar, sim_->lidar_site(),
                                   sim_->vehicle_body(), DeriveSeed(config_.seed, kSeedLidar));
  scan_ = std::make_unique<LidarScan>();
  const double z = config_.loop.planning_dim == 2 ? config_.loop.altitude_m : start.z();
  map_ = std::make_unique<planner::LocalMap>(config_.loop.planning_dim, config_.map.resolution,
                                             config_.map.window_size_m, config_.map.height_m, z,
                                             start);
  geometry_ = std::make_unique<WorldGeometry>(*sim_);
  a_brake_ = config_.planner.a_max;

  // Funnel bound: drag on |wind| + vehicle speed, through the PD error dynamics (controller/funnel.h).
  controller::WindDisturbance w;
  w.k_lin = Eigen::Vector3d(config_.vehicle.rotor_drag_xy, config_.vehicle.rotor_drag_xy,
                            config_.vehicle.rotor_drag_z);
  w.c_quad = Eigen::Vector3d::Constant(config_.vehicle.body_drag_quadratic);
  w.air_speed_bound_mps = MaxAirSpeedBound(config_.wind, z) + config_.planner.v_max;
  w.mass_kg = sim_->vehicle().mass_kg;
  controller::LagMargin lag;
  lag.lag_s = controller::EffectiveLag(config_.controller.k_R, config_.controller.k_w, kRotorTauDown);
  const Eigen::Vector3d w_max =
      controller::DisturbanceBound(w, config_.controller.kp, config_.controller.kd, lag);
  funnel_bound_ = controller::FunnelBound(config_.controller.kp, config_.controller.kd, w_max);

  Eigen::Vector3d hold = start;
  if (config_.loop.planning_dim == 2) hold.z() = config_.loop.altitude_m;
  active_.traj = Hold(hold, config_.mission.start_yaw);
  active_.t0 = 0.0;
  ref_ = ReferenceAt(active_.traj, 0.0, 0.0);
}

ClosedLoop::~ClosedLoop() = default;

const LidarScan* ClosedLoop::last_scan() const { return scan_.get(); }

controller::Reference ClosedLoop::ReferenceAt(const planner::Trajectory& traj, double t0,
                                              double t) const {
  controller::Reference r;
  const double tau = t - t0;
  const planner::TrajectorySample s = traj.Sample(tau);
  r.p_W = s.p;
  if (tau < traj.duration()) {
    r.v_W = s.v;
    r.a_W = s.a;
    r.j_W = s.j;
  }
  r.yaw = traj.yaw;
  r.yaw_rate = 0.0;
  if (config_.loop.planning_dim == 2) {
    r.p_W.z() = config_.loop.altitude_m;
    r.v_W.z() = r.a_W.z() = r.j_W.z() = 0.0;
  }
  return r;
}

void ClosedLoop::Scan() {
  lidar_->Scan(sim_->data(), scan_.get());
  if (!parts_.mapping) return;
  const Eigen::Vector3d from = scan_->p_WS;
  std::vector<planner::ScanRay> rays;
  rays.reserve(scan_->beams.size());
  for (const LidarBeam& b : scan_->beams) {
    planner::ScanRay r;
    r.end_W = b.point_W;
    r.hit = b.hit;
    // The tilted scan plane meets the floor: such returns are free space up to the floor.
    if (r.hit && b.point_W.z() < config_.loop.ground_filter_m) r.hit = false;
    if (b.too_near) continue;
    rays.push_back(r);
  }
  map_->Follow(sim_->TrueState().p_W);
  map_->Insert(from, rays);
}

Eigen::Vector3d ClosedLoop::PlannerTarget(const planner::PlanningMap& map,
                                          const Eigen::Vector3d& from) const {
  const planner::OccupancyGrid& g = map.raw;
  const double margin = config_.loop.goal_edge_margin_m;
  const Eigen::Vector3d lo = g.origin() + Eigen::Vector3d::Constant(margin);
  Eigen::Vector3d hi = g.origin() + g.resolution() * g.size().cast<double>() -
                       Eigen::Vector3d::Constant(margin);
  const int dims = g.dim();
  auto inside = [&](const Eigen::Vector3d& p) {
    for (int a = 0; a < dims; ++a) {
      if (p[a] < lo[a] || p[a] > hi[a]) return false;
    }
    return true;
  };
  Eigen::Vector3d target = goal_;
  if (!inside(goal_)) {
    // Clip the segment from -> goal to the shrunk window (from is inside it).
    double t_exit = 1.0;
    const Eigen::Vector3d d = goal_ - from;
    for (int a = 0; a < dims; ++a) {
      if (d[a] > 1e-12) t_exit = std::min(t_exit, (hi[a] - from[a]) / d[a]);
      if (d[a] < -1e-12) t_exit = std::min(t_exit, (lo[a] - from[a]) / d[a]);
    }
    target = from + std::max(0.0, t_exit) * d;
  }
  if (dims == 2) target.z() = config_.loop.altitude_m;
  if (map.IsFree(target)) return target;
  // Nearest free cell of the inflated map (breadth-first over cells, up to 4 m away).
  const Eigen::Vector3i c0 = g.CellOf(target);
  const int max_r = static_cast<int>(4.0 / g.resolution());
  std::vector<char> seen(g.data().size(), 0);
  std::deque<Eigen::Vector3i> open{c0};
  if (g.InBounds(c0)) seen[g.Index(c0)] = 1;
  while (!open.empty()) {
    const Eigen::Vector3i c = open.front();
    open.pop_front();
    if (g.InBounds(c) && map.IsFreeCell(c)) {
      Eigen::Vector3d p = g.CenterOf(c);
      if (dims == 2) p.z() = config_.loop.altitude_m;
      if (inside(p) || !inside(target)) return p;
    }
    for (int a = 0; a < dims; ++a) {
      for (int s = -1; s <= 1; s += 2) {
        Eigen::Vector3i n = c;
        n[a] += s;
        if (!g.InBounds(n) || (n - c0).cwiseAbs().maxCoeff() > max_r) continue;
        if (seen[g.Index(n)]) continue;
        seen[g.Index(n)] = 1;
        open.push_back(n);
      }
    }
  }
  return target;
}

bool ClosedLoop::CollisionFree(const Scheduled& s, double from_t,
                               const planner::PlanningMap& map) const {
  const double step = map.resolution() / std::max(1.0, config_.planner.v_max);
  for (double tau = std::max(0.0, from_t - s.t0); tau <= s.traj.duration() + 1e-9; tau += step) {
    Eigen::Vector3d p = s.traj.Sample(tau).p;
    if (config_.loop.planning_dim == 2) p.z() = config_.loop.altitude_m;
    if (!map.IsFree(p)) return false;
  }
  return true;
}

void ClosedLoop::Replan(FlightSummary* summary,
                        const std::function<void(const PlanRecord&)>& on_plan) {
  const double t_c = sim_->time();
  const double period = 1.0 / config_.loop.replan_hz;
  const double t_s = t_c + config_.loop.horizon_periods * period;
  const Scheduled& latest = Latest();
  const planner::TrajectorySample start = latest.traj.Sample(t_s - latest.t0);
  const controller::Reference start_ref = ReferenceAt(latest.traj, latest.t0, t_s);

  planner::PlanningMap& map = planning_map_;
  try {
    planner::BuildPlanningMap(map_->grid(), config_.planner.robot_radius,
                              config_.planner.unknown_is_occupied, &map);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config_.source + ": map: " + e.what());
  }

  PlanRecord rec;
  rec.time = t_c;
  // Already on a trajectory that comes to rest at the goal and is free in the latest map.
  if (latest.ends_at_goal && CollisionFree(latest, t_c, map)) {
    rec.status = "at_goal";
    rec.action = "hold";
    rec.target = goal_;
    if (on_plan) on_plan(rec);
    return;
  }

  planner::PlanRequest req;
  req.start_p = start_ref.p_W;
  req.start_v = start_ref.v_W;
  req.start_a = start_ref.a_W;
  req.goal_p = PlannerTarget(map, start_ref.p_W);
  rec.target = req.goal_p;

  const auto t_begin = Clock::now();
  planner::PlanResult result = planner_->Plan(req, map);
  const double wall_ms = Ms(Clock::now() - t_begin);
  summary->replans++;
  summary->timing.planning_ms_mean += wall_ms;  // divided at the end
  summary->timing.planning_ms_max = std::max(summary->timing.planning_ms_max, wall_ms);
  rec.planning_ms = wall_ms;
  rec.status = planner::ToString(result.status);
  rec.expanded = result.expanded;
  rec.cost = result.cost;
  rec.collision_cost = result.collision_cost;
  rec.min_clearance_m = result.min_clearance_m;
  last_status_ = rec.status;

  const double latency_s = config_.loop.latency_periods * period;
  if (wall_ms / 1000.0 > latency_s) summary->timing.deadline_overruns++;
  bool usable = static_cast<bool>(result) && !result.trajectory.empty();
  if (usable && config_.loop.charge_measured_latency && t_c + wall_ms / 1000.0 > t_s) {
    usable = false;
    rec.status = "dropped_late";
  }

  if (usable) {
    Scheduled next;
    next.traj = result.trajectory;
    next.traj.yaw = latest.traj.yaw;
    next.t0 = t_s;
    // A plan of zero duration (the start already in the goal box) ends where it starts.
    planner::TrajectorySample end_state = start;
    if (next.traj.duration() > 1e-9) {
      end_state = next.traj.Sample(next.traj.duration());
    } else {
      next.traj = planner::Trajectory();
      next.traj.yaw = latest.traj.yaw;
    }
    if (config_.loop.planning_dim == 2) {
      end_state.p.z() = config_.loop.altitude_m;
      end_state.v.z() = end_state.a.z() = 0.0;
    }
    const bool to_goal = (req.goal_p - goal_).norm() < 1e-9;
    const planner::Trajectory tail =
        to_goal ? MakeSettleTrajectory(end_state, goal_, config_.planner.v_max, a_brake_)
                : MakeBrakingTrajectory(end_state, a_brake_);
    // (In 2-D the z of the plan and of the tail are irrelevant: ReferenceAt flies altitude_m.)
    AppendTrajectory(&next.traj, tail);
    next.ends_at_goal = to_goal;
    queue_.push_back(std::move(next));
    rec.action = "replace";
  } else {
    summary->plan_failures++;
    if (CollisionFree(latest, t_c, map)) {
      summary->keeps++;
      rec.action = "keep";
    } else {
      summary->brakes++;
      Scheduled brake;
      brake.traj = MakeBrakingTrajectory(start, a_brake_);
      brake.t0 = t_s;
      queue_.push_back(std::move(brake));
      rec.action = "brake";
    }
  }
  if (on_plan) on_plan(rec);
}

FlightSummary ClosedLoop::Run(const std::function<void(const LogRow&)>& on_row,
                              const std::function<void(const PlanRecord&)>& on_plan) {
  FlightSummary summary;
  summary.seed = config_.seed;
  const auto wall_begin = Clock::now();
  const double dt = sim_->timestep();
  const int steps_per_control =
      std::max(1, static_cast<int>(std::lround(1.0 / (config_.controller.rate_hz * dt))));
  const double scan_period = 1.0 / config_.lidar.rate_hz;
  const double plan_period = 1.0 / config_.loop.replan_hz;
  const double eps = 0.5 * dt;
  long step = 0, next_scan = 0, next_plan = 0;
  long control_steps = 0;
  double err_sq = 0.0;
  summary.min_clearance_m = std::numeric_limits<double>::infinity();
  summary.min_ref_clearance_m = std::numeric_limits<double>::infinity();
  double best_goal_dist = std::numeric_limits<double>::infinity();
  double last_progress_t = 0.0;
  Eigen::Vector3d last_p = sim_->TrueState().p_W;
  flown_.clear();
  flown_.push_back(last_p);
  const double hover = sim_->vehicle().mass_kg * sim_->vehicle().gravity / 4.0;

  while (sim_->outcome() == Outcome::kRunning) {
    const double t = sim_->time();
    while (!queue_.empty() && t >= queue_.front().t0 - eps) {
      // Continuity at the switch: old and new reference at the switch time.
      const double ts = queue_.front().t0;
      const controller::Reference before = ReferenceAt(active_.traj, active_.t0, ts);
      const controller::Reference after = ReferenceAt(queue_.front().traj, ts, ts);
      summary.switches++;
      summary.switch_jump_p_max_m =
          std::max(summary.switch_jump_p_max_m, (after.p_W - before.p_W).norm());
      summary.switch_jump_v_max_mps =
          std::max(summary.switch_jump_v_max_mps, (after.v_W - before.v_W).norm());
      active_ = std::move(queue_.front());
      queue_.erase(queue_.begin());
    }
    if (parts_.lidar && config_.lidar.enabled && t >= next_scan * scan_period - eps) {
      Scan();
      ++next_scan;
    }
    if (parts_.mapping && t >= next_plan * plan_period - eps) {
      Replan(&summary, on_plan);
      ++next_plan;
    }
    if (step % steps_per_control == 0) {
      const controller::VehicleState truth = sim_->TrueState();
      ref_ = ReferenceAt(active_.traj, active_.t0, t);
      if (parts_.control) {
        sim_->SetRotorThrustCommand(controller_->Update(noise_->Apply(truth), ref_));
      } else {
        sim_->SetRotorThrustCommand(Eigen::Vector4d::Constant(hover));
      }
      const double e = (truth.p_W - ref_.p_W).norm();
      err_sq += e * e;
      ++control_steps;
      summary.tracking_error_max_m = std::max(summary.tracking_error_max_m, e);
      LogRow row;
      if (parts_.clearance) {
        row.clearance_m = geometry_->Distance(truth.p_W);
        row.ref_clearance_m = geometry_->Distance(ref_.p_W);
        summary.min_clearance_m = std::min(summary.min_clearance_m, row.clearance_m);
        summary.min_ref_clearance_m = std::min(summary.min_ref_clearance_m, row.ref_clearance_m);
      }
      if (on_row && control_steps % config_.loop.log_every == 0) {
        row.t = t;
        row.state = truth;
        row.ref = ref_;
        row.tracking_error_m = e;
        row.air_W = sim_->AirVelocity();
        row.thrust_N = sim_->RotorThrust();
        on_row(row);
      }
    }
    sim_->Step();
    ++step;

    const controller::VehicleState s = sim_->TrueState();
    summary.path_length_m += (s.p_W - last_p).norm();
    last_p = s.p_W;
    if (step % 20 == 0) flown_.push_back(s.p_W);
    const double goal_dist = (s.p_W - goal_).norm();
    if (goal_dist < config_.mission.goal_radius && s.v_W.norm() < config_.mission.goal_speed) {
      sim_->DeclareOutcome(Outcome::kGoal, "within mission.goal_radius at low speed");
    }
    if (goal_dist < best_goal_dist - config_.loop.stuck_progress_m) {
      best_goal_dist = goal_dist;
      last_progress_t = sim_->time();
    } else if (sim_->time() - last_progress_t > config_.loop.stuck_time_s && parts_.mapping) {
      sim_->DeclareOutcome(Outcome::kStuck, "no progress toward the goal for loop.stuck_time_s");
    }
    if (on_step) on_step(*this);
  }

  summary.outcome = sim_->outcome();
  summary.outcome_detail = sim_->outcome_detail();
  summary.sim_time_s = sim_->time();
  summary.timing.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_begin).count();
  summary.timing.real_time_factor =
      summary.sim_time_s / std::max(1e-9, summary.timing.wall_time_s);
  summary.tracking_error_rms_m = std::sqrt(err_sq / std::max(1L, control_steps));
  summary.funnel_bound_m = funnel_bound_.norm();
  if (summary.replans > 0) summary.timing.planning_ms_mean /= summary.replans;
  if (!parts_.clearance) summary.min_clearance_m = summary.min_ref_clearance_m = 0.0;
  return summary;
}

}  // namespace quadloop::sim
