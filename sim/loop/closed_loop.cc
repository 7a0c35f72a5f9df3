#include "sim/loop/closed_loop.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>

#include "config/check.h"
#include "planner/grid_search.h"
#include "planner/planning_map.h"
#include "planner/safe_stop.h"
#include "sim/core/seed.h"
#include "sim/core/world_geometry.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"
#include "sim/sensors/range_sensor.h"

namespace quadloop::sim {
namespace {

using Clock = std::chrono::steady_clock;

// A plan to the goal counts as ending there (the loop holds it) if it comes to rest within this
// share of mission.goal_radius of the goal.
constexpr double kAtGoalEndFraction = 0.5;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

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

// loop.yaw_mode velocity: the velocity the heading turns toward. The reference's own while it
// moves faster than hold_speed; else (at rest it has no direction), the first velocity above
// hold_speed that the trajectory flown reaches within kLookAhead_s, sampled every
// kLookStep_s: a vehicle waiting for its map to grow looks where its plan is about to go. Else
// the reference's (the follower then holds its heading).
constexpr double kLookAhead_s = 3.0;
constexpr double kLookStep_s = 0.05;
Eigen::Vector3d LookVelocity(const planner::Trajectory& traj, double tau,
                             const Eigen::Vector3d& v_ref, double hold_speed) {
  if (v_ref.head<2>().norm() > hold_speed) return v_ref;
  const double end = std::min(traj.duration(), tau + kLookAhead_s);
  for (double t = tau + kLookStep_s; t <= end; t += kLookStep_s) {
    const Eigen::Vector3d v = traj.Sample(t).v;
    if (v.head<2>().norm() > hold_speed) return v;
  }
  return v_ref;
}

// `collision_cost.d_thr: auto` / `tunnel_radius: auto` as numbers (AutoCollisionCostOf) from the
// predicted statistical funnel of the scenario (the same analysis ClosedLoop records).
void ResolveAutoCollisionCost(const Simulator& sim, ScenarioConfig* config) {
  planner::CollisionCostConfig& cc = config->planner.collision_cost;
  if (!config::IsAuto(cc.d_thr) && !config::IsAuto(cc.tunnel_radius)) return;
  const Eigen::Vector3d start = sim.mission_start();
  Eigen::Vector3d goal = sim.mission_goal();
  if (config->loop.planning_dim == 2) goal.z() = config->loop.altitude_m;
  const double z = config->loop.planning_dim == 2 ? config->loop.altitude_m : start.z();
  FunnelAnalysis funnel;
  try {
    funnel = AnalyseFunnel(*config, sim.vehicle(), z, start, goal);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config->source + ": collision_cost auto keys: funnel analysis: " + e.what());
  }
  const AutoCollisionCost a =
      AutoCollisionCostOf(sim.hull_radius_m(), funnel.predicted.radius_3sigma_m,
                          config::IsAuto(cc.d_thr) ? -1.0 : cc.d_thr);
  cc.d_thr = a.d_thr_m;
  if (config::IsAuto(cc.tunnel_radius)) cc.tunnel_radius = a.tunnel_radius_m;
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
  config->given.insert(
      {"model", "world", "mission.start", "mission.goal", "mission.start_velocity"});
  ResolveAutoCollisionCost(sim, config);
  if (config->loop.yaw_mode == LoopYawMode::kAuto) {
    config->loop.yaw_mode = config->planner.yaw.mode == planner::YawMode::kPlanned
                                ? LoopYawMode::kPlanned
                                : LoopYawMode::kFixed;
  }
}

// The controller of the `controller` config section (one kind so far: the tracking cascade).
std::unique_ptr<controller::Controller> MakeController(const controller::ControllerConfig& config,
                                                       const controller::VehicleParams& vehicle) {
  return std::make_unique<controller::TrackingController>(config, vehicle);
}

}  // namespace

const char* ToString(PlanVerdict verdict) {
  switch (verdict) {
    case PlanVerdict::kPlanner:
      return "planner";
    case PlanVerdict::kAtGoal:
      return "at_goal";
    case PlanVerdict::kEscape:
      return "escape";
    case PlanVerdict::kDroppedLate:
      return "dropped_late";
    case PlanVerdict::kOutrunsKnownFree:
      return "outruns_known_free";
  }
  QUADLOOP_CHECK(false, "a PlanVerdict outside its names");
  return "";
}

const char* StatusText(const PlanRecord& record) {
  return record.verdict == PlanVerdict::kPlanner ? planner::ToString(record.planner_status)
                                                 : ToString(record.verdict);
}

const char* ToString(PlanAction action) {
  switch (action) {
    case PlanAction::kReplace:
      return "replace";
    case PlanAction::kEscape:
      return "escape";
    case PlanAction::kKeep:
      return "keep";
    case PlanAction::kBrake:
      return "brake";
    case PlanAction::kStop:
      return "stop";
    case PlanAction::kStopInUnknown:
      return "stop_in_unknown";
    case PlanAction::kBrakeUnchecked:
      return "brake_unchecked";
    case PlanAction::kHold:
      return "hold";
  }
  QUADLOOP_CHECK(false, "ToString(PlanAction): not a PlanAction");
  return "";
}

AutoCollisionCost AutoCollisionCostOf(double hull_radius_m, double funnel_3sigma_m,
                                      double d_thr_m) {
  QUADLOOP_CHECK(hull_radius_m >= 0.0 && funnel_3sigma_m >= 0.0,
                 "AutoCollisionCostOf: needs a hull radius and a funnel radius >= 0");
  AutoCollisionCost a;
  a.hull_radius_m = hull_radius_m;
  a.funnel_3sigma_m = funnel_3sigma_m;
  a.d_thr_m = d_thr_m > 0.0 ? d_thr_m : hull_radius_m + funnel_3sigma_m;
  a.tunnel_radius_m = kAutoTunnelPerDThr * a.d_thr_m;
  return a;
}

ScenarioConfig ResolveScenario(const ScenarioConfig& config) {
  ScenarioConfig resolved = config;
  const Simulator sim(config);
  RecordResolved(sim, &resolved);
  return resolved;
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
    controller_ = MakeController(config_.controller, sim_->vehicle());
    noise_ = std::make_unique<controller::StateNoise>(config_.controller.estimate_noise,
                                                      DeriveSeed(config_.seed, kSeedEstimate));
    planner_ = planner::MakePlanner(config_.planner);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config_.source + ": " + e.what());
  }
  lidar_ = MakeRangeSensor(sim_->model(), config_.lidar, config_.lidar3d, config_.loop.planning_dim,
                           sim_->lidar_site(), sim_->vehicle_body(),
                           DeriveSeed(config_.seed, kSeedLidar));
  scan_ = std::make_unique<LidarScan>();
  const double z = config_.loop.planning_dim == 2 ? config_.loop.altitude_m : start.z();
  map_ = std::make_unique<planner::LocalMap>(config_.loop.planning_dim, config_.map.resolution,
                                             config_.map.window_size_m, config_.map.height_m, z,
                                             start);
  if (config_.map.FenceOn(config_.loop.planning_dim)) {
    // The window stays inside the flight volume where it fits (3-D; no effect in 2-D).
    map_->KeepZWithin(sim_->world().bounds_min.z(), sim_->world().bounds_max.z());
    map_->Recenter(start);
  }
  geometry_ = std::make_unique<WorldGeometry>(*sim_);
  a_brake_ = config_.planner.a_max;

  // The funnels of this scenario: worst-case bound and its validity, predicted statistical
  // funnel (sim/loop/funnel_analysis.h).
  try {
    funnel_ = AnalyseFunnel(config_, sim_->vehicle(), z, start, goal_);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config_.source + ": funnel analysis: " + e.what());
  }

  Eigen::Vector3d hold = start;
  if (config_.loop.planning_dim == 2) hold.z() = config_.loop.altitude_m;
  active_.traj = Hold(hold, config_.mission.start_yaw);
  active_.t0 = 0.0;
  ref_ = ReferenceAt(active_.traj, 0.0, 0.0);
}

ClosedLoop::~ClosedLoop() = default;

const LidarScan* ClosedLoop::last_scan() const { return scan_.get(); }

void ClosedLoop::ReplacePlanner(std::unique_ptr<planner::Planner> planner) {
  QUADLOOP_CHECK(planner != nullptr, "ClosedLoop::ReplacePlanner: a null planner");
  planner_ = std::move(planner);
}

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
  // The trajectory's own heading (loop.yaw_mode planned; Command overrides it in the others).
  r.yaw = s.yaw;
  r.yaw_rate = tau < traj.duration() ? s.yaw_rate : 0.0;
  if (config_.loop.planning_dim == 2) {
    r.p_W.z() = config_.loop.altitude_m;
    r.v_W.z() = r.a_W.z() = r.j_W.z() = 0.0;
  }
  return r;
}

std::vector<planner::ScanRay> MapRays(const LidarScan& scan, const ScenarioConfig& config) {
  const bool dim2 = config.loop.planning_dim == 2;
  std::vector<planner::ScanRay> rays;
  rays.reserve(scan.beams.size());
  for (const LidarBeam& b : scan.beams) {
    planner::ScanRay r;
    r.end_W = b.point_W;
    r.hit = b.hit;
    // The tilted scan plane meets the floor: such returns are free space up to the floor. In
    // 3-D the floor is an obstacle like any other.
    if (r.hit && dim2 && b.point_W.z() < config.loop.ground_filter_m) r.hit = false;
    if (b.too_near) continue;
    rays.push_back(r);
  }
  return rays;
}

void ClosedLoop::Scan() {
  lidar_->Scan(sim_->data(), scan_.get());
  if (!parts_.mapping) return;
  const ScopedStage stage(parts_.timer, LoopStage::kInsertion);
  const Eigen::Vector3d from = scan_->p_WS;
  std::vector<planner::ScanRay> rays = MapRays(*scan_, config_);
  const Eigen::Vector3d p = sim_->TrueState().p_W;
  using planner::FreeRays;
  using planner::FreeRaysRule;
  const FreeRaysRule rule = config_.map.free_rays;
  if (rule == FreeRaysRule::kBatchAtReplan) {
    // The pending scans go into the window they were taken in.
    if (map_->WouldMove(p)) FlushScans();
    map_->Follow(p);
    if (n_pending_ == pending_.size()) pending_.emplace_back();
    planner::SensorScan& pending = pending_[n_pending_++];
    map_->MarkScanHits(from, rays, &pending.end_cells);
    pending.from_W = from;
    pending.rays.swap(rays);
  } else {
    map_->Follow(p);
    const bool keep_skipped = rule == FreeRaysRule::kFullAtReplan;
    map_->Insert(from, rays,
                 rule == FreeRaysRule::kEveryBeam ? FreeRays::kEveryBeam : FreeRays::kOnePerEndCell,
                 keep_skipped ? &skipped_rays_ : nullptr);
    skipped_from_ = from;
  }
  if (config_.map.BodyFreeOn(config_.loop.planning_dim)) {
    map_->MarkBodyFree(sim_->TrueState().p_W, sim_->body_parts());
  }
  // The fence only after the window moved (and at the first scan): then every cell outside the
  // bounds is occupied, and nothing frees an occupied cell (rays, hits and the body's cells
  // leave it), so until the next move another call would change no cell.
  if (config_.map.FenceOn(config_.loop.planning_dim) && map_->grid().origin() != fenced_origin_) {
    map_->MarkOutsideOccupied(sim_->world().bounds_min, sim_->world().bounds_max);
    fenced_origin_ = map_->grid().origin();
  }
}

namespace {

// The free cell of `map` (inflated) nearest to `target` by breadth-first search over cells, up to
// max_range_m away, preferring cells for which `inside` holds (if `target` itself is inside);
// `target` if none is found.
template <typename Inside>
Eigen::Vector3d NearestFreeCell(const planner::PlanningMap& map, const Eigen::Vector3d& target,
                                double max_range_m, double altitude_m, const Inside& inside) {
  const planner::OccupancyGrid& g = map.raw;
  const int dims = g.dim();
  const Eigen::Vector3i c0 = g.CellOf(target);
  const int max_r = static_cast<int>(max_range_m / g.resolution());
  std::vector<char> seen(g.data().size(), 0);
  std::deque<Eigen::Vector3i> open{c0};
  if (g.InBounds(c0)) seen[g.Index(c0)] = 1;
  while (!open.empty()) {
    const Eigen::Vector3i c = open.front();
    open.pop_front();
    if (g.InBounds(c) && map.IsFreeCell(c)) {
      Eigen::Vector3d p = g.CenterOf(c);
      if (dims == 2) p.z() = altitude_m;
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

// loop.target grid_path: the point length_m along the shortest 26-connected (2-D: 8-) grid path
// from `from` to `target` on map (inflated, unknown cells as the planner treats them), after
// string pulling (ShortcutPath: each leg a free straight segment, so the point is on a free
// cell), steps into unknown cells weighted by unknown_factor; `target` itself when that path is not
// longer, or none is found within the budget (a start inside the inflation, an enclosed target).
Eigen::Vector3d TargetAlongGridPath(const planner::PlanningMap& map, const Eigen::Vector3d& from,
                                    const Eigen::Vector3d& target, double length_m,
                                    double unknown_factor) {
  if ((target - from).norm() <= length_m) return target;  // a path is never shorter
  planner::GridSearchOptions options;
  options.connectivity = 26;
  options.max_expansions = 400000;
  options.unknown_step_factor = unknown_factor;
  const planner::GridPath path = planner::GridAStar(map, from, target, options);
  if (!path || path.length_m <= length_m) return target;
  const std::vector<Eigen::Vector3d> legs = planner::ShortcutPath(map, path.points_W);
  double left = length_m;
  for (std::size_t i = 1; i < legs.size(); ++i) {
    const double leg = (legs[i] - legs[i - 1]).norm();
    if (leg >= left) return legs[i - 1] + (left / leg) * (legs[i] - legs[i - 1]);
    left -= leg;
  }
  return target;
}

}  // namespace

Eigen::Vector3d ClosedLoop::PlannerTarget(const planner::PlanningMap& map,
                                          const Eigen::Vector3d& from) const {
  const planner::OccupancyGrid& g = map.raw;
  const double margin = config_.loop.goal_edge_margin_m;
  const Eigen::Vector3d lo = g.origin() + Eigen::Vector3d::Constant(margin);
  Eigen::Vector3d hi =
      g.origin() + g.resolution() * g.size().cast<double>() - Eigen::Vector3d::Constant(margin);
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
  // Nearest free cell of the inflated map, up to 4 m away.
  return NearestFreeCell(map, target, 4.0, config_.loop.altitude_m, inside);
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

// Every sample of `traj` (from local time tau_from) on a known-free cell of the planning map.
bool ClosedLoop::InKnownFree(const planner::Trajectory& traj, double tau_from) const {
  const planner::OccupancyGrid& g = planning_map_.raw;
  const double step = g.resolution() / std::max(1.0, config_.planner.v_max);
  for (double tau = std::max(0.0, tau_from); tau <= traj.duration() + 1e-9; tau += step) {
    Eigen::Vector3d p = traj.Sample(tau).p;
    if (config_.loop.planning_dim == 2) p.z() = config_.loop.altitude_m;
    const Eigen::Vector3i c = g.CellOf(p);
    if (!g.InBounds(c) || known_free_[g.Index(c)] == 0) return false;
  }
  return true;
}

// Where one re-planning cycle starts and plans from: the reference one planning budget ahead on
// the latest trajectory, so the new plan continues it.
struct ClosedLoop::Cycle {
  double t_c = 0.0;                   // s, cycle start (now)
  double t_s = 0.0;                   // s, t_c + planning budget: where the new plan takes over
  double period = 0.0;                // s, re-planning period
  const Scheduled* latest = nullptr;  // the trajectory flown at t_s (last queued, or active)
  planner::TrajectorySample start;    // latest at t_s
  controller::Reference start_ref;    // latest at t_s as flown (2-D: at altitude_m)
};

void ClosedLoop::Replan(FlightSummary* summary, const PlanFn& on_plan) {
  const Cycle cycle = BeginCycle();
  CompleteLatestScan();
  FlushScans();
  RebuildPlanningMap();
  PlanRecord rec;
  rec.time = cycle.t_c;
  rec.start_yaw = StartYaw(cycle);
  RecordKnownFree(cycle, &rec, summary);
  // Already on a trajectory that comes to rest at the goal and is still safe to keep.
  if (cycle.latest->ends_at_goal && KeepIsSafe(cycle)) {
    rec.verdict = PlanVerdict::kAtGoal;
    rec.action = PlanAction::kHold;
    rec.target = goal_;
  } else {
    double wall_ms = 0.0;
    planner::PlanResult result = PlanFromReference(cycle, &rec, &wall_ms);
    RecordPlan(result, wall_ms, cycle, &rec, summary);
    summary->known_space_plans += rec.known_space;
    if (result.status == planner::PlanStatus::kInvalidStart) {
      EscapeInflation(cycle, &result, &rec, summary);
    }
    const std::size_t queued_before = queue_.size();
    Decide(result, wall_ms, cycle, &rec, summary);
    if (queue_.size() > queued_before) {
      rec.queued = &queue_.back().traj;
      rec.queued_t0 = queue_.back().t0;
    }
  }
  if (on_plan) on_plan(rec);
}

// Fixes the cycle's times and its start state before anything is queued in this cycle.
ClosedLoop::Cycle ClosedLoop::BeginCycle() const {
  Cycle cycle;
  cycle.t_c = sim_->time();
  cycle.period = 1.0 / config_.loop.replan_hz;
  cycle.t_s = cycle.t_c + config_.loop.planning_budget_s;
  cycle.latest = &Latest();
  cycle.start = cycle.latest->traj.Sample(cycle.t_s - cycle.latest->t0);
  cycle.start_ref = ReferenceAt(cycle.latest->traj, cycle.latest->t0, cycle.t_s);
  return cycle;
}

// The heading reference a cycle's plan starts from (PlanRecord::start_yaw).
double ClosedLoop::StartYaw(const Cycle& cycle) const {
  switch (config_.loop.yaw_mode) {
    case LoopYawMode::kAuto:  // resolved by RecordResolved before any flight
      break;
    case LoopYawMode::kFixed:
      return config_.mission.start_yaw;
    case LoopYawMode::kVelocity:
      return yaw_follower_.yaw();
    case LoopYawMode::kPlanned:
      return cycle.start_ref.yaw;
  }
  QUADLOOP_CHECK(false, "a LoopYawMode outside its names");
  return 0.0;
}

// Only the collision cost reads the inflated map's own distance field (a second EDT of the
// window); the other variants' maps go without it. The fields' caps (map.distance_cap_m).
planner::PlanningMapFields ClosedLoop::PlanningFields() const {
  planner::PlanningMapFields fields;
  fields.inflated_distance =
      config_.planner.variant == planner::PlannerVariant::kSearchCollisionCost;
  fields.distance_cap_m = config_.map.DistanceCapM(config_.loop.planning_dim);
  // The collision cost reads the inflated field below d_thr only (resolved by now).
  if (fields.inflated_distance && fields.distance_cap_m < std::numeric_limits<double>::infinity()) {
    QUADLOOP_CHECK(!config::IsAuto(config_.planner.collision_cost.d_thr),
                   "collision_cost.d_thr unresolved");
    fields.inflated_distance_cap_m = std::max(
        fields.distance_cap_m, config_.planner.collision_cost.d_thr + config_.map.resolution);
  }
  return fields;
}

// map.free_rays batch_at_replan: the pending scans' free cells, in one batch (the newest scan
// every beam, the older ones one beam per last cell not yet traced in the batch). Their hits, the
// body's cells and the fence were marked at their scans; those commute with the rays (an occupied
// cell stays occupied, a freed one stays free), and the window has not moved since (Scan flushes
// before a move), so the map holds what InsertScanBatch gives for these scans in this window.
void ClosedLoop::FlushScans() {
  if (n_pending_ == 0) return;
  const ScopedStage stage(parts_.timer, LoopStage::kInsertion);
  map_->InsertBatch(pending_, n_pending_);
  n_pending_ = 0;
}

// map.free_rays full_at_replan: the latest scan's rays that freed no cells free theirs now, so
// that the map a plan is made on holds every beam of the latest scan. The window has not moved
// since that scan (it moves only at scans), and the fence's and body's cells commute with the
// insertion (an occupied cell stays occupied, a freed one stays free).
void ClosedLoop::CompleteLatestScan() {
  if (config_.map.free_rays != planner::FreeRaysRule::kFullAtReplan) return;
  const ScopedStage stage(parts_.timer, LoopStage::kInsertion);
  if (skipped_rays_.empty()) return;
  map_->Insert(skipped_from_, skipped_rays_, planner::FreeRays::kEveryBeam);
  skipped_rays_.clear();
}

// The planner and the keep/brake check see the local map as of now, inflated (in place: no
// allocation once the window has its size), and which of its cells are known to be free.
void ClosedLoop::RebuildPlanningMap() {
  const ScopedStage stage(parts_.timer, LoopStage::kDistanceField);
  try {
    planner::BuildPlanningMap(map_->grid(), config_.planner.robot_radius,
                              config_.planner.unknown_is_occupied, &planning_map_,
                              PlanningFields());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config_.source + ": map: " + e.what());
  }
  planner::KnownFreeMask(planning_map_, &known_free_);
}

// How far ahead the known free space reaches from the cycle's start (along its velocity, or
// toward the goal when at rest), and whether a stop from there lies inside it.
void ClosedLoop::RecordKnownFree(const Cycle& cycle, PlanRecord* rec, FlightSummary* summary) {
  planner::TrajectorySample s = cycle.start;
  s.p = cycle.start_ref.p_W;
  s.v = cycle.start_ref.v_W;
  s.a = cycle.start_ref.a_W;
  Eigen::Vector3d dir = s.v;
  if (dir.norm() < 0.1) dir = goal_ - s.p;
  if (config_.loop.planning_dim == 2) dir.z() = 0.0;
  rec->known_free_ahead_m =
      dir.norm() < 1e-9 ? 0.0
                        : planner::KnownFreeRange(s.p, dir.normalized(), planning_map_.raw,
                                                  known_free_, 0.5 * config_.map.window_size_m);
  if (config_.planner.control != planner::ControlOrder::kJrk) s.a.setZero();  // see BrakeStart
  rec->stop_known_free = planner::StopInKnownFree(s, config_.loop.planning_budget_s, a_brake_,
                                                  planning_map_.raw, known_free_);
  summary->known_free_ahead_min_m =
      std::min(summary->known_free_ahead_min_m, rec->known_free_ahead_m);
  summary->known_free_ahead_mean_m += rec->known_free_ahead_m;  // divided at the end
  summary->known_free_samples++;
  if (!rec->stop_known_free) summary->stops_outside_known_free++;
}

// The request of one cycle: from the reference at t_s to `target`, ending at rest there, every
// state of the first period able to stop inside the known free space, one planning budget of
// latency included.
planner::PlanRequest ClosedLoop::Request(const Cycle& cycle, const Eigen::Vector3d& target,
                                         const std::vector<std::uint8_t>* known_free) const {
  planner::PlanRequest req;
  req.start_p = cycle.start_ref.p_W;
  req.start_v = cycle.start_ref.v_W;
  req.start_a = cycle.start_ref.a_W;
  req.start_yaw = cycle.start_ref.yaw;  // planner.yaw.mode planned plans the heading from here
  req.start_yaw_rate = cycle.start_ref.yaw_rate;
  req.goal_p = target;
  req.goal_at_rest = true;
  req.known_free = known_free;
  req.stop_check_s = cycle.period;
  req.latency_s = config_.loop.planning_budget_s;
  req.a_brake = a_brake_;
  req.brake_keeps_acceleration = config_.planner.control == planner::ControlOrder::kJrk;
  return req;
}

// Plans from the reference at t_s toward the goal (or its stand-in on the map); measures the
// planner's wall time, which only loop.charge_measured_latency lets into the flight.
planner::PlanResult ClosedLoop::PlanFromReference(const Cycle& cycle, PlanRecord* rec,
                                                  double* wall_ms) {
  const auto t_begin = Clock::now();  // the grid path of a grid_path target is planning time
  Eigen::Vector3d target = PlannerTarget(planning_map_, cycle.start_ref.p_W);
  const bool along_path =
      config_.loop.target == LoopTarget::kGridPath ||
      (config_.loop.target == LoopTarget::kAuto && config_.loop.planning_dim == 3);
  if (along_path) {
    target = TargetAlongGridPath(planning_map_, cycle.start_ref.p_W, target,
                                 config_.loop.target_path_m, config_.loop.target_unknown_factor);
  }
  if (parts_.mapping && KnownFallbackDue()) {
    planner::PlanResult known = PlanInKnownSpace(cycle, target, rec);
    if (known) {
      *wall_ms = Ms(Clock::now() - t_begin);
      return known;
    }
  }
  const planner::PlanRequest req = Request(cycle, target, &known_free_);
  rec->target = req.goal_p;

  planner::PlanResult result = planner_->Plan(req, planning_map_);
  *wall_ms = Ms(Clock::now() - t_begin);
  return result;
}

// Known-space fallback (loop.known_fallback): due after known_fallback_after_s without progress
// (never with planner.unknown_is_occupied, whose map is a known-space map already).
bool ClosedLoop::KnownFallbackDue() const {
  return planner::SwitchOn(config_.loop.known_fallback, config_.loop.planning_dim) &&
         !config_.planner.unknown_is_occupied &&
         sim_->time() - last_progress_t_ > config_.loop.known_fallback_after_s;
}

// A plan on the known-space map (planner::BuildKnownSpaceMap) toward the seen free cell nearest
// `target`, along a grid path on that map; an empty result (status not success) if there is
// none. Every cell it is checked on is known free, so the loop's stop check holds along all of
// it, not only its first period.
planner::PlanResult ClosedLoop::PlanInKnownSpace(const Cycle& cycle, const Eigen::Vector3d& target,
                                                 PlanRecord* rec) {
  planner::PlanResult none;
  // Its free cells are exactly the loop's known-free cells (known_free_).
  planner::BuildKnownSpaceMap(planning_map_, &known_map_, PlanningFields());
  Eigen::Vector3d t = NearestFreeCell(known_map_, target, 4.0, config_.loop.altitude_m,
                                      [](const Eigen::Vector3d&) { return true; });
  if (!known_map_.IsFree(t) || !known_map_.IsFree(cycle.start_ref.p_W)) return none;
  t = TargetAlongGridPath(known_map_, cycle.start_ref.p_W, t, config_.loop.target_path_m, 1.0);
  planner::PlanResult known = planner_->Plan(Request(cycle, t, &known_free_), known_map_);
  if (known) {
    rec->target = t;
    rec->known_space = true;
  }
  return known;
}

// A start inside the planner's inflation but clear of the hull (a stop near an obstacle): plan
// out of it on the map inflated by the hull radius only, to the nearest cell free in the planner's
// map, so that later plans start from a valid state. Replaces *result if that plan succeeds.
void ClosedLoop::EscapeInflation(const Cycle& cycle, planner::PlanResult* result, PlanRecord* rec,
                                 FlightSummary* summary) {
  const Eigen::Vector3d p = cycle.start_ref.p_W;
  const double hull = std::min(sim_->hull_radius_m(), config_.planner.robot_radius);
  if (planning_map_.IsFree(p) || planning_map_.Clearance(p) < hull) return;
  try {
    planner::BuildPlanningMap(map_->grid(), hull, config_.planner.unknown_is_occupied, &escape_map_,
                              PlanningFields());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config_.source + ": map: " + e.what());
  }
  planner::KnownFreeMask(escape_map_, &escape_known_free_);
  const Eigen::Vector3d exit = NearestFreeCell(planning_map_, p, 2.0, config_.loop.altitude_m,
                                               [](const Eigen::Vector3d&) { return true; });
  if (!planning_map_.IsFree(exit)) return;
  planner::PlanResult escape =
      planner_->Plan(Request(cycle, exit, &escape_known_free_), escape_map_);
  if (!escape) return;
  *result = std::move(escape);
  rec->target = exit;
  rec->verdict = PlanVerdict::kEscape;
  rec->escape = true;
  summary->escapes++;
}

// What the planner returned and how long it took, into the plan row and the summary.
void ClosedLoop::RecordPlan(const planner::PlanResult& result, double wall_ms, const Cycle& cycle,
                            PlanRecord* rec, FlightSummary* summary) {
  (void)cycle;
  summary->replans++;
  summary->timing.planning_ms_mean += wall_ms;           // divided at the end
  summary->timing.planning_ms_std += wall_ms * wall_ms;  // sum of squares until the end
  summary->timing.planning_ms_max = std::max(summary->timing.planning_ms_max, wall_ms);
  rec->planning_ms = wall_ms;
  rec->planner_status = result.status;
  rec->expanded = result.expanded;
  rec->cost = result.cost;
  rec->collision_cost = result.collision_cost;
  rec->min_clearance_m = result.min_clearance_m;
  last_status_ = StatusText(*rec);
  if (wall_ms / 1000.0 > config_.loop.planning_budget_s) summary->timing.deadline_overruns++;
}

// A usable plan replaces the future from t_s; without one, keep the current trajectory while it
// is free in the latest map and can still stop inside the known free space, else stop safely.
void ClosedLoop::Decide(const planner::PlanResult& result, double wall_ms, const Cycle& cycle,
                        PlanRecord* rec, FlightSummary* summary) {
  bool usable = static_cast<bool>(result) && !result.trajectory.empty();
  if (usable && config_.loop.charge_measured_latency &&
      wall_ms / 1000.0 > config_.loop.planning_budget_s) {
    usable = false;
    rec->verdict = PlanVerdict::kDroppedLate;
  }
  // Every variant's plan is checked here as well, by the loop's own samples.
  if (usable && !planner::TrajectoryStopsInKnownFree(
                    result.trajectory, 0.0, cycle.period, config_.loop.planning_budget_s, a_brake_,
                    planning_map_.raw, KnownFreeFor(*rec), nullptr,
                    config_.planner.control == planner::ControlOrder::kJrk)) {
    usable = false;
    rec->verdict = PlanVerdict::kOutrunsKnownFree;
    summary->outruns++;
  }
  if (usable) {
    ScheduleReplacement(result.trajectory, cycle, rec->target);
    rec->action = rec->escape ? PlanAction::kEscape : PlanAction::kReplace;
    return;
  }
  summary->plan_failures++;
  if (KeepIsSafe(cycle)) {
    summary->keeps++;
    rec->action = PlanAction::kKeep;
  } else {
    ScheduleStop(cycle, rec, summary);
  }
}

// The mask an accepted plan was planned against (an escape plan: the hull-inflated map's).
const std::vector<std::uint8_t>& ClosedLoop::KnownFreeFor(const PlanRecord& rec) const {
  return rec.escape ? escape_known_free_ : known_free_;
}

// Keeping the trajectory flown at t_s is safe while it is free in the latest map and either its own
// way to rest (every trajectory the loop flies ends at rest) lies inside the known free space, or
// every state of the next period can still brake inside it; a trajectory at rest is kept.
bool ClosedLoop::KeepIsSafe(const Cycle& cycle) const {
  if (!CollisionFree(*cycle.latest, cycle.t_c, planning_map_)) return false;
  const double tau = cycle.t_s - cycle.latest->t0;
  if (tau >= cycle.latest->traj.duration()) return true;  // at rest from t_s on
  if (InKnownFree(cycle.latest->traj, tau)) return true;
  return planner::TrajectoryStopsInKnownFree(
      cycle.latest->traj, tau, tau + cycle.period, config_.loop.planning_budget_s, a_brake_,
      planning_map_.raw, known_free_, nullptr,
      config_.planner.control == planner::ControlOrder::kJrk);
}

// Queues `plan` from t_s; plans end at rest (PlanRequest::goal_at_rest), at the goal when it was
// the target.
void ClosedLoop::ScheduleReplacement(const planner::Trajectory& plan, const Cycle& cycle,
                                     const Eigen::Vector3d& target) {
  Scheduled next;
  next.traj = plan;
  // A plan without a yaw profile of its own keeps the heading of the trajectory it continues, at
  // t_s; a plan with one (planner.yaw.mode planned, from PlanRequest::start_yaw) flies that
  // profile (setting its constant yaw has no effect on it).
  next.traj.yaw = cycle.start.yaw;
  next.t0 = cycle.t_s;
  const planner::TrajectorySample end = next.traj.Sample(next.traj.duration());
  QUADLOOP_CHECK(end.v.norm() < 1e-6 && end.a.norm() < 1e-6,
                 "a planner returned a plan that does not end at rest");
  // At the goal only if it comes to rest there: a tail that had to brake straight (the settle to
  // the goal was blocked) ends somewhere in the goal box, from where the loop plans again.
  next.ends_at_goal = (target - goal_).norm() < 1e-9 &&
                      (end.p - goal_).norm() < kAtGoalEndFraction * config_.mission.goal_radius;
  queue_.push_back(std::move(next));
}

// Where a brake starts: the state itself under jrk control (references continuous in
// acceleration); with zero acceleration otherwise (planner::PlanRequest::brake_keeps_acceleration).
planner::TrajectorySample ClosedLoop::BrakeStart(const planner::TrajectorySample& s) const {
  planner::TrajectorySample b = s;
  if (config_.planner.control != planner::ControlOrder::kJrk) b.a.setZero();
  return b;
}

// Queues a stop from the state at t_s, continuous with the trajectory it cuts short: the straight
// brake if it stays inside the known free space, else a planned stop manoeuvre (a lattice search
// for any state at rest on known-free cells), else the same search on all free cells of the map,
// unknown ones included (the known free space shrank: a tilted scan saw new obstacles), else the
// straight brake all the same (each counted).
void ClosedLoop::ScheduleStop(const Cycle& cycle, PlanRecord* rec, FlightSummary* summary) {
  Scheduled stop;
  stop.fallback = true;
  stop.t0 = cycle.t_s;
  stop.traj = planner::MakeBrakingTrajectory(BrakeStart(cycle.start), a_brake_);
  // From rest the brake stays where it is: nothing to check.
  const bool at_rest = cycle.start.v.norm() < 1e-3 && cycle.start.a.norm() < 1e-3;
  if (at_rest || InKnownFree(stop.traj, 0.0)) {
    summary->brakes++;
    rec->action = PlanAction::kBrake;
  } else {
    const planner::PlanRequest from = Request(cycle, cycle.start_ref.p_W, &known_free_);
    planner::PlanResult planned =
        planner::PlanStop(config_.planner, from, planning_map_, known_free_);
    bool in_unknown = false;
    if (!planned || planned.trajectory.empty()) {
      std::vector<std::uint8_t> free(planning_map_.inflated.data().size());
      for (std::size_t i = 0; i < free.size(); ++i) {
        free[i] = planning_map_.inflated.data()[i] == planner::kFree ? 1 : 0;
      }
      planned = planner::PlanStop(config_.planner, from, planning_map_, free);
      in_unknown = true;
    }
    if (planned && !planned.trajectory.empty()) {
      stop.traj = std::move(planned.trajectory);
      stop.traj.yaw = cycle.start.yaw;  // the heading at t_s, as the straight brake's
      summary->stops++;
      summary->stops_in_unknown += in_unknown ? 1 : 0;
      rec->action = in_unknown ? PlanAction::kStopInUnknown : PlanAction::kStop;
    } else {
      summary->brakes++;
      summary->unchecked_brakes++;
      rec->action = PlanAction::kBrakeUnchecked;
    }
  }
  queue_.push_back(std::move(stop));
}

// The rates, schedules and running sums of one Run; the stages share it.
struct ClosedLoop::RunState {
  FlightSummary summary;
  Clock::time_point wall_begin;
  double dt = 0.0;               // s, physics step
  int steps_per_control = 1;     // physics steps per controller update
  double scan_period = 0.0;      // s
  double plan_period = 0.0;      // s
  double eps = 0.0;              // s, half a step: slack of the scan, plan and switch times
  double hover_N = 0.0;          // rotor thrust at hover, N (LoopParts::control off)
  long step = 0;                 // physics steps taken
  long next_scan = 0;            // index of the next scan (due at next_scan * scan_period)
  long next_plan = 0;            // index of the next re-plan
  long control_steps = 0;        // controller updates taken
  double err_sq = 0.0;           // m^2, sum of squared tracking errors
  double best_goal_dist = 0.0;   // m, goal distance at the last progress (> stuck_progress_m)
  double last_progress_t = 0.0;  // s, when best_goal_dist last improved
  Eigen::Vector3d last_p{Eigen::Vector3d::Zero()};  // m, world, vehicle at the previous step
  SmoothnessMeter ref_smoothness;                   // of the reference, per controller update
  SmoothnessMeter flown_smoothness;                 // of the true velocity, per controller update
  SeenPathMeter seen;                               // path through cells known free at entry
};

FlightSummary ClosedLoop::Run(const RowFn& on_row, const PlanFn& on_plan) {
  if (parts_.timer) parts_.timer->Start();
  RunState run = BeginRun();
  while (sim_->outcome() == Outcome::kRunning) {
    const double t = sim_->time();
    SwitchIfReady(t, &run);
    ScanIfDue(t, &run);
    ReplanIfDue(t, &run, on_plan);
    ControlIfDue(t, &run, on_row);
    const controller::VehicleState s = StepPhysics(&run);
    TrackPath(s, &run);
    CheckEnd(s, &run);
    if (on_step) on_step(*this);
  }
  if (parts_.timer) parts_.timer->Stop();
  return Finish(&run);
}

// Rates from the config, empty sums, and the flown path from the start.
ClosedLoop::RunState ClosedLoop::BeginRun() {
  RunState run;
  run.summary.seed = config_.seed;
  run.wall_begin = Clock::now();
  run.dt = sim_->timestep();
  run.steps_per_control =
      std::max(1, static_cast<int>(std::lround(1.0 / (config_.controller.rate_hz * run.dt))));
  run.scan_period = lidar_->period();
  run.plan_period = 1.0 / config_.loop.replan_hz;
  run.eps = 0.5 * run.dt;
  run.summary.min_clearance_m = std::numeric_limits<double>::infinity();
  run.summary.min_ref_clearance_m = std::numeric_limits<double>::infinity();
  run.summary.known_free_ahead_min_m = std::numeric_limits<double>::infinity();
  run.best_goal_dist = std::numeric_limits<double>::infinity();
  last_progress_t_ = run.last_progress_t;
  run.last_p = sim_->TrueState().p_W;
  flown_.clear();
  flown_.push_back(run.last_p);
  run.hover_N = sim_->vehicle().mass_kg * sim_->vehicle().gravity / 4.0;
  run.seen = SeenPathMeter(config_.loop.seen_speed_mps);
  run.seen.Start(run.last_p, map_->grid());
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  yaw_follower_ =
      YawFollower(config_.mission.start_yaw, config_.loop.yaw_rate_max, config_.loop.yaw_acc_max,
                  config_.loop.yaw_hold_speed_mps, config_.lidar.yaw_offset_deg * kDegToRad);
  // Crash-cause samples at the controller updates' actual rate (a whole number of steps each).
  crash_tracker_.Reset(1.0 / (run.steps_per_control * run.dt));
  return run;
}

// Queued trajectories whose start time has come take over, in order; the reference jump at each
// switch is measured (it should be zero: plans start on the trajectory they replace).
void ClosedLoop::SwitchIfReady(double t, RunState* run) {
  FlightSummary& summary = run->summary;
  while (!queue_.empty() && t >= queue_.front().t0 - run->eps) {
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
}

// At the lidar rate: a scan, into the map when mapping is on.
void ClosedLoop::ScanIfDue(double t, RunState* run) {
  if (parts_.lidar && config_.lidar.enabled && t >= run->next_scan * run->scan_period - run->eps) {
    const ScopedStage stage(parts_.timer, LoopStage::kLidar);  // Scan charges insertion itself
    Scan();
    ++run->next_scan;
  }
}

// At the re-planning rate: one re-planning cycle (after this step's scan, so it sees it).
void ClosedLoop::ReplanIfDue(double t, RunState* run, const PlanFn& on_plan) {
  if (parts_.mapping && t >= run->next_plan * run->plan_period - run->eps) {
    const ScopedStage stage(parts_.timer, LoopStage::kPlanning);  // the map charges its own
    Replan(&run->summary, on_plan);
    ++run->next_plan;
  }
}

// At the controller rate: a new reference and thrust command, and the row of this update; the
// command is held between updates.
void ClosedLoop::ControlIfDue(double t, RunState* run, const RowFn& on_row) {
  if (run->step % run->steps_per_control != 0) return;
  const controller::VehicleState truth = sim_->TrueState();
  Command(t, truth, *run);
  RecordRow(t, truth, run, on_row);
}

// The controller sees the noisy estimate of the true state and the active trajectory at t.
void ClosedLoop::Command(double t, const controller::VehicleState& truth, const RunState& run) {
  const ScopedStage stage(parts_.timer, LoopStage::kControl);
  ref_ = ReferenceAt(active_.traj, active_.t0, t);
  ApplyYawMode(run, &ref_);
  if (parts_.control) {
    sim_->SetRotorThrustCommand(controller_->Update(noise_->Apply(truth), ref_));
  } else {
    sim_->SetRotorThrustCommand(Eigen::Vector4d::Constant(run.hover_N));
  }
}

// The heading reference of loop.yaw_mode: the trajectory's own (planned), mission.start_yaw
// (fixed), or the follower turned toward the reference velocity by one update (velocity).
void ClosedLoop::ApplyYawMode(const RunState& run, controller::Reference* ref) {
  switch (config_.loop.yaw_mode) {
    case LoopYawMode::kAuto:  // resolved by RecordResolved before any flight
      break;
    case LoopYawMode::kFixed:
      ref->yaw = config_.mission.start_yaw;
      ref->yaw_rate = 0.0;
      return;
    case LoopYawMode::kVelocity:
      yaw_follower_.Update(LookVelocity(active_.traj, sim_->time() - active_.t0, ref->v_W,
                                        config_.loop.yaw_hold_speed_mps),
                           run.steps_per_control * run.dt);
      ref->yaw = yaw_follower_.yaw();
      ref->yaw_rate = yaw_follower_.yaw_rate();
      return;
    case LoopYawMode::kPlanned:
      return;
  }
  QUADLOOP_CHECK(false, "a LoopYawMode outside its names");
}

// Tracking error and clearances of this update into the summary; every loop.log_every-th
// update also as a log row. Stack only: no allocation per update.
void ClosedLoop::RecordRow(double t, const controller::VehicleState& truth, RunState* run,
                           const RowFn& on_row) {
  const ScopedStage stage(parts_.timer, LoopStage::kLogging);
  FlightSummary& summary = run->summary;
  const double e = (truth.p_W - ref_.p_W).norm();
  run->err_sq += e * e;
  ++run->control_steps;
  summary.tracking_error_max_m = std::max(summary.tracking_error_max_m, e);
  run->ref_smoothness.AddReference(t, ref_.v_W, ref_.a_W);
  run->flown_smoothness.AddFlown(t, truth.v_W);
  LogRow row;
  if (parts_.clearance) {
    row.clearance_m = geometry_->Distance(truth.p_W);
    row.ref_clearance_m = geometry_->Distance(ref_.p_W);
    summary.min_clearance_m = std::min(summary.min_clearance_m, row.clearance_m);
    summary.min_ref_clearance_m = std::min(summary.min_ref_clearance_m, row.ref_clearance_m);
  }
  // Crash-cause evidence of this update (reference clearance unknown without LoopParts::clearance).
  crash_tracker_.Add(
      t, parts_.clearance ? row.ref_clearance_m : std::numeric_limits<double>::infinity(),
      parts_.control && controller_->saturated(), active_.fallback);
  if (on_row && run->control_steps % config_.loop.log_every == 0) {
    row.t = t;
    row.state = truth;
    row.ref = ref_;
    row.tracking_error_m = e;
    row.air_W = sim_->AirVelocity();
    row.thrust_N = sim_->RotorThrust();
    on_row(row);
  }
}

// One physics step (the simulator checks crashes, bounds and time); the true state after it.
controller::VehicleState ClosedLoop::StepPhysics(RunState* run) {
  const ScopedStage stage(parts_.timer, LoopStage::kPhysics);
  sim_->Step();
  ++run->step;
  return sim_->TrueState();
}

// Path length every step, and whether it runs through cells seen before they were entered; the
// flown path (for renderers and plots) every 20 steps.
void ClosedLoop::TrackPath(const controller::VehicleState& s, RunState* run) {
  run->summary.path_length_m += (s.p_W - run->last_p).norm();
  // batch_at_replan: a cell entered that the map does not hold free may be freed by a pending
  // scan (cells it holds free stay free, and its hits are marked).
  if (n_pending_ > 0 && run->seen.Entering(s.p_W, map_->grid()) &&
      map_->grid().At(map_->grid().CellOf(s.p_W)) != planner::kFree) {
    FlushScans();
  }
  run->seen.Step(run->last_p, s.p_W, s.v_W.norm(), map_->grid());
  run->last_p = s.p_W;
  if (run->step % 20 == 0) flown_.push_back(s.p_W);
}

// The outcomes the loop declares itself: at the goal slowly enough, or no progress for too long.
void ClosedLoop::CheckEnd(const controller::VehicleState& s, RunState* run) {
  const double goal_dist = (s.p_W - goal_).norm();
  if (goal_dist < config_.mission.goal_radius && s.v_W.norm() < config_.mission.goal_speed) {
    sim_->DeclareOutcome(Outcome::kGoal, "within mission.goal_radius at low speed");
  }
  if (goal_dist < run->best_goal_dist - config_.loop.stuck_progress_m) {
    run->best_goal_dist = goal_dist;
    run->last_progress_t = sim_->time();
    last_progress_t_ = run->last_progress_t;
  } else if (sim_->time() - run->last_progress_t > config_.loop.stuck_time_s && parts_.mapping) {
    if (GoalCutOff(s.p_W)) {
      sim_->DeclareOutcome(Outcome::kGoalUnreachable,
                           "no free path in the map from the vehicle to the mission goal (inside "
                           "or enclosed by obstacles, inflated by planner.robot_radius); no "
                           "progress for loop.stuck_time_s");
    } else {
      sim_->DeclareOutcome(Outcome::kStuck, "no progress toward the goal for loop.stuck_time_s");
    }
  }
}

// True iff the mission goal lies in the map's window and no chain of free cells of the inflated map
// (face neighbours) joins it to the cell nearest to p that is free.
bool ClosedLoop::GoalCutOff(const Eigen::Vector3d& p) const {
  const planner::OccupancyGrid& g = planning_map_.inflated;
  if (g.dim() == 0) return false;
  Eigen::Vector3d goal = goal_;
  Eigen::Vector3d from = p;
  if (g.dim() == 2) goal.z() = from.z() = config_.loop.altitude_m;
  const Eigen::Vector3i goal_cell = g.CellOf(goal);
  if (!g.InBounds(goal_cell)) return false;
  if (!planning_map_.IsFreeCell(goal_cell)) return true;
  from = NearestFreeCell(planning_map_, from, 2.0, config_.loop.altitude_m,
                         [](const Eigen::Vector3d&) { return true; });
  const Eigen::Vector3i c0 = g.CellOf(from);
  if (!g.InBounds(c0) || !planning_map_.IsFreeCell(c0)) return false;  // cannot tell
  std::vector<char> seen(g.data().size(), 0);
  std::deque<Eigen::Vector3i> open{c0};
  seen[g.Index(c0)] = 1;
  while (!open.empty()) {
    const Eigen::Vector3i c = open.front();
    open.pop_front();
    if (c == goal_cell) return false;
    for (int a = 0; a < g.dim(); ++a) {
      for (int step = -1; step <= 1; step += 2) {
        Eigen::Vector3i n = c;
        n[a] += step;
        if (!g.InBounds(n) || seen[g.Index(n)] || !planning_map_.IsFreeCell(n)) continue;
        seen[g.Index(n)] = 1;
        open.push_back(n);
      }
    }
  }
  return true;
}

// The summary: outcome, times, means of the running sums.
FlightSummary ClosedLoop::Finish(RunState* run) const {
  FlightSummary& summary = run->summary;
  summary.outcome = sim_->outcome();
  summary.outcome_detail = sim_->outcome_detail();
  summary.sim_time_s = sim_->time();
  summary.timing.wall_time_s =
      std::chrono::duration<double>(Clock::now() - run->wall_begin).count();
  summary.timing.real_time_factor = summary.sim_time_s / std::max(1e-9, summary.timing.wall_time_s);
  summary.tracking_error_rms_m = std::sqrt(run->err_sq / std::max(1L, run->control_steps));
  summary.ref_smoothness = run->ref_smoothness.Result();
  summary.flown_smoothness = run->flown_smoothness.Result();
  summary.seen = run->seen.result();
  summary.funnel_bound_m = funnel_.bound.radius_m;
  summary.funnel_bound_valid = funnel_.bound_valid;
  summary.funnel_bound_invalid_reason = funnel_.bound_invalid_reason;
  summary.funnel_predicted_sigma_m = funnel_.predicted.sigma_m;
  summary.funnel_predicted_bias_m = funnel_.predicted.bias_m;
  summary.funnel_predicted_3sigma_m = funnel_.predicted.radius_3sigma_m;
  if (summary.replans > 0) {
    FlightTiming& timing = summary.timing;
    timing.planning_ms_mean /= summary.replans;
    const double mean_sq = timing.planning_ms_std / summary.replans;
    timing.planning_ms_std =
        std::sqrt(std::max(0.0, mean_sq - timing.planning_ms_mean * timing.planning_ms_mean));
  }
  if (summary.known_free_samples > 0) {
    summary.known_free_ahead_mean_m /= summary.known_free_samples;
  } else {
    summary.known_free_ahead_min_m = 0.0;
  }
  if (!parts_.clearance) summary.min_clearance_m = summary.min_ref_clearance_m = 0.0;
  if (summary.outcome == Outcome::kCrash) {
    const CrashEvidence evidence = crash_tracker_.Classify(sim_->hull_radius_m());
    summary.crash_cause = evidence.cause;
    summary.crash_ref_clearance_m = evidence.ref_clearance_min_m;
    summary.crash_saturated_fraction = evidence.saturated_fraction;
  }
  return std::move(summary);
}

}  // namespace quadloop::sim
