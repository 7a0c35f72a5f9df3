#include "planner/safe_stop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "config/check.h"
#include "planner/search_planner.h"

namespace quadloop::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStartSlack = 1e-9;  // as the planners' start checks

void CheckMask(const OccupancyGrid& grid, const std::vector<std::uint8_t>& known_free) {
  QUADLOOP_CHECK(known_free.size() == static_cast<std::size_t>(grid.num_cells()),
                 "safe stop: the known-free mask does not have one entry per grid cell");
}

// Index of p's cell (first dim axes, rounded as OccupancyGrid::CellOf), -1 outside the grid
// or for a non-finite p.
std::int64_t CellIndex(const OccupancyGrid& grid, const Eigen::Vector3d& p) {
  Eigen::Vector3i c(0, 0, 0);
  for (int i = 0; i < grid.dim(); ++i) {
    const double f = std::floor((p[i] - grid.origin()[i]) / grid.resolution());
    if (!(f >= 0.0 && f < grid.size()[i])) return -1;
    c[i] = static_cast<int>(f);
  }
  return grid.Index(c);
}

bool KnownFreeAt(const OccupancyGrid& grid, const std::vector<std::uint8_t>& known_free,
                 const Eigen::Vector3d& p) {
  const std::int64_t idx = CellIndex(grid, p);
  return idx >= 0 && known_free[static_cast<std::size_t>(idx)] != 0;
}

// Walks the cells crossed by p + s d, s in [0, length] (d of unit length on the first dim axes,
// zero beyond; p's own cell known free), cell by cell (Amanatides-Woo): the s at which the ray
// first enters a cell that is not known free or lies outside the grid, +inf if none before
// length. Ties (a cell corner) step one axis at a time, so the corner's side cells are tested.
double FirstBlockedDistance(const OccupancyGrid& grid, const std::vector<std::uint8_t>& known_free,
                            const Eigen::Vector3d& p, const Eigen::Vector3d& d, double length) {
  const double res = grid.resolution();
  Eigen::Vector3i c(0, 0, 0);
  double t_max[3] = {kInf, kInf, kInf}, t_delta[3] = {kInf, kInf, kInf};
  int step[3] = {0, 0, 0};
  for (int i = 0; i < grid.dim(); ++i) {
    // Cell coordinates as CellOf computes them, so boundaries fall where CellOf rounds.
    const double f = (p[i] - grid.origin()[i]) / res;
    c[i] = static_cast<int>(std::floor(f));
    if (d[i] == 0.0) continue;
    step[i] = d[i] > 0.0 ? 1 : -1;
    const double boundary = d[i] > 0.0 ? c[i] + 1.0 : static_cast<double>(c[i]);
    t_max[i] = (boundary - f) * res / d[i];
    t_delta[i] = res / std::abs(d[i]);
  }
  while (true) {
    int k = 0;
    for (int i = 1; i < 3; ++i) {
      if (t_max[i] < t_max[k]) k = i;
    }
    const double s_next = t_max[k];
    // At s_next == length the end point lies on the boundary; its cell (as CellOf rounds) is
    // the caller's to test.
    if (s_next >= length) return kInf;
    c[k] += step[k];
    t_max[k] += t_delta[k];
    if (!grid.InBounds(c) || known_free[static_cast<std::size_t>(grid.Index(c))] == 0) {
      return s_next;
    }
  }
}

// The trajectory's positions (at most half a cell apart) all lie on known-free cells.
bool PositionsOnKnownFree(const Trajectory& traj, const OccupancyGrid& grid,
                          const std::vector<std::uint8_t>& known_free) {
  const double res = grid.resolution();
  for (const PolySegment& seg : traj.segments()) {
    double peak = 1e-3;
    constexpr int kProbe = 64;
    for (int i = 0; i <= kProbe; ++i) {
      peak = std::max(peak, EvaluateSegment(seg, seg.duration * i / kProbe, 1).norm());
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(seg.duration * peak / (0.25 * res))));
    for (int i = 0; i <= steps; ++i) {
      if (!KnownFreeAt(grid, known_free, EvaluateSegment(seg, seg.duration * i / steps, 0))) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> KnownFreeMask(const PlanningMap& map) {
  std::vector<std::uint8_t> mask;
  KnownFreeMask(map, &mask);
  return mask;
}

void KnownFreeMask(const PlanningMap& map, std::vector<std::uint8_t>* mask_ptr) {
  const std::vector<std::int8_t>& raw = map.raw.data();
  const std::vector<std::int8_t>& inflated = map.inflated.data();
  QUADLOOP_CHECK(raw.size() == inflated.size(), "KnownFreeMask: raw and inflated grids differ");
  std::vector<std::uint8_t>& mask = *mask_ptr;
  mask.resize(raw.size());
  const std::int8_t* r = raw.data();
  const std::int8_t* f = inflated.data();
  std::uint8_t* m = mask.data();
  const std::size_t n = raw.size();  // in a local: the byte stores would reload raw.size()
  for (std::size_t i = 0; i < n; ++i) {
    m[i] = static_cast<std::uint8_t>((r[i] != kUnknown) & (f[i] == kFree));
  }
}

Eigen::Vector3d BrakingDisplacement(const TrajectorySample& s, double a_brake) {
  QUADLOOP_CHECK(a_brake > 0.0, "BrakingDisplacement: a_brake must be > 0");
  const double T = BrakingDuration(s, a_brake);
  return 0.5 * s.v * T + s.a * T * T / 12.0;
}

Eigen::Vector3d StopDisplacement(const TrajectorySample& s, double latency_s, double a_brake) {
  QUADLOOP_CHECK(latency_s >= 0.0, "StopDisplacement: latency_s must be >= 0");
  return s.v * latency_s + BrakingDisplacement(s, a_brake);
}

bool StopInKnownFree(const TrajectorySample& s, double latency_s, double a_brake,
                     const OccupancyGrid& grid, const std::vector<std::uint8_t>& known_free) {
  CheckMask(grid, known_free);
  Eigen::Vector3d delta = StopDisplacement(s, latency_s, a_brake);
  if (grid.dim() == 2) delta.z() = 0.0;
  const Eigen::Vector3d p1 = s.p + delta;
  if (!KnownFreeAt(grid, known_free, s.p) || !KnownFreeAt(grid, known_free, p1)) return false;
  const double length = delta.norm();
  if (length == 0.0) return true;
  return std::isinf(FirstBlockedDistance(grid, known_free, s.p, delta / length, length));
}

double KnownFreeRange(const Eigen::Vector3d& p, const Eigen::Vector3d& direction,
                      const OccupancyGrid& grid, const std::vector<std::uint8_t>& known_free,
                      double max_range) {
  CheckMask(grid, known_free);
  QUADLOOP_CHECK(max_range >= 0.0 && std::isfinite(max_range),
                 "KnownFreeRange: max_range must be finite and >= 0");
  Eigen::Vector3d d = direction;
  if (grid.dim() == 2) d.z() = 0.0;
  const double n = d.norm();
  QUADLOOP_CHECK(n > 0.0 && std::isfinite(n), "KnownFreeRange: direction must be non-zero");
  if (!KnownFreeAt(grid, known_free, p)) return 0.0;
  return std::min(max_range, FirstBlockedDistance(grid, known_free, p, d / n, max_range));
}

bool TrajectoryStopsInKnownFree(const Trajectory& traj, double t_from, double t_to,
                                double latency_s, double a_brake, const OccupancyGrid& grid,
                                const std::vector<std::uint8_t>& known_free, double* first_fail_t,
                                bool keep_acceleration) {
  if (first_fail_t != nullptr) *first_fail_t = -1.0;
  if (traj.empty()) return true;
  const double t0 = std::max(0.0, t_from), t1 = std::min(traj.duration(), t_to);
  if (!(t0 <= t1)) return true;
  // Segment starts strictly inside (t0, t1), in order.
  std::vector<double> starts;
  double acc = 0.0;
  for (const PolySegment& seg : traj.segments()) {
    acc += seg.duration;
    if (acc > t0 && acc < t1) starts.push_back(acc);
  }
  const double half_cell = 0.5 * grid.resolution();
  std::size_t b = 0;
  double t = t0;
  while (true) {
    TrajectorySample s = traj.Sample(t);
    if (!keep_acceleration) s.a.setZero();
    if (!StopInKnownFree(s, latency_s, a_brake, grid, known_free)) {
      if (first_fail_t != nullptr) *first_fail_t = t;
      return false;
    }
    if (t >= t1) return true;
    Eigen::Vector3d v = s.v;
    if (grid.dim() == 2) v.z() = 0.0;
    double next = t + std::min(kStopCheckMaxStep_s, half_cell / std::max(v.norm(), 1e-9));
    while (b < starts.size() && starts[b] <= t) ++b;
    if (b < starts.size() && starts[b] < next) next = starts[b];
    t = std::min(next, t1);
  }
}

void CheckStopRequest(const PlanRequest& request, const PlanningMap& map) {
  if (!(request.stop_check_s > 0.0)) return;
  QUADLOOP_CHECK(
      request.known_free != nullptr && request.known_free->size() == map.inflated.data().size(),
      "plan request: stop_check_s > 0 needs known_free with one entry per map cell");
  QUADLOOP_CHECK(request.latency_s >= 0.0 && std::isfinite(request.latency_s),
                 "plan request: stop_check_s > 0 needs a finite latency_s >= 0");
  QUADLOOP_CHECK(request.a_brake > 0.0 && std::isfinite(request.a_brake),
                 "plan request: stop_check_s > 0 needs a finite a_brake > 0");
}

StopPlanner::StopPlanner(const PlannerConfig& config) : config_(config) { config_.Validate(); }

PlanResult StopPlanner::Plan(const PlanRequest& from, const PlanningMap& map,
                             const std::vector<std::uint8_t>& known_free) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t_begin = Clock::now();
  PlanResult out;
  auto finish = [&](PlanStatus status) {
    out.status = status;
    if (status != PlanStatus::kSuccess) out.trajectory = Trajectory();
    out.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_begin).count();
    return out;
  };
  const PlannerConfig& c = config_;
  const int dim = map.dim();
  if (dim != 2 && dim != 3) return finish(PlanStatus::kInvalidStart);
  CheckMask(map.inflated, known_free);
  const bool jrk = c.control == ControlOrder::kJrk;
  PrimitiveState start;
  start.p = from.start_p;
  for (int i = 0; i < dim; ++i) {
    start.v[i] = from.start_v[i];
    if (jrk) start.a[i] = from.start_a[i];
    if (!(std::abs(start.v[i]) <= c.v_max + kStartSlack) ||
        !(std::abs(start.a[i]) <= c.a_max + kStartSlack)) {
      return finish(PlanStatus::kInvalidStart);
    }
  }
  if (!KnownFreeAt(map.inflated, known_free, start.p)) return finish(PlanStatus::kInvalidStart);

  LatticeSearchOptions opt = LatticeOptionsFromConfig(c, map);
  opt.goal_anywhere = true;
  opt.goal_at_rest = true;
  LatticeRestTolerances(opt.axis_controls, opt.dt, opt.order, &opt.rest_speed, &opt.rest_acc);
  opt.allowed = &known_free;
  opt.max_expansions = c.stop_max_expansions;
  const LatticeSearchResult r = search_.Search(start, start.p, map.inflated, opt);
  out.expanded = r.expanded;
  if (r.status != PlanStatus::kSuccess) return finish(r.status);

  // The quintic to exact rest: straight braking, else back to the rest state's position.
  Trajectory traj = TrajectoryFromPrimitives(r.primitives, start.p);
  TrajectorySample end = traj.Sample(traj.duration());
  if (!jrk) end.a.setZero();  // acc control: see SearchPlanner::AppendRestTail
  bool tailed = false;
  for (int attempt = 0; attempt < 2 && !tailed; ++attempt) {
    // (2-D: the end state has no vertical motion, so neither has the quintic.)
    const Trajectory tail = attempt == 0 ? MakeBrakingTrajectory(end, c.a_max)
                                         : MakeSettleTrajectory(end, end.p, c.v_max, c.a_max);
    if (!CheckTrajectory(tail, map, c.v_max, c.a_max, nullptr) ||
        !PositionsOnKnownFree(tail, map.inflated, known_free)) {
      continue;
    }
    out.cost = r.cost + IntegralSquaredDerivative(tail, jrk ? 3 : 2) + c.rho * tail.duration();
    AppendTrajectory(&traj, tail);
    tailed = true;
  }
  if (!tailed) return finish(PlanStatus::kRestTailBlocked);
  out.trajectory = std::move(traj);
  out.collision_cost = TrajectoryCollisionCost(out.trajectory, map, c.collision_cost, 0);
  out.min_clearance_m =
      CheckTrajectoryDetailed(out.trajectory, map, c.v_max, c.a_max).min_clearance_m;
  return finish(PlanStatus::kSuccess);
}

PlanResult PlanStop(const PlannerConfig& config, const PlanRequest& from, const PlanningMap& map,
                    const std::vector<std::uint8_t>& known_free) {
  StopPlanner planner(config);
  return planner.Plan(from, map, known_free);
}

}  // namespace quadloop::planner
