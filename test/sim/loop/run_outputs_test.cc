// Schema and content of what the program writes, run as the user runs it (QUADLOOP_BINARY):
// `quadloop run`'s summary.json (every key with its type, the values consistent with the outcome:
// crash fields only for a crash, the time against the outcome, the counters against plans.csv),
// log.csv (the columns, time rising at the logging rate, the tracking error and the summary's
// figures recomputed from the rows), plans.csv (the columns, a row per re-planning cycle at the
// re-planning rate, statuses and actions from the allowed sets), scenario.yaml (`quadloop check`
// loads it back to the same config), and the JSON of `plan` and of every `bench`. Three short
// flights: one to a near goal, one timing out, one into a wall the lidar cannot see.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Split(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double Num(size_t row, const std::string& name) const {
    return std::stod(rows[row][static_cast<size_t>(Col(name))]);
  }
};

Csv ReadCsv(const fs::path& path) {
  std::istringstream in(ReadText(path));
  Csv c;
  std::string line;
  std::getline(in, line);
  c.header = Split(line);
  while (std::getline(in, line)) {
    c.rows.push_back(Split(line));
    EXPECT_EQ(c.rows.back().size(), c.header.size()) << path << ": " << line;
  }
  return c;
}

// The documented keys of summary.json with their JSON types ('n' number, 'i' integer, 's'
// string, 'o' object, 'b' boolean, 'a' array of 3 numbers; '?' number or null), in file order.
const std::vector<std::pair<std::string, char>>& SummaryKeys() {
  static const std::vector<std::pair<std::string, char>> keys = {
      {"outcome", 's'},
      {"outcome_detail", 's'},
      {"crash_cause", 's'},
      {"crash_ref_clearance_m", '?'},
      {"crash_saturated_fraction", '?'},
      {"sim_time_s", 'n'},
      {"path_length_m", 'n'},
      {"min_clearance_m", 'n'},
      {"min_ref_clearance_m", 'n'},
      {"tracking_error_rms_m", 'n'},
      {"tracking_error_max_m", 'n'},
      {"funnel_bound_m", 'n'},
      {"funnel_bound_valid", 'b'},
      {"funnel_bound_invalid_reason", 's'},
      {"funnel_predicted_sigma_m", 'a'},
      {"funnel_predicted_bias_m", 'a'},
      {"funnel_predicted_3sigma_m", 'n'},
      {"replans", 'i'},
      {"plan_failures", 'i'},
      {"plan_keeps", 'i'},
      {"plan_brakes", 'i'},
      {"plan_stops", 'i'},
      {"plan_stops_in_unknown", 'i'},
      {"unchecked_brakes", 'i'},
      {"escapes", 'i'},
      {"known_space_plans", 'i'},
      {"plans_outrunning_known_free", 'i'},
      {"known_free_ahead_min_m", 'n'},
      {"known_free_ahead_mean_m", 'n'},
      {"starts_unable_to_stop_in_known_free", 'i'},
      {"switches", 'i'},
      {"switch_jump_p_max_m", 'n'},
      {"switch_jump_v_max_mps", 'n'},
      {"seed", 'i'},
      {"ref_jerk_sq_integral_m2ps5", 'n'},
      {"ref_accel_max_mps2", 'n'},
      {"ref_curvature_max_per_m", 'n'},
      {"flown_jerk_sq_integral_m2ps5", 'n'},
      {"flown_accel_max_mps2", 'n'},
      {"flown_curvature_max_per_m", 'n'},
      {"ref_accel_step_max_mps2", 'n'},
      {"seen_fraction", '?'},
      {"seen_fast_fraction", '?'},
      {"seen_path_m", 'n'},
      {"fast_path_m", 'n'},
      {"unseen_cell_entries", 'i'},
      {"unseen_fast_cell_entries", 'i'},
      {"timing", 'o'},
      {"config", 'o'}};
  return keys;
}

const std::vector<std::string> kLogColumns = {"t",           "px",
                                              "py",          "pz",
                                              "vx",          "vy",
                                              "vz",          "qw",
                                              "qx",          "qy",
                                              "qz",          "roll",
                                              "pitch",       "yaw",
                                              "ref_px",      "ref_py",
                                              "ref_pz",      "ref_vx",
                                              "ref_vy",      "ref_vz",
                                              "ref_ax",      "ref_ay",
                                              "ref_az",      "tracking_error_m",
                                              "clearance_m", "ref_clearance_m",
                                              "air_vx",      "air_vy",
                                              "air_vz",      "thrust0",
                                              "thrust1",     "thrust2",
                                              "thrust3",     "ref_yaw",
                                              "ref_yaw_rate"};
const std::vector<std::string> kPlanColumns = {"time",
                                               "status",
                                               "action",
                                               "expanded",
                                               "cost",
                                               "collision_cost",
                                               "min_clearance_m",
                                               "target_x",
                                               "target_y",
                                               "target_z",
                                               "known_free_ahead_m",
                                               "stop_known_free",
                                               "start_yaw"};
// planner::ToString of every PlanStatus, and what the loop writes in their place.
const std::set<std::string> kStatuses = {
    "success",          "invalid_start",      "invalid_goal",      "no_path",
    "budget_exhausted", "outruns_known_free", "rest_tail_blocked", "at_goal",
    "escape",           "dropped_late"};
const std::set<std::string> kActions = {
    "replace", "escape", "keep", "brake", "stop", "stop_in_unknown", "brake_unchecked", "hold"};

// The smoothness figures of summary.json (sim/loop/smoothness.h) recomputed from log.csv with a
// row per controller update: velocities every 20 ms, their second difference (jerk) and central
// difference (flown acceleration); the reference's own acceleration; curvature at >= 0.5 m/s.
struct LogSmoothness {
  double ref_jerk_sq = 0, ref_accel = 0, ref_curv = 0, ref_step = 0;
  double flown_jerk_sq = 0, flown_accel = 0, flown_curv = 0;
};
LogSmoothness SmoothnessOfLog(const Csv& log) {
  LogSmoothness out;
  const auto vec = [&log](size_t r, const char* x, const char* y, const char* z) {
    return std::array<double, 3>{log.Num(r, x), log.Num(r, y), log.Num(r, z)};
  };
  const auto norm = [](const std::array<double, 3>& a) {
    return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  };
  const auto curvature = [&norm](const std::array<double, 3>& v, const std::array<double, 3>& a) {
    const double speed = norm(v);
    if (speed < 0.5) return 0.0;
    const std::array<double, 3> c = {v[1] * a[2] - v[2] * a[1], v[2] * a[0] - v[0] * a[2],
                                     v[0] * a[1] - v[1] * a[0]};
    return norm(c) / (speed * speed * speed);
  };
  std::vector<double> ts;
  std::vector<std::array<double, 3>> vr, vf;
  const double t0 = log.Num(0, "t");
  for (size_t r = 0; r < log.rows.size(); ++r) {
    const auto v = vec(r, "ref_vx", "ref_vy", "ref_vz"), a = vec(r, "ref_ax", "ref_ay", "ref_az");
    out.ref_accel = std::max(out.ref_accel, norm(a));
    out.ref_curv = std::max(out.ref_curv, curvature(v, a));
    if (r > 0) {
      const auto p = vec(r - 1, "ref_ax", "ref_ay", "ref_az");
      out.ref_step = std::max(out.ref_step, norm({a[0] - p[0], a[1] - p[1], a[2] - p[2]}));
    }
    const double t = log.Num(r, "t");
    if (t < t0 + ts.size() * 0.02 - 1e-6) continue;
    ts.push_back(t);
    vr.push_back(v);
    vf.push_back(vec(r, "vx", "vy", "vz"));
  }
  for (size_t k = 1; k + 1 < ts.size(); ++k) {
    const double h1 = ts[k] - ts[k - 1], h2 = ts[k + 1] - ts[k];
    std::array<double, 3> jr, jf, af;
    for (int i = 0; i < 3; ++i) {
      jr[i] = 2 * ((vr[k + 1][i] - vr[k][i]) / h2 - (vr[k][i] - vr[k - 1][i]) / h1) / (h1 + h2);
      jf[i] = 2 * ((vf[k + 1][i] - vf[k][i]) / h2 - (vf[k][i] - vf[k - 1][i]) / h1) / (h1 + h2);
      af[i] =
          (h2 * (vf[k][i] - vf[k - 1][i]) / h1 + h1 * (vf[k + 1][i] - vf[k][i]) / h2) / (h1 + h2);
    }
    // Inner samples stand for half their two intervals, the first and last inner ones also for
    // the outer half intervals.
    const double w =
        0.5 * (h1 + h2) + (k == 1 ? 0.5 * h1 : 0.0) + (k + 2 == ts.size() ? 0.5 * h2 : 0.0);
    out.ref_jerk_sq += norm(jr) * norm(jr) * w;
    out.flown_jerk_sq += norm(jf) * norm(jf) * w;
    out.flown_accel = std::max(out.flown_accel, norm(af));
    out.flown_curv = std::max(out.flown_curv, curvature(vf[k], af));
  }
  return out;
}

// A flight's files, checked against each other; returns summary.json.
json CheckRunFiles(const fs::path& out, double log_period_s, double replan_period_s) {
  const json s = json::parse(ReadText(out / "summary.json"));
  // Every documented key, its type, and nothing else.
  EXPECT_EQ(s.size(), SummaryKeys().size()) << s.dump(1);
  for (const auto& [key, type] : SummaryKeys()) {
    SCOPED_TRACE(key);
    if (!s.contains(key)) {
      ADD_FAILURE() << "missing";
      continue;
    }
    const json& v = s[key];
    switch (type) {
      case 's':
        EXPECT_TRUE(v.is_string());
        break;
      case 'n':
        EXPECT_TRUE(v.is_number());
        break;
      case 'i':
        EXPECT_TRUE(v.is_number_integer());
        break;
      case 'o':
        EXPECT_TRUE(v.is_object());
        break;
      case 'b':
        EXPECT_TRUE(v.is_boolean());
        break;
      case 'a':
        EXPECT_TRUE(v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() &&
                    v[2].is_number());
        break;
      case '?':
        EXPECT_TRUE(v.is_number() || v.is_null());
        break;
    }
  }
  for (const char* k : {"wall_time_s", "real_time_factor", "planning_ms_mean", "planning_ms_max",
                        "deadline_overruns"}) {
    EXPECT_TRUE(s["timing"].contains(k) && s["timing"][k].is_number()) << k;
  }
  // The bound comes with its validity: a reason exactly when it does not apply.
  EXPECT_EQ(s["funnel_bound_valid"].get<bool>(), s["funnel_bound_invalid_reason"] == "");
  EXPECT_GE(s["funnel_predicted_3sigma_m"].get<double>(), 0.0);
  const std::string outcome = s["outcome"];
  const bool crashed = outcome == "crash";
  EXPECT_EQ(s["crash_cause"] != "none", crashed);
  EXPECT_EQ(s["crash_ref_clearance_m"].is_number(), crashed);
  EXPECT_EQ(s["crash_saturated_fraction"].is_number(), crashed);
  const double max_time = s["config"]["mission"]["max_time"];
  const double t_end = s["sim_time_s"];
  if (outcome == "timeout") {
    EXPECT_NEAR(t_end, max_time, 2e-3);
  } else {
    EXPECT_LT(t_end, max_time);
  }
  // Counters that bound each other.
  EXPECT_LE(s["plan_failures"].get<int>(), s["replans"].get<int>());
  EXPECT_EQ(s["plan_keeps"].get<int>() + s["plan_brakes"].get<int>() + s["plan_stops"].get<int>() +
                s["unchecked_brakes"].get<int>(),
            s["plan_failures"].get<int>());
  EXPECT_LE(s["plan_stops_in_unknown"].get<int>(), s["plan_stops"].get<int>());
  EXPECT_LE(s["tracking_error_rms_m"].get<double>(), s["tracking_error_max_m"].get<double>());
  EXPECT_LE(s["known_free_ahead_min_m"].get<double>(),
            s["known_free_ahead_mean_m"].get<double>() + 1e-9);
  EXPECT_GT(s["funnel_bound_m"].get<double>(), 0.0);

  // log.csv: a row per controller update, t from 0 at the logging period to the end.
  const Csv log = ReadCsv(out / "log.csv");
  EXPECT_EQ(log.header, kLogColumns);
  EXPECT_GT(log.rows.size(), 100u);
  double err_sq = 0.0, err_max = 0.0, clear_min = 1e9, path = 0.0;
  for (size_t r = 0; r < log.rows.size(); ++r) {
    if (r > 0) {
      EXPECT_NEAR(log.Num(r, "t") - log.Num(r - 1, "t"), log_period_s, 1.5e-4) << "row " << r;
      path += std::hypot(log.Num(r, "px") - log.Num(r - 1, "px"),
                         log.Num(r, "py") - log.Num(r - 1, "py"),
                         log.Num(r, "pz") - log.Num(r - 1, "pz"));
    }
    const double e = std::sqrt(std::pow(log.Num(r, "px") - log.Num(r, "ref_px"), 2) +
                               std::pow(log.Num(r, "py") - log.Num(r, "ref_py"), 2) +
                               std::pow(log.Num(r, "pz") - log.Num(r, "ref_pz"), 2));
    EXPECT_NEAR(log.Num(r, "tracking_error_m"), e, 3e-6) << "row " << r;
    const double qn = std::hypot(std::hypot(log.Num(r, "qw"), log.Num(r, "qx")),
                                 std::hypot(log.Num(r, "qy"), log.Num(r, "qz")));
    EXPECT_NEAR(qn, 1.0, 1e-5) << "row " << r;
    err_sq += e * e;
    err_max = std::max(err_max, e);
    clear_min = std::min(clear_min, log.Num(r, "clearance_m"));
  }
  EXPECT_NEAR(log.Num(0, "t"), 0.0, log_period_s + 1e-9);
  EXPECT_NEAR(log.Num(log.rows.size() - 1, "t"), t_end, log_period_s + 2e-3);
  // With a row per update, the summary's figures are those of the rows (to the rows' rounding).
  EXPECT_NEAR(s["tracking_error_max_m"].get<double>(), err_max, 1e-5);
  EXPECT_NEAR(s["tracking_error_rms_m"].get<double>(), std::sqrt(err_sq / log.rows.size()), 1e-4);
  EXPECT_NEAR(s["min_clearance_m"].get<double>(), clear_min, 1e-5);
  EXPECT_NEAR(s["path_length_m"].get<double>(), path, 0.02 * path + 0.01);
  // Smoothness: non-negative, and with a row per update the rows' own (to their rounding, 1e-5
  // m/s in a velocity: about 0.05 m/s^3 in a jerk).
  for (const char* k :
       {"ref_jerk_sq_integral_m2ps5", "ref_accel_max_mps2", "ref_curvature_max_per_m",
        "flown_jerk_sq_integral_m2ps5", "flown_accel_max_mps2", "flown_curvature_max_per_m",
        "ref_accel_step_max_mps2"}) {
    EXPECT_GE(s[k].get<double>(), 0.0) << k;
  }
  EXPECT_GT(s["ref_accel_max_mps2"].get<double>(), 0.0);
  EXPECT_GT(s["flown_jerk_sq_integral_m2ps5"].get<double>(), 0.0);
  if (std::abs(log_period_s - 0.002) < 1e-9) {
    const LogSmoothness m = SmoothnessOfLog(log);
    const auto near = [&s](const char* key, double want, double rel, double abs) {
      EXPECT_NEAR(s[key].get<double>(), want, rel * want + abs) << key;
    };
    near("ref_jerk_sq_integral_m2ps5", m.ref_jerk_sq, 0.02, 0.05 * t_end);
    near("flown_jerk_sq_integral_m2ps5", m.flown_jerk_sq, 0.02, 0.05 * t_end);
    near("ref_accel_max_mps2", m.ref_accel, 0.0, 2e-5);
    near("ref_accel_step_max_mps2", m.ref_step, 0.0, 3e-5);
    near("ref_curvature_max_per_m", m.ref_curv, 1e-3, 1e-4);
    near("flown_accel_max_mps2", m.flown_accel, 0.01, 1e-3);
    near("flown_curvature_max_per_m", m.flown_curv, 0.01, 1e-3);
  }

  // plans.csv: one row per cycle, at the re-planning rate; what replans counts.
  const Csv plans = ReadCsv(out / "plans.csv");
  EXPECT_EQ(plans.header, kPlanColumns);
  EXPECT_GE(plans.rows.size(), 1u);
  int planned = 0, failures = 0;
  for (size_t r = 0; r < plans.rows.size(); ++r) {
    EXPECT_NEAR(plans.Num(r, "time"), r * replan_period_s, 1.5e-3) << "row " << r;
    const std::string status = plans.rows[r][static_cast<size_t>(plans.Col("status"))];
    const std::string action = plans.rows[r][static_cast<size_t>(plans.Col("action"))];
    EXPECT_TRUE(kStatuses.count(status)) << status;
    EXPECT_TRUE(kActions.count(action)) << action;
    const std::string stop = plans.rows[r][static_cast<size_t>(plans.Col("stop_known_free"))];
    EXPECT_TRUE(stop == "0" || stop == "1") << stop;
    planned += action != "hold";
    failures += action != "hold" && action != "replace" && action != "escape";
    EXPECT_EQ(action == "replace", status == "success") << "row " << r;
  }
  EXPECT_EQ(planned, s["replans"].get<int>());
  EXPECT_EQ(failures, s["plan_failures"].get<int>());
  EXPECT_EQ(ReadCsv(out / "timing.csv").rows.size(), plans.rows.size());

  // scenario.yaml loads back, as the same scenario summary.json records.
  const test::CommandResult check =
      test::RunQuadloop("check --config '" + (out / "scenario.yaml").string() + "'");
  EXPECT_EQ(check.status, 0) << check.output;
  const json checked = json::parse(check.output);
  EXPECT_EQ(checked["config"], s["config"]);
  return s;
}

// plan_trajectories.csv (`run --plan-trajectories`): the columns; rows of each plan at 0.05 s from
// its t0, for exactly the plans.csv rows that queued a trajectory (replace, escape, brake, stop),
// with that row's action; each replacement takes over after its cycle (the planning budget) and
// the reference of log.csv at t0 is the plan's first sample.
void CheckPlanTrajectories(const fs::path& out) {
  const Csv plans = ReadCsv(out / "plans.csv");
  const Csv traj = ReadCsv(out / "plan_trajectories.csv");
  const Csv log = ReadCsv(out / "log.csv");
  EXPECT_EQ(traj.header, (std::vector<std::string>{"plan", "action", "t0", "t", "px", "py", "pz",
                                                   "vx", "vy", "vz"}));
  ASSERT_GT(traj.rows.size(), 0u);
  std::set<int> seen;
  int replaced = 0;
  for (size_t r = 0; r < traj.rows.size(); ++r) {
    const int plan = std::stoi(traj.rows[r][0]);
    ASSERT_LT(plan, static_cast<int>(plans.rows.size()));
    const std::string action = plans.rows[plan][static_cast<size_t>(plans.Col("action"))];
    EXPECT_EQ(traj.rows[r][1], action) << "row " << r;
    EXPECT_TRUE(action != "keep" && action != "hold") << action;
    const double t0 = traj.Num(r, "t0"), t = traj.Num(r, "t");
    if (seen.insert(plan).second) {
      EXPECT_NEAR(t, t0, 1e-9) << "row " << r;
      EXPECT_GE(t0, plans.Num(plan, "time") - 1e-9);
      replaced += action == "replace";
      // The log row nearest t0 (2 ms apart): its reference is the plan's start.
      const size_t k = static_cast<size_t>(std::lround(t0 / 0.002));
      if (k < log.rows.size()) {
        EXPECT_NEAR(log.Num(k, "ref_px"), traj.Num(r, "px"), 0.01) << "plan " << plan;
        EXPECT_NEAR(log.Num(k, "ref_py"), traj.Num(r, "py"), 0.01) << "plan " << plan;
      }
    } else {
      EXPECT_EQ(std::stoi(traj.rows[r - 1][0]), plan) << "row " << r;  // a plan's rows together
      EXPECT_LE(t - traj.Num(r - 1, "t"), 0.05 + 1e-6) << "row " << r;
      EXPECT_GT(t, traj.Num(r - 1, "t") - 1e-9) << "row " << r;
    }
  }
  int replaces = 0;
  for (size_t r = 0; r < plans.rows.size(); ++r) {
    replaces += plans.rows[r][static_cast<size_t>(plans.Col("action"))] == "replace";
  }
  EXPECT_EQ(replaced, replaces);
  EXPECT_GT(replaces, 0);
}

TEST(RunOutputs, GoalTimeoutAndCrashFlights) {
  const fs::path dir = test::TempDir("run_outputs");
  // A near goal in the corridor (default: log every update at 500 Hz, re-plan at 3 Hz).
  const test::CommandResult goal = test::RunQuadloop(
      "run --set mission.goal=[4,0,1.5] --set mission.max_time=15 --plan-trajectories --out '" +
      (dir / "goal").string() + "'");
  ASSERT_EQ(goal.status, 0) << goal.output;
  const json g = CheckRunFiles(dir / "goal", 1.0 / 500.0, 1.0 / 3.0);
  CheckPlanTrajectories(dir / "goal");
  EXPECT_EQ(g["outcome"], "goal");
  EXPECT_GT(g["sim_time_s"].get<double>(), 1.0);
  const Csv glog = ReadCsv(dir / "goal" / "log.csv");
  const size_t last = glog.rows.size() - 1;
  EXPECT_LE(
      std::hypot(glog.Num(last, "px") - 4.0, glog.Num(last, "py"), glog.Num(last, "pz") - 1.5),
      g["config"]["mission"]["goal_radius"].get<double>() + 0.01);

  // A timeout, with every 5th update logged and re-planning at 4 Hz.
  const test::CommandResult timeout = test::RunQuadloop(
      "run --set mission.max_time=2 --set loop.log_every=5 --set loop.replan_hz=4 --seed 9 "
      "--out '" +
      (dir / "timeout").string() + "'");
  ASSERT_EQ(timeout.status, 0) << timeout.output;
  const json t = CheckRunFiles(dir / "timeout", 5.0 / 500.0, 0.25);
  EXPECT_FALSE(fs::exists(dir / "timeout" / "plan_trajectories.csv"));  // not asked for
  EXPECT_EQ(t["outcome"], "timeout");
  EXPECT_EQ(t["seed"], 9);
  EXPECT_EQ(t["config"]["seed"], 9);

  // Into a wall across the route, glass to the lidar (rgba alpha 0): a crash at the wall.
  const std::string world = test::WriteFile(
      dir / "wall.xml",
      test::WorldXml("<geom type=\"plane\" size=\"30 30 .1\"/><geom name=\"glass\" type=\"box\" "
                     "rgba=\"0 0 0 0\" pos=\"3 0 1.5\" size=\"0.1 3 1.5\"/>"));
  const test::CommandResult crash =
      test::RunQuadloop("run --world '" + world +
                        "' --set mission.start=[0,0,1.5] --set mission.goal=[6,0,1.5] "
                        "--set mission.max_time=15 --out '" +
                        (dir / "crash").string() + "'");
  ASSERT_EQ(crash.status, 0) << crash.output;
  const json c = CheckRunFiles(dir / "crash", 1.0 / 500.0, 1.0 / 3.0);
  EXPECT_EQ(c["outcome"], "crash");
  EXPECT_NE(c["outcome_detail"].get<std::string>().find("glass"), std::string::npos);
  EXPECT_EQ(c["crash_cause"], "reference_unsafe");
  // Contact happens below the hull radius (0.35 m): the flight's closest approach says so.
  EXPECT_LT(c["min_clearance_m"].get<double>(), 0.35 + 0.01);
  const Csv clog = ReadCsv(dir / "crash" / "log.csv");
  EXPECT_NEAR(clog.Num(clog.rows.size() - 1, "px"), 3.0 - 0.1 - 0.35, 0.05);
  fs::remove_all(dir);
}

// One JSON object on stdout (the last line that parses), with these keys.
json LastJson(const std::string& output) {
  std::istringstream in(output);
  std::string text, line;
  // Multi-line (dump(2)) output: everything from the first line that opens an object.
  bool started = false;
  while (std::getline(in, line)) {
    if (!started && !line.empty() && line[0] == '{') started = true;
    if (started) text += line + "\n";
  }
  return json::parse(text);
}

TEST(RunOutputs, PlanJsonOfEveryVariant) {
  for (const char* variant : {"search", "search_collision_cost", "path_based"}) {
    SCOPED_TRACE(variant);
    const test::CommandResult r = test::RunQuadloop(std::string("plan --set planner.variant=") +
                                                    variant + " --set planner.robot_radius=0.3");
    ASSERT_EQ(r.status, 0) << r.output;
    const json j = LastJson(r.output);
    for (const char* k : {"status", "variant"}) EXPECT_TRUE(j[k].is_string()) << k;
    for (const char* k :
         {"cost", "duration_s", "planning_ms", "collision_cost", "min_clearance_m"}) {
      EXPECT_TRUE(j[k].is_number()) << k;
    }
    EXPECT_TRUE(j["expanded"].is_number_integer());
    EXPECT_EQ(j["repeat"], 1);
    EXPECT_EQ(j["variant"], variant);
    EXPECT_EQ(j["status"], "success");
    // The shipped corridor map's start and goal.
    EXPECT_EQ(j["start"], json::array({2.5, -3.5, 0.0}));
    EXPECT_EQ(j["goal"], json::array({37.0, 2.5, 0.0}));
    // A plan from (2.5, -3.5) to (37, 2.5) at most 3 m/s per axis takes at least 34.5 / 3 s.
    EXPECT_GE(j["duration_s"].get<double>(), 34.5 / 3.0);
    EXPECT_GT(j["min_clearance_m"].get<double>(), 0.3 - 1e-9);
    EXPECT_GT(j["expanded"].get<long>(), 0);
    // The plan's smoothness, as the loop measures a reference (sim/loop/smoothness.h).
    for (const char* k : {"jerk_sq_integral_m2ps5", "accel_max_mps2", "curvature_max_per_m"}) {
      EXPECT_TRUE(j[k].is_number()) << k;
      EXPECT_GT(j[k].get<double>(), 0.0) << k;
    }
  }
}

// plan --out-path: path_based writes its grid A* path and its waypoints, from the start to the
// goal; every planner the joints of its trajectory, from the start.
TEST(RunOutputs, PlanOutPath) {
  const fs::path dir = test::TempDir("plan_out_path");
  for (const char* variant : {"search", "path_based"}) {
    SCOPED_TRACE(variant);
    const fs::path csv = dir / (std::string(variant) + ".csv");
    const test::CommandResult r =
        test::RunQuadloop(std::string("plan --set planner.variant=") + variant +
                          " --set planner.robot_radius=0.3 --out-path '" + csv.string() + "'");
    ASSERT_EQ(r.status, 0) << r.output;
    const Csv path = ReadCsv(csv);
    EXPECT_EQ(path.header, (std::vector<std::string>{"kind", "x", "y", "z"}));
    std::map<std::string, std::vector<size_t>> rows;
    for (size_t i = 0; i < path.rows.size(); ++i) rows[path.rows[i][0]].push_back(i);
    const bool path_based = std::string(variant) == "path_based";
    EXPECT_EQ(rows.count("grid") > 0, path_based);
    EXPECT_EQ(rows.count("waypoint") > 0, path_based);
    ASSERT_GE(rows["joint"].size(), 2u);
    const auto at = [&path](size_t i, double x, double y) {
      EXPECT_NEAR(path.Num(i, "x"), x, 1e-6) << "row " << i;
      EXPECT_NEAR(path.Num(i, "y"), y, 1e-6) << "row " << i;
    };
    at(rows["joint"].front(), 2.5, -3.5);
    if (path_based) {
      for (const char* kind : {"grid", "waypoint"}) {
        at(rows[kind].front(), 2.5, -3.5);
        at(rows[kind].back(), 37.0, 2.5);
      }
      // Grid cells are 0.05 m apart (8-connected), the shortcut keeps fewer points.
      EXPECT_LT(rows["waypoint"].size(), rows["grid"].size());
      at(rows["joint"].back(), 37.0, 2.5);
    }
  }
  fs::remove_all(dir);
}

TEST(RunOutputs, BenchJson) {
  {
    const test::CommandResult r = test::RunQuadloop("bench lidar --scans 2 --scans-3d 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const json j = LastJson(r.output);
    EXPECT_EQ(j["scans"], 2);
    for (const char* k : {"mj_ray_us_per_scan", "fast_us_per_scan", "speedup",
                          "max_abs_range_diff_m", "hit_fraction"}) {
      EXPECT_TRUE(j[k].is_number()) << k;
    }
    // The fast scan is mj_ray's: no mismatch.
    EXPECT_EQ(j["hit_mismatches"], 0);
    EXPECT_EQ(j["geom_mismatches"], 0);
    EXPECT_LT(j["max_abs_range_diff_m"].get<double>(), 1e-9);
    EXPECT_GT(j["hit_fraction"].get<double>(), 0.0);
    EXPECT_LE(j["hit_fraction"].get<double>(), 1.0);
    // The VLP-16 row: 16 x 1800 beams, equal to mj_ray too.
    const json& v = j["vlp16"];
    EXPECT_EQ(v["beams"], 16 * 1800);
    EXPECT_EQ(v["scans"], 1);
    EXPECT_EQ(v["hit_mismatches"], 0);
    EXPECT_EQ(v["geom_mismatches"], 0);
    EXPECT_LT(v["max_abs_range_diff_m"].get<double>(), 1e-9);
    EXPECT_GT(v["hit_fraction"].get<double>(), 0.0);
  }
  {
    const test::CommandResult r = test::RunQuadloop("bench planner --runs 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const json j = LastJson(r.output);
    EXPECT_EQ(j["runs"], 1);
    const json& cases = j["cases"];
    ASSERT_EQ(cases.size(), 12u);  // six cases, each point-sampled then swept
    for (size_t i = 0; i < cases.size(); ++i) {
      const json& c = cases[i];
      SCOPED_TRACE(c.dump());
      EXPECT_EQ(c["status"], "success");
      for (const char* k : {"cost", "ref_cost", "duration_s", "median_ms", "speedup"}) {
        EXPECT_TRUE(c[k].is_number()) << k;
      }
      EXPECT_EQ(c["collision_check"], i % 2 == 0 ? "samples" : "sweep");
      EXPECT_EQ(c["cost_le_ref"].get<bool>(),
                c["cost"].get<double>() <= c["ref_cost"].get<double>() + 1e-9);
      // Point sampling is the reference's own test on the same lattice: never worse than it.
      if (i % 2 == 0) {
        EXPECT_TRUE(c["cost_le_ref"].get<bool>());
      } else {
        // The swept test rejects at least what sampling does: its optimum cannot be cheaper.
        EXPECT_GE(c["cost"].get<double>(), cases[i - 1]["cost"].get<double>() - 1e-9);
      }
    }
  }
  {
    const test::CommandResult r = test::RunQuadloop("bench sim --seconds 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const json j = LastJson(r.output);
    EXPECT_TRUE(j["world"].is_string());
    EXPECT_TRUE(j["variant"].is_string());
    int parts = 0;
    for (const auto& [k, v] : j.items()) {
      if (!v.is_object() || !v.contains("sim_time_s")) continue;
      ++parts;
      EXPECT_NEAR(v["sim_time_s"].get<double>(), 1.0, 2e-3) << k;
    }
    EXPECT_GE(parts, 2) << j.dump(1);
    // The full loop's wall time by stage: every stage named, shares adding up to the whole.
    const json& share = j["full_loop_stages"]["share"];
    double sum = 0.0;
    for (const char* stage : {"physics", "control", "lidar", "insertion", "distance_field",
                              "planning", "logging", "other"}) {
      ASSERT_TRUE(share.contains(stage)) << stage << " " << j.dump(1);
      EXPECT_GE(share[stage].get<double>(), 0.0) << stage;
      sum += share[stage].get<double>();
    }
    EXPECT_NEAR(sum, 1.0, 1e-9);
    EXPECT_GT(share["physics"].get<double>(), 0.0);
  }
  {
    const test::CommandResult r = test::RunQuadloop("bench render --frames 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const json j = LastJson(r.output);
    EXPECT_EQ(j["benchmark"], "render");
    EXPECT_EQ(j["frames"], 1);
    ASSERT_TRUE(j["results"].is_array());
    ASSERT_GE(j["results"].size(), 1u);
    for (const json& res : j["results"]) {
      EXPECT_GT(res["fps"].get<double>(), 0.0);
      EXPECT_GT(res["video_bytes"].get<long>(), 0);
    }
    EXPECT_TRUE(j["meets_target"].is_boolean());
  }
}

}  // namespace
}  // namespace quadloop::sim
