#include "planner/path_based_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "planner/grid_search.h"
#include "planner/polynomial_smoothing.h"
#include "planner/safe_stop.h"
#include "planner/search_planner.h"

namespace quadloop::planner {
namespace {

constexpr double kStartSlack = 1e-9;   // same tolerance on the start state as the search planner
constexpr int kMaxTimeStretches = 10;  // limit violations: all times stretched, this often,
constexpr double kMinStretch = 1.05;   // by a factor in [kMinStretch, kMaxStretch]
constexpr double kMaxStretch = 2.0;
constexpr int kLocalStretches = 5;  // of them, stretching only the segments over a limit
// A profile plan that fails the stop check is fitted again with its speed cap times
// kStopCheckSlowdown, at most kStopCheckRetries times.
constexpr int kStopCheckRetries = 4;
constexpr double kStopCheckSlowdown = 0.75;
constexpr double kMinSegmentTime = 0.05;  // s, keeps the smoothing well-posed

// Per polynomial segment: does any sample (<= half a cell apart) hit the inflated map?
std::vector<bool> CollidingSegments(const Trajectory& traj, const PlanningMap& map) {
  std::vector<bool> out;
  for (const PolySegment& s : traj.segments()) {
    Trajectory one;
    one.Append(s);
    out.push_back(!CheckTrajectoryDetailed(one, map, 1e300, 1e300).collision_free);
  }
  return out;
}

// On a 2-D map: exactly constant height (the solve leaves round-off in z).
Trajectory FlattenZ(const Trajectory& traj, double z) {
  Trajectory out;
  out.yaw = traj.yaw;
  for (PolySegment s : traj.segments()) {
    s.coeffs.row(2).setZero();
    s.coeffs(2, 0) = z;
    out.Append(std::move(s));
  }
  return out;
}

using Clock = std::chrono::steady_clock;

double ElapsedMs(Clock::time_point t_begin) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count();
}

// kSuccess if the start is free with finite derivatives and a speed within the limit (up to
// round-off), and the goal is free.
PlanStatus CheckEnds(const PlannerConfig& c, const PlanningMap& map, const Eigen::Vector3d& start,
                     const SmoothingStart& s0, const Eigen::Vector3d& goal) {
  if (!map.IsFree(start) || !s0.v.allFinite() || !s0.a.allFinite() ||
      s0.v.cwiseAbs().maxCoeff() > c.v_max + kStartSlack) {
    return PlanStatus::kInvalidStart;
  }
  if (!map.IsFree(goal)) return PlanStatus::kInvalidGoal;
  return PlanStatus::kSuccess;
}

// The polynomial's waypoints: the exact start and goal around the path's cell centres (each
// shares its cell with its neighbour, so the joining segments are collision-free), coincident
// points dropped, then shortcut if configured. 2-D: all at height z.
std::vector<Eigen::Vector3d> PathWaypoints(const PlannerConfig& c, const PlanningMap& map,
                                           const Eigen::Vector3d& start,
                                           const Eigen::Vector3d& goal, const GridPath& path) {
  std::vector<Eigen::Vector3d> raw{start};
  raw.insert(raw.end(), path.points_W.begin(), path.points_W.end());
  raw.push_back(goal);
  if (map.dim() == 2) {
    for (Eigen::Vector3d& p : raw) p.z() = start.z();
  }
  std::vector<Eigen::Vector3d> pts;
  for (const Eigen::Vector3d& p : raw) {
    if (pts.empty() || (p - pts.back()).norm() > 1e-9) pts.push_back(p);
  }
  if (pts.size() == 1) pts.push_back(goal);  // start == goal: one segment in place
  std::vector<Eigen::Vector3d> waypoints = c.path_based.shortcut ? ShortcutPath(map, pts) : pts;
  if (waypoints.size() < 2) waypoints = pts;
  return waypoints;
}

class PathBasedPlanner : public Planner {
 public:
  explicit PathBasedPlanner(const PlannerConfig& config)
      : config_(config), order_(config.path_based.order) {}

  PlanResult Plan(const PlanRequest& request, const PlanningMap& map) override;

 private:
  // Segment times: the speed profile along the path (PathSpeedProfile, from the start speed),
  // or rest-to-rest trapezoidal per segment, the first one also leaving time to brake from the
  // start speed.
  // profile_v_max: the profile's speed cap (config v_max, lower on a re-try after a failed stop
  // check).
  std::vector<double> AllocateTimes(const std::vector<Eigen::Vector3d>& w,
                                    const Eigen::Vector3d& v0, double profile_v_max) const {
    if (config_.path_based.time_allocation == TimeAllocation::kProfile) {
      return PathSpeedProfile(w, v0.norm(), profile_v_max, config_.a_max, kMinSegmentTime)
          .segment_times;
    }
    std::vector<double> t;
    for (std::size_t i = 1; i < w.size(); ++i) {
      t.push_back(std::max(kMinSegmentTime, TrapezoidalTime((w[i] - w[i - 1]).norm(), config_.v_max,
                                                            config_.a_max)));
    }
    if (!t.empty()) t[0] = std::max(t[0], v0.norm() / config_.a_max);
    return t;
  }

  // Polynomial through the waypoints, refined until it is collision-free and within the
  // limits: kSuccess with out's trajectory and costs set, or why not.
  PlanStatus FitPolynomial(std::vector<Eigen::Vector3d> waypoints, const SmoothingStart& s0,
                           const PlanningMap& map, double start_z, double profile_v_max,
                           Clock::time_point t_begin, PlanResult* out) const;
  // Splits every segment of traj that collides at its midpoint (on the free straight segment
  // between its waypoints, so the polynomial is pulled toward it); each half keeps the time
  // stretch already applied to the segment.
  void SplitCollidingSegments(const Trajectory& traj, const PlanningMap& map,
                              const SmoothingStart& s0, double profile_v_max,
                              std::vector<Eigen::Vector3d>* waypoints,
                              std::vector<double>* base_times, std::vector<double>* times) const;
  // Uniform time scaling by s divides v by s and a by s^2 (exactly so from rest); a small
  // margin covers the start state, which does not scale. The first kLocalStretches times only
  // the segments that exceed a limit are stretched (by their own ratio), so that one fast
  // corner does not slow the whole path; after that all segments.
  void StretchTimes(const Trajectory& traj, const TrajectoryCheck& check, int attempt,
                    std::vector<double>* times) const;

  PlannerConfig config_;
  SmoothingOrder order_;
};

PlanResult PathBasedPlanner::Plan(const PlanRequest& request, const PlanningMap& map) {
  const Clock::time_point t_begin = Clock::now();
  PlanResult out;
  auto finish = [&](PlanStatus status) {
    out.status = status;
    if (status != PlanStatus::kSuccess) out.trajectory = Trajectory();
    out.planning_ms = ElapsedMs(t_begin);
    return out;
  };
  const PlannerConfig& c = config_;
  const int dim = map.dim();
  if (dim != 2 && dim != 3) return finish(PlanStatus::kInvalidStart);
  CheckStopRequest(request, map);

  // On a 2-D map the plan stays at the start height with no vertical motion.
  SmoothingStart s0;
  for (int i = 0; i < dim; ++i) {
    s0.v[i] = request.start_v[i];
    s0.a[i] = request.start_a[i];
  }
  Eigen::Vector3d goal = request.goal_p;
  if (dim == 2) goal.z() = request.start_p.z();
  const PlanStatus ends = CheckEnds(c, map, request.start_p, s0, goal);
  if (ends != PlanStatus::kSuccess) return finish(ends);

  GridSearchOptions gopt;
  gopt.connectivity = c.path_based.connectivity;
  gopt.max_expansions = c.max_expansions;
  const GridPath path = GridAStar(map, request.start_p, goal, gopt);
  out.expanded = path.expanded;
  if (!path) return finish(path.status);
  // max_time_ms is checked between stages.
  if (ElapsedMs(t_begin) > c.max_time_ms) return finish(PlanStatus::kBudgetExhausted);

  const std::vector<Eigen::Vector3d> waypoints = PathWaypoints(c, map, request.start_p, goal, path);
  out.grid_path = {request.start_p};
  out.grid_path.insert(out.grid_path.end(), path.points_W.begin(), path.points_W.end());
  out.grid_path.push_back(goal);
  if (dim == 2) {
    for (Eigen::Vector3d& p : out.grid_path) p.z() = request.start_p.z();
  }
  out.waypoints = waypoints;
  // The polynomial ends at rest at the goal, so goal_at_rest holds as it is; the stop check is
  // a post-check of the fitted trajectory. With the speed profile a plan that fails it is
  // fitted again with the profile's speed cap lowered (the search planner's stop check slows
  // it down in the same way, inside its search); rest-to-rest times are not re-tried.
  const int attempts =
      c.path_based.time_allocation == TimeAllocation::kProfile && request.stop_check_s > 0.0
          ? 1 + kStopCheckRetries
          : 1;
  double profile_v_max = c.v_max;
  for (int attempt = 0; attempt < attempts; ++attempt, profile_v_max *= kStopCheckSlowdown) {
    const PlanStatus fit =
        FitPolynomial(waypoints, s0, map, request.start_p.z(), profile_v_max, t_begin, &out);
    if (fit != PlanStatus::kSuccess) return finish(fit);
    if (request.stop_check_s <= 0.0 ||
        TrajectoryStopsInKnownFree(out.trajectory, 0.0, request.stop_check_s, request.latency_s,
                                   request.a_brake, map.inflated, *request.known_free, nullptr,
                                   request.brake_keeps_acceleration)) {
      return finish(PlanStatus::kSuccess);
    }
    if (ElapsedMs(t_begin) > c.max_time_ms) break;
  }
  return finish(PlanStatus::kOutrunsKnownFree);
}

PlanStatus PathBasedPlanner::FitPolynomial(std::vector<Eigen::Vector3d> waypoints,
                                           const SmoothingStart& s0, const PlanningMap& map,
                                           double start_z, double profile_v_max,
                                           Clock::time_point t_begin, PlanResult* out) const {
  const PlannerConfig& c = config_;
  std::vector<double> base_times = AllocateTimes(waypoints, s0.v, profile_v_max);
  std::vector<double> times = base_times;
  int refinements = 0, stretches = 0;
  while (true) {
    Trajectory traj = SmoothThroughWaypoints(waypoints, times, s0, order_);
    if (map.dim() == 2) traj = FlattenZ(traj, start_z);
    const TrajectoryCheck check = CheckTrajectoryDetailed(traj, map, c.v_max, c.a_max);
    if (check.collision_free && check.within_limits) {
      const double jq = IntegralSquaredDerivative(traj, c.control == ControlOrder::kJrk ? 3 : 2);
      out->cost = jq + c.rho * traj.duration();
      out->collision_cost = TrajectoryCollisionCost(traj, map, c.collision_cost, 0);
      out->min_clearance_m = check.min_clearance_m;
      out->trajectory = std::move(traj);
      return PlanStatus::kSuccess;
    }
    if (ElapsedMs(t_begin) > c.max_time_ms) return PlanStatus::kBudgetExhausted;
    // A collision is fixed by more waypoints, a limit violation by more time.
    if (!check.collision_free) {
      if (refinements >= c.path_based.max_refinements) return PlanStatus::kNoPath;
      ++refinements;
      SplitCollidingSegments(traj, map, s0, profile_v_max, &waypoints, &base_times, &times);
      continue;
    }
    if (stretches >= kMaxTimeStretches) return PlanStatus::kNoPath;
    StretchTimes(traj, check, stretches, &times);
    ++stretches;
  }
}

void PathBasedPlanner::SplitCollidingSegments(const Trajectory& traj, const PlanningMap& map,
                                              const SmoothingStart& s0, double profile_v_max,
                                              std::vector<Eigen::Vector3d>* waypoints,
                                              std::vector<double>* base_times,
                                              std::vector<double>* times) const {
  const std::vector<bool> colliding = CollidingSegments(traj, map);
  std::vector<Eigen::Vector3d> w2{waypoints->front()};
  std::vector<double> stretch2;
  for (std::size_t k = 0; k < times->size(); ++k) {
    const double stretch = (*times)[k] / (*base_times)[k];
    if (colliding[k]) {
      w2.push_back(0.5 * ((*waypoints)[k] + (*waypoints)[k + 1]));
      stretch2.push_back(stretch);
    }
    w2.push_back((*waypoints)[k + 1]);
    stretch2.push_back(stretch);
  }
  *waypoints = std::move(w2);
  *base_times = AllocateTimes(*waypoints, s0.v, profile_v_max);
  *times = *base_times;
  for (std::size_t k = 0; k < times->size(); ++k) (*times)[k] *= stretch2[k];
}

void PathBasedPlanner::StretchTimes(const Trajectory& traj, const TrajectoryCheck& check,
                                    int attempt, std::vector<double>* times) const {
  const auto stretch = [&](double max_speed, double max_acc) {
    const double ratio = std::max(max_speed / config_.v_max, std::sqrt(max_acc / config_.a_max));
    return std::clamp(1.02 * ratio, kMinStretch, kMaxStretch);
  };
  if (config_.path_based.time_allocation == TimeAllocation::kProfile && attempt < kLocalStretches &&
      traj.segments().size() == times->size()) {
    constexpr double kSlack = 1e-6;  // CheckTrajectoryDetailed's
    bool any = false;
    constexpr int kSamples = 64;
    for (std::size_t k = 0; k < times->size(); ++k) {
      const PolySegment& seg = traj.segments()[k];
      double max_speed = 0.0, max_acc = 0.0;
      for (int i = 0; i <= kSamples; ++i) {
        const double t = seg.duration * i / kSamples;
        max_speed = std::max(max_speed, EvaluateSegment(seg, t, 1).cwiseAbs().maxCoeff());
        max_acc = std::max(max_acc, EvaluateSegment(seg, t, 2).cwiseAbs().maxCoeff());
      }
      if (max_speed > config_.v_max + kSlack || max_acc > config_.a_max + kSlack) {
        (*times)[k] *= stretch(max_speed, max_acc);
        any = true;
      }
    }
    if (any) return;
  }
  const double s = stretch(check.max_speed, check.max_acc);
  for (double& t : *times) t *= s;
}

}  // namespace

std::unique_ptr<Planner> MakePathBasedPlanner(const PlannerConfig& config) {
  config.Validate();
  return std::make_unique<PathBasedPlanner>(config);
}

}  // namespace quadloop::planner
