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
};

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
  std::cout << j.dump() << std::endl;
  if (!o.out.empty() && result) WriteTrajectoryCsv(o.out, result.trajectory);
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
  cmd->callback([o] { RunPlan(*o); });
}

}  // namespace quadloop::app
