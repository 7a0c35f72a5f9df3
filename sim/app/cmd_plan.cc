// quadloop plan: plan once (or N times) on a benchmark-format map file and print the result.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planner/map_file.h"
#include "planner/planner.h"
#include "sim/app/commands.h"
#include "sim/loop/smoothness.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"

namespace quadloop::app {

namespace {

struct PlanOptions {
  std::string map = std::string(QUADLOOP_SOURCE_DIR) + "/worlds/maps/corridor.yaml";  // map file
  std::string config;             // scenario YAML; empty: code defaults
  std::vector<std::string> sets;  // key.path=value overrides
  int repeat = 1;                 // planning runs; planning_ms is their median
  std::string out;                // CSV of the trajectory; empty: none
  std::string out_path;           // CSV of the geometric path and the trajectory's joints
  bool goal_at_rest = false;      // PlanRequest::goal_at_rest, as every plan of the closed loop
};

// kind,x,y,z rows: `grid` the grid A* path and `waypoint` the waypoints fitted through
// (path_based only, PlanResult::grid_path and ::waypoints), `joint` the trajectory's segment
// ends from its start (every planner: primitives of the search, polynomial pieces).
void WritePathCsv(const std::string& path, const planner::PlanResult& result) {
  std::ofstream f(path);
  if (!f) throw sim::UserError("--out-path: " + path + ": cannot be written");
  f << "kind,x,y,z\n" << std::setprecision(10);
  const auto rows = [&f](const char* kind, const std::vector<Eigen::Vector3d>& points) {
    for (const Eigen::Vector3d& p : points) {
      f << kind << ',' << p.x() << ',' << p.y() << ',' << p.z() << '\n';
    }
  };
  rows("grid", result.grid_path);
  rows("waypoint", result.waypoints);
  std::vector<Eigen::Vector3d> joints;
  double t = 0.0;
  if (!result.trajectory.empty()) joints.push_back(result.trajectory.Sample(0.0).p);
  for (const planner::PolySegment& seg : result.trajectory.segments()) {
    t += seg.duration;
    joints.push_back(result.trajectory.Sample(t).p);
  }
  rows("joint", joints);
  if (!f) throw sim::UserError("--out-path: " + path + ": write failed");
}

// The smoothness of a planned trajectory as the loop measures a reference (sim/loop/smoothness.h),
// sampled at 500 Hz.
sim::Smoothness TrajectorySmoothness(const planner::Trajectory& traj) {
  sim::SmoothnessMeter meter;
  const double dt = 0.002;
  const long n = static_cast<long>(std::ceil(traj.duration() / dt));
  for (long i = 0; i <= n; ++i) {
    const double t = std::min(static_cast<double>(i) * dt, traj.duration());
    const planner::TrajectorySample s = traj.Sample(t);
    meter.AddReference(t, s.v, s.a);
  }
  return meter.Result();
}

void WriteTrajectoryCsv(const std::string& path, const planner::Trajectory& traj) {
  std::ofstream f(path);
  if (!f) throw sim::UserError("--out: " + path + ": cannot be written");
  f << "t,px,py,pz,vx,vy,vz,ax,ay,az\n" << std::setprecision(10);
  const double step = 0.01;
  const int n = static_cast<int>(std::floor(traj.duration() / step + 1e-9));
  for (int i = 0; i <= n + 1; ++i) {
    const double t = std::min(i * step, traj.duration());
    const planner::TrajectorySample s = traj.Sample(t);
    f << t << ',' << s.p.x() << ',' << s.p.y() << ',' << s.p.z() << ',' << s.v.x() << ',' << s.v.y()
      << ',' << s.v.z() << ',' << s.a.x() << ',' << s.a.y() << ',' << s.a.z() << '\n';
    if (t >= traj.duration()) break;
  }
  if (!f) throw sim::UserError("--out: " + path + ": write failed");
}

void RunPlan(const PlanOptions& o) {
  if (o.repeat < 1) {
    throw sim::UserError("--repeat: " + std::to_string(o.repeat) + ": allowed >= 1");
  }
  const sim::ScenarioConfig config = sim::LoadScenario(o.config, o.sets);
  const planner::MapFile map_file = planner::LoadMapFile(o.map);  // MapError propagates
  const planner::PlannerConfig& pc = config.planner;
  const planner::PlanningMap map =
      planner::BuildPlanningMap(map_file.grid, pc.robot_radius, pc.unknown_is_occupied);
  planner::PlanRequest request;
  request.start_p = config.IsGiven("mission.start") ? config.mission.start : map_file.start;
  request.goal_p = config.IsGiven("mission.goal") ? config.mission.goal : map_file.goal;
  request.start_v = config.mission.start_velocity;
  request.goal_at_rest = o.goal_at_rest;
  std::unique_ptr<planner::Planner> planner = planner::MakePlanner(pc);
  planner::PlanResult result;
  std::vector<double> ms;
  for (int i = 0; i < o.repeat; ++i) {
    result = planner->Plan(request, map);
    ms.push_back(result.planning_ms);
  }
  std::sort(ms.begin(), ms.end());
  const double median =
      ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
  nlohmann::ordered_json j;
  j["status"] = planner::ToString(result.status);
  j["variant"] = config::NameOf(pc.variant);
  j["cost"] = result.cost;
  j["duration_s"] = result.trajectory.duration();
  j["expanded"] = result.expanded;
  j["planning_ms"] = median;
  j["collision_cost"] = result.collision_cost;
  j["min_clearance_m"] = result.min_clearance_m;
  j["start"] = {request.start_p.x(), request.start_p.y(), request.start_p.z()};
  j["goal"] = {request.goal_p.x(), request.goal_p.y(), request.goal_p.z()};
  j["repeat"] = o.repeat;
  const sim::Smoothness smooth = TrajectorySmoothness(result.trajectory);
  const auto or_null = [&result](double v) {
    return result ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  j["jerk_sq_integral_m2ps5"] = or_null(smooth.jerk_sq_integral);
  j["accel_max_mps2"] = or_null(smooth.accel_max);
  j["curvature_max_per_m"] = or_null(smooth.curvature_max);
  std::cout << j.dump() << std::endl;
  if (!o.out.empty() && result) WriteTrajectoryCsv(o.out, result.trajectory);
  if (!o.out_path.empty()) WritePathCsv(o.out_path, result);
}

}  // namespace

void RegisterPlanCommand(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan on a map file (start/goal from the file unless mission.start/goal are set) "
      "and print the result as one JSON object");
  cmd->add_option("--map", o->map,
                  "Occupancy map file (benchmark format, worlds/maps/README.md; default: the "
                  "shipped corridor.yaml)");
  cmd->add_option("--config", o->config, "Scenario YAML (default: built-in defaults)");
  cmd->add_option("--set", o->sets, "Override key.path=value (repeatable), e.g. planner.dt=1");
  cmd->add_option("--repeat", o->repeat, "Planning runs; planning_ms is their median (>= 1)");
  cmd->add_option("--out", o->out,
                  "Write the trajectory as CSV t,px,py,pz,vx,vy,vz,ax,ay,az every 0.01 s");
  cmd->add_option("--out-path", o->out_path,
                  "Write the path as CSV kind,x,y,z: kind grid (grid A* path) and waypoint "
                  "(waypoints fitted through) for path_based, joint (the trajectory's segment "
                  "ends) for every planner");
  cmd->add_flag("--goal-at-rest", o->goal_at_rest,
                "End the plan at rest at the goal, as every plan of the closed loop does (default: "
                "any state in the goal box, as the reference planner; path_based always ends at "
                "rest)");
  cmd->callback([o] { RunPlan(*o); });
}

}  // namespace quadloop::app
