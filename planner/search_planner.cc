#include "planner/search_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "config/check.h"
#include "planner/distance_field.h"
#include "planner/polynomial_smoothing.h"
#include "planner/reachability.h"
#include "planner/safe_stop.h"

namespace quadloop::planner {

namespace {

constexpr double kStartSlack = 1e-9;

}  // namespace

SearchPlanner::SearchPlanner(const PlannerConfig& config) : config_(config) {
  config_.Validate();
  if (config_.variant != PlannerVariant::kSearch &&
      config_.variant != PlannerVariant::kSearchCollisionCost) {
    throw std::invalid_argument("variant: " + config::ToString(config_.variant) +
                                ": allowed search|search_collision_cost for SearchPlanner");
  }
}

Trajectory TrajectoryFromPrimitives(const std::vector<Primitive>& primitives,
                                    const Eigen::Vector3d& start) {
  Trajectory traj;
  if (primitives.empty()) {
    PolySegment s;
    s.duration = 0.0;
    s.coeffs = start;
    traj.Append(s);
    return traj;
  }
  for (const Primitive& pr : primitives) traj.Append(pr.ToSegment());
  if (primitives.front().has_yaw) {
    for (const Primitive& pr : primitives) traj.AppendYaw(pr.ToYawSegment());
    traj.yaw = primitives.front().start.yaw;
  }
  return traj;
}

void AddYawOptions(const PlannerConfig& c, int n_samples, LatticeSearchOptions* opt) {
  if (c.yaw.mode != YawMode::kPlanned) return;
  opt->yaw_controls = YawControlValues(c.yaw.acc_max, c.yaw.samples);
  opt->yaw_rate_max = c.yaw.rate_max;
  opt->yaw_weight = c.yaw.weight;
  opt->heading.half_angle = c.yaw.HalfAngleRad();
  opt->heading.speed_threshold = c.yaw.speed_threshold;
  opt->heading.pieces = HeadingCheckPieces(n_samples, opt->dt, opt->a_max, c.yaw.speed_threshold);
  // Yaw rates move in steps of (acc_max / samples) dt: one is within half a step of 0.
  opt->rest_yaw_rate = 0.5 * (c.yaw.acc_max / c.yaw.samples) * opt->dt + 1e-9;
}

double HeadingErrorExcess(const Trajectory& traj, const HeadingConstraint& hc, double t0, double t1,
                          double step) {
  double worst = -hc.half_angle;
  for (long k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * step;
    if (t > t1 + 1e-12) break;
    const TrajectorySample x = traj.Sample(t);
    if (std::hypot(x.v.x(), x.v.y()) <= hc.speed_threshold) continue;
    worst = std::max(worst, HeadingError(x.v.x(), x.v.y(), x.yaw) - hc.half_angle);
  }
  return worst;
}

std::vector<float> CollisionPotentialGrid(const PlanningMap& map, const CollisionCostConfig& cc) {
  QUADLOOP_CHECK(map.has_inflated_distance(),
                 "collision cost: the planning map needs its inflated distance field "
                 "(PlanningMapFields::inflated_distance)");
  const std::size_t n = map.inflated_distance_m.size();
  std::vector<float> pot(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = map.inflated_distance_m[i];
    if (d < cc.d_thr) pot[i] = static_cast<float>(CollisionPotential(d, cc.f_max, cc.d_thr, cc.k));
  }
  return pot;
}

std::vector<float> CollisionPotentialGradientGrid(const PlanningMap& map,
                                                  const std::vector<float>& potential) {
  const OccupancyGrid& grid = map.inflated;
  QUADLOOP_CHECK(potential.size() == grid.data().size(),
                 "potential gradient: the potential needs one value per cell");
  std::vector<float> gradient(3 * potential.size(), 0.0f);
  const Eigen::Vector3i size = grid.size();
  const double res = grid.resolution();
  for (int z = 0; z < size.z(); ++z) {
    for (int y = 0; y < size.y(); ++y) {
      for (int x = 0; x < size.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        const std::size_t i = static_cast<std::size_t>(grid.Index(c));
        for (int axis = 0; axis < map.dim(); ++axis) {
          // Central difference, one-sided at the grid's faces.
          Eigen::Vector3i lo = c, hi = c;
          if (c[axis] > 0) --lo[axis];
          if (c[axis] + 1 < size[axis]) ++hi[axis];
          const int span = hi[axis] - lo[axis];
          if (span == 0) continue;
          const double du =
              static_cast<double>(potential[static_cast<std::size_t>(grid.Index(hi))]) -
              potential[static_cast<std::size_t>(grid.Index(lo))];
          gradient[3 * i + static_cast<std::size_t>(axis)] = static_cast<float>(du / (span * res));
        }
      }
    }
  }
  return gradient;
}

std::vector<std::uint8_t> TunnelMask(const PlanningMap& map, const Trajectory& trajectory,
                                     double radius) {
  const OccupancyGrid& grid = map.inflated;
  const std::size_t n = grid.data().size();
  std::vector<std::uint8_t> mask(n, 0);
  const double res = grid.resolution();
  const double diagonal = grid.size().cast<double>().norm() * res;
  if (radius >= diagonal) {
    for (std::size_t i = 0; i < n; ++i) mask[i] = grid.data()[i] == kFree ? 1 : 0;
    return mask;
  }
  // Seed grid: the cells the trajectory passes through.
  OccupancyGrid seeds(grid.dim(), grid.origin(), grid.size(), res, kFree);
  const double duration = trajectory.duration();
  double t = 0.0;
  while (true) {
    const TrajectorySample s = trajectory.Sample(t);
    seeds.Set(grid.CellOf(s.p), kOccupied);
    if (t >= duration) break;
    const double speed = std::max(1e-3, s.v.norm());
    t = std::min(duration, t + std::clamp(0.25 * res / speed, 1e-4, 0.05));
  }
  const std::vector<double> d2 = SquaredDistanceTransformCells(seeds, false);
  const double r_cells = radius / res;
  const double r2 = r_cells * r_cells;
  for (std::size_t i = 0; i < n; ++i) {
    mask[i] = (d2[i] <= r2 && grid.data()[i] == kFree) ? 1 : 0;
  }
  return mask;
}

double TrajectoryCollisionCost(const Trajectory& trajectory, const PlanningMap& map,
                               const CollisionCostConfig& cc, int samples_per_segment) {
  double jc = 0.0;
  for (const PolySegment& seg : trajectory.segments()) {
    if (seg.duration <= 0.0) continue;
    int n = samples_per_segment;
    if (n <= 0) {
      // One sample per half cell at the segment's largest sampled speed.
      double v = 0.0;
      for (int k = 0; k <= 8; ++k) {
        v = std::max(v, EvaluateSegment(seg, seg.duration * k / 8.0, 1).norm());
      }
      n = std::max(1, static_cast<int>(std::ceil(2.0 * v * seg.duration / map.resolution())));
    }
    const double h = seg.duration / n;
    for (int j = 1; j <= n; ++j) {
      const double t = j == n ? seg.duration : j * h;
      const Eigen::Vector3d p = EvaluateSegment(seg, t, 0);
      const double u =
          CollisionPotential(map.InflatedDistanceBelow(p, cc.d_thr), cc.f_max, cc.d_thr, cc.k);
      if (u > 0.0) {
        Eigen::Vector3d v = EvaluateSegment(seg, t, 1);
        if (map.dim() == 2) v.z() = 0.0;
        jc += u * v.norm() * h;
      }
    }
  }
  return jc;
}

namespace {

using Clock = std::chrono::steady_clock;

double ElapsedMs(Clock::time_point t_begin) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count();
}

// The search's start state: the first dim axes of the request's derivatives (acceleration only
// under jrk control, where it is part of the state).
PrimitiveState SearchStart(const PlanRequest& request, int dim, bool jrk, bool yaw) {
  PrimitiveState start;
  start.p = request.start_p;
  if (yaw) {
    start.yaw = request.start_yaw;
    start.yaw_rate = request.start_yaw_rate;
  }
  for (int i = 0; i < dim; ++i) {
    start.v[i] = request.start_v[i];
    if (jrk) start.a[i] = request.start_a[i];
  }
  return start;
}

// kSuccess if the start is free and within the limits (up to round-off) and the goal is free.
PlanStatus CheckEnds(const PlannerConfig& c, const PlanningMap& map, const PrimitiveState& start,
                     const Eigen::Vector3d& goal) {
  if (!map.IsFree(start.p)) return PlanStatus::kInvalidStart;
  for (int i = 0; i < map.dim(); ++i) {
    if (!(std::abs(start.v[i]) <= c.v_max + kStartSlack) ||
        !(std::abs(start.a[i]) <= c.a_max + kStartSlack)) {
      return PlanStatus::kInvalidStart;
    }
  }
  if (c.yaw.mode == YawMode::kPlanned) {
    // The heading must be in view at the start if it is fast (the search checks from there).
    const bool fast = std::hypot(start.v.x(), start.v.y()) > c.yaw.speed_threshold;
    if (!(std::abs(start.yaw_rate) <= c.yaw.rate_max + kStartSlack) || !std::isfinite(start.yaw) ||
        (fast && HeadingError(start.v.x(), start.v.y(), start.yaw) > c.yaw.HalfAngleRad())) {
      return PlanStatus::kInvalidStart;
    }
  }
  if (!map.IsFree(goal)) return PlanStatus::kInvalidGoal;
  return PlanStatus::kSuccess;
}

}  // namespace

LatticeSearchOptions LatticeOptionsFromConfig(const PlannerConfig& c, const PlanningMap& map) {
  const bool jrk = c.control == ControlOrder::kJrk;
  LatticeSearchOptions opt;
  opt.dim = map.dim();
  opt.order = c.control;
  opt.axis_controls = AxisControlValues(c.u_max, c.samples, jrk ? c.EffectiveJerkLimit() : c.a_max);
  opt.dt = c.dt;
  opt.v_max = c.v_max;
  opt.a_max = c.a_max;
  opt.rho = c.rho;
  opt.goal_tolerance = c.goal_tolerance;
  opt.epsilon = c.epsilon;
  opt.heuristic = c.heuristic;
  opt.max_expansions = c.max_expansions;
  opt.max_time_ms = c.max_time_ms;
  opt.sweep = c.collision_check == CollisionCheck::kSweep;
  // The clearance shortcut's bound from the raw field (the inflated field is built only for the
  // collision cost); the shortcut changes no outcome, only how many cells are tested.
  opt.distance = &map.raw_distance_m;
  opt.distance_offset = map.InflationReach();
  return opt;
}

namespace {

// The lattice search of the nominal plan (no collision cost, no tunnel), with the request's
// goal-at-rest and stop-check options.
LatticeSearchOptions NominalOptions(const PlannerConfig& c, const PlanningMap& map,
                                    const PlanRequest& request) {
  LatticeSearchOptions opt = LatticeOptionsFromConfig(c, map);
  AddYawOptions(c, LatticeSamplesPerPrimitive(c.v_max, c.dt, map.resolution()), &opt);
  if (request.goal_at_rest) {
    opt.goal_at_rest = true;
    LatticeRestTolerances(opt.axis_controls, opt.dt, opt.order, &opt.rest_speed, &opt.rest_acc);
    opt.rest_bound =
        c.rest_bound == RestBound::kOn || (c.rest_bound == RestBound::kAuto && map.dim() == 3);
  }
  if (request.stop_check_s > 0.0) {
    opt.known_free = request.known_free;
    opt.stop_check_s = request.stop_check_s;
    opt.latency_s = request.latency_s;
    opt.a_brake = request.a_brake;
    opt.brake_keeps_acceleration = request.brake_keeps_acceleration;
    opt.stop_check_primitive_end = c.stop_check_until == StopCheckUntil::kPrimitiveEnd ||
                                   (c.stop_check_until == StopCheckUntil::kAuto && map.dim() == 2);
  }
  return opt;
}

// The request's stop check over [0, stop_check_s] (true if off).
bool StopCheckPasses(const PlanRequest& request, const PlanningMap& map, const Trajectory& traj) {
  if (!(request.stop_check_s > 0.0)) return true;
  return TrajectoryStopsInKnownFree(traj, 0.0, request.stop_check_s, request.latency_s,
                                    request.a_brake, map.inflated, *request.known_free, nullptr,
                                    request.brake_keeps_acceleration);
}

// config.smoothing through the primitives' end points with their times, if the result passes
// CheckTrajectory on the same map and limits; false (trajectory untouched) otherwise.
bool SmoothIfValid(const PlannerConfig& c, const PlanningMap& map, const PlanRequest& request,
                   const PrimitiveState& start, const std::vector<Primitive>& primitives,
                   Trajectory* trajectory) {
  std::vector<Eigen::Vector3d> waypoints;
  std::vector<double> times;
  waypoints.push_back(primitives.front().start.p);
  for (const Primitive& pr : primitives) {
    waypoints.push_back(pr.Evaluate(pr.dt).p);
    times.push_back(pr.dt);
  }
  SmoothingStart s0;
  s0.v = start.v;
  s0.a = start.a;
  const SmoothingOrder order = c.smoothing == SearchSmoothing::kMinJerk ? SmoothingOrder::kMinJerk
                                                                        : SmoothingOrder::kMinSnap;
  const Trajectory smooth = SmoothThroughWaypoints(waypoints, times, s0, order);
  if (!CheckTrajectory(smooth, map, c.v_max, c.a_max, nullptr)) return false;
  if (!StopCheckPasses(request, map, smooth)) return false;
  *trajectory = smooth;
  return true;
}

}  // namespace

PlanResult SearchPlanner::Plan(const PlanRequest& request, const PlanningMap& map) {
  const Clock::time_point t_begin = Clock::now();
  PlanResult out;
  auto finish = [&](PlanStatus status) {
    out.status = status;
    out.planning_ms = ElapsedMs(t_begin);
    return out;
  };
  const PlannerConfig& c = config_;
  const int dim = map.dim();
  if (dim != 2 && dim != 3) return finish(PlanStatus::kInvalidStart);
  CheckStopRequest(request, map);
  const bool yaw = c.yaw.mode == YawMode::kPlanned;
  const PrimitiveState start = SearchStart(request, dim, c.control == ControlOrder::kJrk, yaw);
  const PlanStatus ends = CheckEnds(c, map, start, request.goal_p);
  if (ends != PlanStatus::kSuccess) return finish(ends);
  // No chain of free cells to the goal box: no plan (planner/reachability.h), without searching.
  if (c.collision_check == CollisionCheck::kSweep &&
      !GoalBoxReachable(map.inflated, start.p, request.goal_p, c.goal_tolerance + kGoalSlack)) {
    return finish(PlanStatus::kNoPath);
  }

  const LatticeSearchOptions opt = NominalOptions(c, map, request);
  LatticeSearchResult nominal = search_.Search(start, request.goal_p, map.inflated, opt);
  out.expanded = nominal.expanded;
  if (nominal.status == PlanStatus::kNoPath && nominal.stop_rejected > 0) {
    return finish(PlanStatus::kOutrunsKnownFree);
  }
  if (nominal.status != PlanStatus::kSuccess) return finish(nominal.status);
  std::vector<Primitive> primitives = std::move(nominal.primitives);
  out.cost = nominal.cost;
  out.yaw_cost = nominal.yaw_cost;

  // search_collision_cost: the nominal plan stays if the re-plan in its tunnel fails.
  if (c.variant == PlannerVariant::kSearchCollisionCost &&
      (c.collision_cost.rho_c > 0.0 || c.collision_cost.rho_v > 0.0) && !primitives.empty()) {
    RefineInTunnel(start, request.goal_p, map, opt, t_begin, &primitives, &out);
  }

  out.trajectory = TrajectoryFromPrimitives(primitives, start.p);
  if (yaw) out.trajectory.yaw = start.yaw;
  // Planned yaw: no smoothing (the heading check holds for the primitives, not a polynomial).
  const bool smoothed = !yaw && c.smoothing != SearchSmoothing::kNone && !primitives.empty() &&
                        SmoothIfValid(c, map, request, start, primitives, &out.trajectory);
  if (request.goal_at_rest) {
    Eigen::Vector3d goal = request.goal_p;
    if (dim == 2) goal.z() = start.p.z();
    if (!AppendRestTail(request, map, goal, &out)) return finish(PlanStatus::kRestTailBlocked);
  }
  // The search checked its own sample states; this is the check the loop applies.
  if (!StopCheckPasses(request, map, out.trajectory)) {
    return finish(PlanStatus::kOutrunsKnownFree);
  }
  // Jc with the search's own sampling of primitives (one per half cell for a smoothed plan).
  const int samples = smoothed ? 0 : LatticeSamplesPerPrimitive(c.v_max, c.dt, map.resolution());
  out.collision_cost = TrajectoryCollisionCost(out.trajectory, map, c.collision_cost, samples);
  out.min_clearance_m =
      CheckTrajectoryDetailed(out.trajectory, map, c.v_max, c.a_max).min_clearance_m;
  return finish(PlanStatus::kSuccess);
}

bool SearchPlanner::AppendRestTail(const PlanRequest& request, const PlanningMap& map,
                                   const Eigen::Vector3d& goal, PlanResult* out) const {
  const PlannerConfig& c = config_;
  TrajectorySample end = out->trajectory.Sample(out->trajectory.duration());
  // Under acc control the reference's acceleration jumps at every primitive: the tail starts
  // from zero acceleration rather than first undoing the last primitive's.
  if (c.control != ControlOrder::kJrk) end.a.setZero();
  // To the goal (MakeSettleTrajectory, then slower: its duration keeps the limits from rest only,
  // not from the small residual speed), else straight braking. (2-D: the end state and the goal
  // share the start height, so the quintic stays there.)
  const Trajectory settle = MakeSettleTrajectory(end, goal, c.v_max, c.a_max);
  constexpr double kSettleStretch[] = {1.0, 1.5, 2.0};
  // Planned yaw: a tail that holds the last heading may only move faster than the heading
  // constraint's speed threshold along that heading. One more attempt to the goal slowly enough
  // that a quintic from rest would peak at 0.8 x the threshold (peak 1.875 D / T), before the
  // straight brake, which stops short of the goal.
  const bool planned_yaw = c.yaw.mode == YawMode::kPlanned;
  const double slow_duration =
      std::max(kSettleStretch[2] * settle.duration(),
               1.875 * (goal - end.p).norm() / (0.8 * c.yaw.speed_threshold));
  const int attempts = planned_yaw ? 5 : 4;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const bool brake = attempt == attempts - 1;
    const Trajectory tail =
        attempt == 0  ? settle
        : brake       ? MakeBrakingTrajectory(end, c.a_max)
        : attempt < 3 ? MakeQuinticToRest(end, goal, kSettleStretch[attempt] * settle.duration())
                      : MakeQuinticToRest(end, goal, slow_duration);
    if (!CheckTrajectory(tail, map, c.v_max, c.a_max, nullptr)) continue;
    Trajectory full = out->trajectory;
    AppendTrajectory(&full, tail);
    if (!StopCheckPasses(request, map, full)) continue;
    if (c.yaw.mode == YawMode::kPlanned) {
      // The tail holds the last heading (AppendTrajectory): its motion must stay in view.
      HeadingConstraint hc;
      hc.half_angle = c.yaw.HalfAngleRad();
      hc.speed_threshold = c.yaw.speed_threshold;
      constexpr double kTailCheckStep_s = 1e-3;
      if (HeadingErrorExcess(full, hc, out->trajectory.duration(), full.duration(),
                             kTailCheckStep_s) > 0.0) {
        continue;
      }
    }
    out->trajectory = std::move(full);
    out->cost += IntegralSquaredDerivative(tail, c.control == ControlOrder::kJrk ? 3 : 2) +
                 c.rho * tail.duration();
    return true;
  }
  return false;
}

void SearchPlanner::RefineInTunnel(const PrimitiveState& start, const Eigen::Vector3d& goal,
                                   const PlanningMap& map, const LatticeSearchOptions& nominal,
                                   std::chrono::steady_clock::time_point t_begin,
                                   std::vector<Primitive>* primitives, PlanResult* out) {
  const PlannerConfig& c = config_;
  const Trajectory nominal_traj = TrajectoryFromPrimitives(*primitives, start.p);
  const std::vector<float> potential = CollisionPotentialGrid(map, c.collision_cost);
  const std::vector<std::uint8_t> tunnel =
      TunnelMask(map, nominal_traj, c.collision_cost.tunnel_radius);
  std::vector<float> gradient;
  LatticeSearchOptions opt = nominal;
  opt.potential = &potential;
  opt.rho_c = c.collision_cost.rho_c;
  if (c.collision_cost.rho_v > 0.0) {
    gradient = CollisionPotentialGradientGrid(map, potential);
    opt.potential_gradient = &gradient;
    opt.rho_v = c.collision_cost.rho_v;
  }
  opt.allowed = &tunnel;
  // What is left of both budgets after the nominal search.
  const double used_ms = ElapsedMs(t_begin);
  opt.max_time_ms = std::max(1e-3, c.max_time_ms - used_ms);
  opt.max_expansions = std::max<std::int64_t>(1, c.max_expansions - out->expanded);
  LatticeSearchResult refined = search_.Search(start, goal, map.inflated, opt);
  out->expanded += refined.expanded;
  if (refined.status == PlanStatus::kSuccess) {
    *primitives = std::move(refined.primitives);
    out->cost = refined.cost;
    out->yaw_cost = refined.yaw_cost;
  }
}

}  // namespace quadloop::planner
