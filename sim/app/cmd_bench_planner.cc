// quadloop bench planner: the six benchmark cases of worlds/maps/README.md with the reference
// settings (point robot, unknown = free, cheap heuristic, epsilon 1, dt 1, rho 10, tol 0.5,
// samples 1; 3-D start velocity (1,0,0)), ours beside the reference implementation's numbers.
// Rows: collision_check "samples" (the reference's point-sampling test, same lattice) and
// "sweep" (our default: exact swept-box test, never clips a corner, may cost more).
// 4-D rows (planned yaw, PlannerConfig::yaw): 2-D position + yaw (corridor) and 3-D + yaw
// (skir), acc control, sweep, cheap heuristic, the same settings plus yaw (kYawBench: 90 deg
// field of view, 10 deg margin, speed threshold 0.3 m/s, |r| <= 1 rad/s, |w| <= 1 rad/s^2,
// samples 1, weight 1), start heading along the goal direction (2-D) or the start velocity
// (3-D); beside each, the same case without yaw and the ratios of expansions and times.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planner/map_file.h"
#include "planner/planner.h"
#include "sim/app/commands.h"
#include "sim/scenario/errors.h"

namespace quadloop::app {

namespace {

struct BenchCase {
  const char* map;  // file stem in the maps directory
  planner::ControlOrder control;
  double u;  // u_max
  // Reference implementation (README): expanded, duration, cost, median ms.
  long ref_expanded;
  double ref_duration, ref_cost, ref_ms;
};

constexpr planner::ControlOrder kAcc = planner::ControlOrder::kAcc;
constexpr planner::ControlOrder kJrk = planner::ControlOrder::kJrk;
constexpr BenchCase kCases[] = {
    {"corridor", kAcc, 0.5, 615, 35, 351.5, 3.3}, {"corridor", kJrk, 0.5, 3598, 36, 363, 14.4},
    {"corridor", kJrk, 1.0, 849, 35, 368, 3.8},   {"skir", kAcc, 1.0, 1162, 5, 60, 27.1},
    {"skir", kJrk, 1.0, 8977, 7, 78, 116},        {"skir", kJrk, 0.5, 11158, 6, 62.75, 221}};

double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct BenchOptions {
  std::string maps_dir = std::string(QUADLOOP_SOURCE_DIR) + "/worlds/maps";
  int runs = 15;
  bool table = false;
  bool lqmt = false;
};

// The reference settings (header comment) for one case, heuristic and collision check.
planner::PlannerConfig CaseConfig(const BenchCase& bc, bool three, planner::HeuristicKind heuristic,
                                  planner::CollisionCheck check) {
  planner::PlannerConfig c;
  c.variant = planner::PlannerVariant::kSearch;
  c.control = bc.control;
  c.u_max = bc.u;
  c.samples = 1;
  c.dt = 1.0;
  c.rho = 10.0;
  c.goal_tolerance = 0.5;
  c.epsilon = 1.0;
  c.heuristic = heuristic;
  c.robot_radius = 0.0;
  c.unknown_is_occupied = false;
  c.v_max = three ? 2.0 : 1.0;
  c.a_max = 1.0;
  c.max_expansions = 100000000;
  c.max_time_ms = 600000;
  c.collision_check = check;
  return c;
}

// The last of `runs` plans and the medians of their wall and thread CPU times.
struct TimedPlan {
  planner::PlanResult result;
  double median_ms = 0.0;
  double median_cpu_ms = 0.0;
};

TimedPlan PlanRepeatedly(planner::Planner* planner, const planner::PlanRequest& rq,
                         const planner::PlanningMap& map, int runs) {
  std::vector<double> wall, cpu;
  TimedPlan out;
  for (int i = 0; i < runs; ++i) {
    const double c0 = ThreadCpuMs();
    out.result = planner->Plan(rq, map);
    cpu.push_back(ThreadCpuMs() - c0);
    wall.push_back(out.result.planning_ms);
  }
  out.median_ms = Median(wall);
  out.median_cpu_ms = Median(cpu);
  return out;
}

bool CostWithinReference(const BenchCase& bc, const TimedPlan& t) {
  return t.result && t.result.cost <= bc.ref_cost + 1e-9;
}

// One row of the JSON output.
nlohmann::ordered_json CaseRow(const BenchCase& bc, planner::CollisionCheck check,
                               planner::HeuristicKind heuristic, const TimedPlan& t) {
  const planner::PlanResult& r = t.result;
  nlohmann::ordered_json j;
  j["map"] = bc.map;
  j["control"] = config::NameOf(bc.control);
  j["u_max"] = bc.u;
  j["collision_check"] = config::NameOf(check);
  j["heuristic"] = config::NameOf(heuristic);
  j["status"] = planner::ToString(r.status);
  j["expanded"] = r.expanded;
  j["duration_s"] = r.trajectory.duration();
  j["cost"] = r.cost;
  j["median_ms"] = t.median_ms;
  j["median_cpu_ms"] = t.median_cpu_ms;
  j["min_clearance_m"] = r.min_clearance_m;
  j["ref_expanded"] = bc.ref_expanded;
  j["ref_duration_s"] = bc.ref_duration;
  j["ref_cost"] = bc.ref_cost;
  j["ref_median_ms"] = bc.ref_ms;
  j["speedup"] = bc.ref_ms / t.median_ms;
  j["speedup_cpu"] = bc.ref_ms / t.median_cpu_ms;
  j["cost_le_ref"] = CostWithinReference(bc, t);
  return j;
}

void PrintTableHeader() {
  std::printf("%-8s %-3s %4s %-7s %-10s | %8s %6s %8s %9s %9s | %8s %5s %8s %8s | %6s %6s\n", "map",
              "ctl", "u", "check", "heur", "expanded", "T[s]", "cost", "ms(med)", "cpu_ms",
              "ref_exp", "ref_T", "ref_cost", "ref_ms", "speed", "cost<=");
}

// One line of the --table output.
void PrintTableRow(const BenchCase& bc, planner::CollisionCheck check,
                   planner::HeuristicKind heuristic, const TimedPlan& t) {
  const planner::PlanResult& r = t.result;
  std::printf(
      "%-8s %-3s %4.1f %-7s %-10s | %8lld %6.1f %8.2f %9.3f %9.3f | %8ld %5.0f %8.2f %8.1f"
      " | %5.1fx %6s\n",
      bc.map, config::NameOf(bc.control), bc.u, config::NameOf(check), config::NameOf(heuristic),
      static_cast<long long>(r.expanded), r.trajectory.duration(), r.cost, t.median_ms,
      t.median_cpu_ms, bc.ref_expanded, bc.ref_duration, bc.ref_cost, bc.ref_ms,
      bc.ref_ms / t.median_ms, CostWithinReference(bc, t) ? "yes" : "NO");
}

// Every heuristic and collision check on one case's map; rows appended to `rows`.
void RunCase(const BenchOptions& o, const BenchCase& bc,
             const std::vector<planner::HeuristicKind>& heuristics, nlohmann::ordered_json* rows) {
  const planner::MapFile mf = planner::LoadMapFile(o.maps_dir + "/" + bc.map + ".yaml");
  const bool three = mf.grid.dim() == 3;
  const planner::PlanningMap map = planner::BuildPlanningMap(mf.grid, 0.0, false);
  planner::PlanRequest rq;
  rq.start_p = mf.start;
  rq.goal_p = mf.goal;
  if (three) rq.start_v = Eigen::Vector3d(1.0, 0.0, 0.0);
  for (const planner::HeuristicKind heuristic : heuristics) {
    for (const planner::CollisionCheck check :
         {planner::CollisionCheck::kSamples, planner::CollisionCheck::kSweep}) {
      std::unique_ptr<planner::Planner> planner =
          planner::MakePlanner(CaseConfig(bc, three, heuristic, check));
      const TimedPlan t = PlanRepeatedly(planner.get(), rq, map, o.runs);
      rows->push_back(CaseRow(bc, check, heuristic, t));
      if (o.table) PrintTableRow(bc, check, heuristic, t);
    }
  }
}

// The 4-D rows: the case, then the same case with planned yaw.
struct YawBenchCase {
  const char* map;
  double u;
};
constexpr YawBenchCase kYawCases[] = {{"corridor", 0.5}, {"skir", 1.0}};

planner::PlannerConfig WithYaw(planner::PlannerConfig c) {
  c.yaw.mode = planner::YawMode::kPlanned;
  c.yaw.fov_deg = 90.0;
  c.yaw.margin_deg = 10.0;
  c.yaw.speed_threshold = 0.3;
  c.yaw.rate_max = 1.0;
  c.yaw.acc_max = 1.0;
  c.yaw.samples = 1;
  c.yaw.weight = 1.0;
  return c;
}

void PrintYawTableHeader() {
  std::printf("\n4-D rows (planned yaw; acc, sweep, cheap)\n");
  std::printf("%-8s %-9s %4s | %8s %6s %8s %7s %9s %9s | %8s %9s | %7s %7s\n", "map", "dims", "u",
              "expanded", "T[s]", "cost", "Jy", "ms(med)", "cpu_ms", "exp_noyaw", "ms_noyaw",
              "exp_x", "ms_x");
}

void RunYawCase(const BenchOptions& o, const YawBenchCase& yc, nlohmann::ordered_json* rows) {
  const planner::MapFile mf = planner::LoadMapFile(o.maps_dir + "/" + yc.map + ".yaml");
  const bool three = mf.grid.dim() == 3;
  const planner::PlanningMap map = planner::BuildPlanningMap(mf.grid, 0.0, false);
  const BenchCase bc{yc.map, kAcc, yc.u, 0, 0, 0, 0};
  const planner::PlannerConfig base =
      CaseConfig(bc, three, planner::HeuristicKind::kCheap, planner::CollisionCheck::kSweep);
  planner::PlanRequest rq;
  rq.start_p = mf.start;
  rq.goal_p = mf.goal;
  if (three) rq.start_v = Eigen::Vector3d(1.0, 0.0, 0.0);
  rq.start_yaw = three ? 0.0 : std::atan2(mf.goal.y() - mf.start.y(), mf.goal.x() - mf.start.x());
  std::unique_ptr<planner::Planner> plain = planner::MakePlanner(base);
  std::unique_ptr<planner::Planner> yawed = planner::MakePlanner(WithYaw(base));
  const TimedPlan t0 = PlanRepeatedly(plain.get(), rq, map, o.runs);
  const TimedPlan t1 = PlanRepeatedly(yawed.get(), rq, map, o.runs);
  const planner::PlanResult& r = t1.result;
  const double exp_ratio =
      static_cast<double>(r.expanded) / std::max<double>(1.0, t0.result.expanded);
  const double ms_ratio = t1.median_ms / std::max(1e-9, t0.median_ms);
  const double jy = r.yaw_cost;
  const char* dims = three ? "3-D+yaw" : "2-D+yaw";
  nlohmann::ordered_json j;
  j["map"] = yc.map;
  j["dims"] = dims;
  j["control"] = "acc";
  j["u_max"] = yc.u;
  j["status"] = planner::ToString(r.status);
  j["expanded"] = r.expanded;
  j["duration_s"] = r.trajectory.duration();
  j["cost"] = r.cost;
  j["yaw_effort"] = jy;
  j["median_ms"] = t1.median_ms;
  j["median_cpu_ms"] = t1.median_cpu_ms;
  j["noyaw_expanded"] = t0.result.expanded;
  j["noyaw_cost"] = t0.result.cost;
  j["noyaw_median_ms"] = t0.median_ms;
  j["expanded_ratio"] = exp_ratio;
  j["ms_ratio"] = ms_ratio;
  rows->push_back(j);
  if (o.table) {
    std::printf(
        "%-8s %-9s %4.1f | %8lld %6.1f %8.2f %7.3f %9.3f %9.3f | %8lld %9.3f | %6.1fx %6.1fx\n",
        yc.map, dims, yc.u, static_cast<long long>(r.expanded), r.trajectory.duration(), r.cost, jy,
        t1.median_ms, t1.median_cpu_ms, static_cast<long long>(t0.result.expanded), t0.median_ms,
        exp_ratio, ms_ratio);
  }
}

void RunBench(const BenchOptions& o) {
  if (o.runs < 1) throw sim::UserError("--runs: " + std::to_string(o.runs) + ": allowed >= 1");
  if (o.table) PrintTableHeader();
  std::vector<planner::HeuristicKind> heuristics = {planner::HeuristicKind::kCheap};
  if (o.lqmt) {
    heuristics.push_back(planner::HeuristicKind::kLqmt);
    heuristics.push_back(planner::HeuristicKind::kLqmtSteps);
  }
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const BenchCase& bc : kCases) RunCase(o, bc, heuristics, &rows);
  nlohmann::ordered_json yaw_rows = nlohmann::ordered_json::array();
  if (o.table) PrintYawTableHeader();
  for (const YawBenchCase& yc : kYawCases) RunYawCase(o, yc, &yaw_rows);
  if (!o.table) {
    nlohmann::ordered_json out;
    out["runs"] = o.runs;
    out["cases"] = rows;
    out["yaw_cases"] = yaw_rows;
    std::cout << out.dump(2) << std::endl;
  }
}

}  // namespace

void RegisterBenchPlannerCommand(CLI::App& bench) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "planner", "Search planner on the six benchmark cases vs the reference implementation");
  cmd->add_option("--maps", o->maps_dir, "Directory with corridor.yaml and skir.yaml");
  cmd->add_option("--runs", o->runs, "Runs per case; times are medians (>= 1)");
  cmd->add_flag("--table", o->table, "Print an aligned table instead of JSON");
  cmd->add_flag("--lqmt", o->lqmt, "Also run every case with the lqmt and lqmt_steps heuristics");
  cmd->callback([o] { RunBench(*o); });
}

}  // namespace quadloop::app
